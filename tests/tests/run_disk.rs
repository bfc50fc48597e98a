//! Goal: the Brazilian disk test of issue 20 (`hfdem::run::run_disk`,
//! docs/theory.md#brazilian-disk) on a small disk: its load rises with the
//! approach, the record's integral of P d(approach) is the platens' booked
//! work, the energy balance holds before the peak, the run is bitwise the
//! same on 1 and 2 threads, bad `[disk]` fields are refused by name, and a
//! tension run's summary has no `disk` block.
//!
//! Geometry: a disk of D = 2 mm, t = 1 mm (t / D = 0.5, the ISRM ratio),
//! h = 0.25 mm (2908 tets, every interior facet cohesive: the default
//! disk scene's slab, |z| <= 1.6 mm, covers this disk), axis y, loaded
//! along z. Table 1 material, the default disk scene's law (tau_0 = 2
//! sigma_0, shear friction 0.6), Eq. (8) strengths, seed 1.
//!
//! Loading: two flat platens closing at 100 mm/s (50 mm/s each; the peak
//! at an approach of about 6 um, 6e-5 s, some 150 wave transits of the
//! disk, 4e-7 s), friction 0.1, alpha = 1; the run stops once the load
//! has fallen to half its peak.
//!
//! Expected:
//! - before the peak the load rises: no sampled load falls more than 5 %
//!   of P_max below the largest one before it (dynamic ringing aside), and
//!   the load at half the peak's approach is between 20 % and 80 % of
//!   P_max;
//! - the trapezoid integral of P d(approach) over the CSV rows equals the
//!   platens' booked work (`Contributor::work`, trapezoid over every
//!   step) to 3 % (the rows are coarser than the steps), and the per-step
//!   integral to 1e-9;
//! - the energy balance error up to the peak below 1 % of the largest
//!   energy;
//! - the rows and the summary's peak bit for bit the same on 1 and 2
//!   threads (the platens are serial, in node order).

use hfdem::run::{Quiet, StopReason, run, run_disk};
use hfdem::scene::{DiskScene, Jaw, Scene};

fn small() -> Scene {
    let mut s = Scene::default_disk();
    s.disk = Some(DiskScene {
        diameter: 2.0,
        thickness: 1.0,
        h: Some(0.25),
        ..DiskScene::default()
    });
    s
}

fn on_threads(scene: &Scene, threads: usize) -> hfdem::run::DiskResult {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| run_disk(scene, &mut Quiet, false).unwrap())
}

#[test]
fn small_disk_load_work_balance_and_threads_works() {
    let scene = small();
    let one = on_threads(&scene, 1);
    let d = one.summary.disk.expect("a disk block");
    let rows = &one.rows;
    println!(
        "{} tets, {} steps, P_max {:.3} N, sigma_t {:.2} MPa at approach {:.3e} mm, failed {}, diametral offset {:.3}, \
         near diameter {}, under platens {}, work {:.5e} vs integral {:.5e}, balance {:.3e} (to peak {:.3e}), stop {:?}",
        one.summary.tets,
        one.summary.steps,
        d.peak_load,
        d.tensile_strength,
        d.approach_at_peak,
        d.failed,
        d.diametral_offset,
        d.failed_near_diameter,
        d.failed_under_platens,
        d.platen_work,
        d.load_work,
        one.summary.max_balance_error,
        one.summary.max_balance_error_to_peak,
        one.summary.stop
    );
    assert_eq!(one.summary.stop, StopReason::PostPeakDrop);
    assert!(d.peak_load > 0.0);
    let pi = std::f64::consts::PI;
    assert!((d.tensile_strength - 2.0 * d.peak_load / (pi * 2.0 * 1.0)).abs() <= 1e-12 * d.tensile_strength);

    // The load rises with the approach up to the peak.
    let before: Vec<_> = rows.iter().filter(|r| r.approach <= d.approach_at_peak).collect();
    assert!(before.len() > 20, "{} rows before the peak", before.len());
    let mut high = 0.0f64;
    for r in &before {
        assert!(
            r.load >= high - 0.05 * d.peak_load,
            "load {} after {high}",
            r.load
        );
        high = high.max(r.load);
    }
    let half = before
        .iter()
        .find(|r| r.approach >= 0.5 * d.approach_at_peak)
        .unwrap();
    assert!(
        half.load > 0.2 * d.peak_load && half.load < 0.8 * d.peak_load,
        "P at half the approach {} of {}",
        half.load,
        d.peak_load
    );

    // The integral of P d(approach) is the platens' work.
    let integral: f64 = rows
        .windows(2)
        .map(|w| 0.5 * (w[0].load + w[1].load) * (w[1].approach - w[0].approach))
        .sum();
    let last = rows.iter().rev().find_map(|r| r.energy).unwrap();
    println!(
        "rows' integral {integral:.5e}, work at the last energy row {:.5e}",
        last.external
    );
    assert!((integral - last.external).abs() <= 0.03 * last.external);
    assert!((d.load_work - d.platen_work).abs() <= 1e-9 * d.platen_work);

    // The energy balance before the peak.
    assert!(
        one.summary.max_balance_error_to_peak < 0.01,
        "{}",
        one.summary.max_balance_error_to_peak
    );

    // Bitwise the same on 2 threads.
    let two = on_threads(&scene, 2);
    assert!(two.summary.threads >= 1);
    let bits = |r: &hfdem::run::DiskResult| -> Vec<u64> {
        r.rows
            .iter()
            .flat_map(|x| {
                [
                    x.load.to_bits(),
                    x.upper.to_bits(),
                    x.lower.to_bits(),
                    x.failed as u64,
                ]
            })
            .collect()
    };
    assert_eq!(one.rows.len(), two.rows.len());
    assert!(bits(&one) == bits(&two), "1 and 2 threads differ");
    assert_eq!(
        d.peak_load.to_bits(),
        two.summary.disk.unwrap().peak_load.to_bits()
    );
}

/// A change of a scene.
type Edit = fn(&mut Scene);

#[test]
fn bad_disk_fields_are_refused_by_name_works() {
    let edits: [(&str, Edit); 9] = [
        ("disk.diameter", |s| s.disk.as_mut().unwrap().diameter = -1.0),
        ("disk.thickness", |s| {
            s.disk.as_mut().unwrap().thickness = f64::NAN
        }),
        ("disk.h", |s| s.disk.as_mut().unwrap().h = Some(0.0)),
        ("disk.velocity", |s| s.disk.as_mut().unwrap().velocity = 0.0),
        ("disk.friction", |s| s.disk.as_mut().unwrap().friction = -0.1),
        ("disk.stiffness_alpha", |s| {
            s.disk.as_mut().unwrap().stiffness_alpha = 0.0
        }),
        ("disk.loading_arc_deg", |s| {
            s.disk.as_mut().unwrap().loading_arc_deg = 120.0
        }),
        ("mesh.file", |s| s.mesh.file = Some("x.msh".into())),
        ("cohesive.insertion", |s| {
            s.cohesive.insertion = hfdem::scene::Insertion::Extrinsic
        }),
    ];
    for (field, edit) in edits {
        let mut s = small();
        edit(&mut s);
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
        let e = run_disk(&s, &mut Quiet, false).unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
    // An unknown field of [disk] is refused by its name and line.
    let e = Scene::from_toml("[disk]\ndiameter = 2.0\nradius = 1.0\n", "x.toml".as_ref())
        .unwrap_err()
        .to_string();
    assert!(e.contains("radius"), "{e}");
    // So is a jaw it does not know, naming the line.
    let e = Scene::from_toml("[disk]\ndiameter = 2.0\njaw = \"curved\"\n", "x.toml".as_ref())
        .unwrap_err()
        .to_string();
    assert!(e.contains("x.toml:3") && e.contains("curved"), "{e}");
    // A scene without [disk] is no disk run.
    let e = run_disk(&Scene::default(), &mut Quiet, false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("disk"), "{e}");
}

#[test]
fn tension_summary_has_no_disk_block_works() {
    let mut s = Scene::default();
    s.loading.end_time = 2e-8;
    s.output.vtu = false;
    let r = run(&s, &mut Quiet, false).unwrap();
    let v = serde_json::to_value(&r.summary).unwrap();
    assert!(v.get("disk").is_none(), "{v}");
    assert!(v.get("peak_stress").is_some());
    // Nor does the tension scene as written.
    let scene = serde_json::to_value(&s).unwrap();
    assert!(scene.get("disk").is_none(), "{scene}");
}

/// A conforming jaw touches every node of its arc from the start, so early
/// in the loading (approach 0.2 um, strain 1e-4 of D, a tenth of the flat
/// platen's first contact zone) it carries far more load than a flat
/// platen, which touches only the node farthest out and gains nodes as the
/// rim flattens; both book their work alike.
#[test]
fn conforming_jaw_loads_its_whole_arc_from_the_start_works() {
    let early = |jaw: Jaw| {
        let mut s = small();
        s.loading.end_strain = 1e-4;
        s.disk = s.disk.map(|d| DiskScene { jaw, ..d });
        on_threads(&s, 1)
    };
    let (flat, conforming) = (early(Jaw::Flat), early(Jaw::Conforming));
    let last = |r: &hfdem::run::DiskResult| r.rows.last().map(|row| row.load).unwrap();
    let (pf, pc) = (last(&flat), last(&conforming));
    println!(
        "load at approach 2e-4 mm: flat {pf:.4} N, conforming {pc:.4} N ({:.2}x)",
        pc / pf
    );
    assert!(pf > 0.0 && pc > 2.0 * pf, "flat {pf}, conforming {pc}");
    for r in [&flat, &conforming] {
        let d = r.summary.disk.unwrap();
        assert_eq!(r.summary.stop, StopReason::EndStrain);
        assert!((d.load_work - d.platen_work).abs() <= 1e-9 * d.platen_work.abs().max(1e-30));
    }
}
