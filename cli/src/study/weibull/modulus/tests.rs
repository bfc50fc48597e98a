use super::*;
use crate::output::rows_csv;
use crate::run::summary_example;
use crate::scene::Scene;
use crate::study::record::Measures;

const E: f64 = 3e5; // MPa

/// A curve of slope E up to 150 MPa (half the peak), then E / 2 up to the
/// peak of 300 MPa at strain 1.5e-3, then a steep drop: rows every 1e-6.
fn bent() -> Vec<[f64; 2]> {
    (0..=1600)
        .map(|i| {
            let e = f64::from(i) * 1e-6;
            let s = if e <= 5e-4 {
                E * e
            } else if e <= 1.5e-3 {
                150.0 + 0.5 * E * (e - 5e-4)
            } else {
                (300.0 - 3e6 * (e - 1.5e-3)).max(0.0)
            };
            [e, s]
        })
        .collect()
}

fn close(a: Option<f64>, b: f64) -> bool {
    a.is_some_and(|a| (a - b).abs() <= 1e-6 * b.abs())
}

#[test]
fn definitions_on_a_bent_curve_works() {
    let c = bent();
    let of = |d: Definition| d.of(&c, 300.0, 1.5e-3);
    // The initial slope only sees the first branch, 50-90 % only the second.
    assert!(
        close(of(Definition::Slope(0.1, 0.5)), E),
        "{:?}",
        of(Definition::Slope(0.1, 0.5))
    );
    assert!(close(of(Definition::Slope(0.5, 0.9)), 0.5 * E));
    let wide = of(Definition::Slope(0.1, 0.9)).unwrap();
    assert!(wide > 0.5 * E && wide < E, "{wide}");
    // 90 % of the peak, 270 MPa, is reached at 5e-4 + 120 / (E / 2) = 1.3e-3.
    assert!(close(of(Definition::Secant(0.9)), 270.0 / 1.3e-3));
    assert!(close(of(Definition::PeakSecant), 200e3));
    // A peak between rows: the rows up to the one before it.
    assert!(close(
        Definition::PeakSecant.of(&c, 300.1, 1.5005e-3),
        300.1 / 1.5005e-3
    ));
    assert!(close(
        Definition::Slope(0.5, 0.9).of(&c, 300.1, 1.5005e-3),
        0.5 * E
    ));
    // On a straight line every definition is its slope.
    let line: Vec<[f64; 2]> = (0..=100)
        .map(|i| [f64::from(i) * 1e-5, E * f64::from(i) * 1e-5])
        .collect();
    for d in DEFINITIONS {
        assert!(close(d.of(&line, E * 1e-3, 1e-3), E), "{d:?}");
    }
    // No rows up to the peak: nothing.
    assert_eq!(Definition::PeakSecant.of(&c, 300.0, -1.0), None);
    assert_eq!(DEFINITIONS[OURS], Definition::Slope(0.1, 0.5));
    assert!(DEFINITIONS[OURS].name().ends_with("(ours)"));
    assert_eq!(DEFINITIONS[AT_PEAK], Definition::PeakSecant);
}

/// The bent curve as the rows of a run, one more facet damaged per row
/// from 200 MPa on.
fn rows() -> Vec<Row> {
    let mut damaged = 0;
    bent()
        .iter()
        .map(|p| {
            damaged += usize::from(p[1] >= 200.0);
            Row {
                strain: p[0],
                stress: p[1],
                damaged,
                ..Row::default()
            }
        })
        .collect()
}

#[test]
fn damage_of_csv_works() {
    let r = rows();
    let text = rows_csv(&r);
    let d = damage_of_csv(&text, 300.0, 1.5e-3).unwrap();
    let first = |s: f64| r.iter().find(|x| x.stress >= s).unwrap().damaged;
    assert_eq!(d.half, 0);
    assert_eq!(d.ninety, first(270.0));
    assert!(d.ninety > 0);
    assert_eq!(d.peak, r[1500].damaged);
    // A CSV without the column, or with a broken row: nothing.
    assert_eq!(damage_of_csv("strain,stress_mpa\n0,0\n", 300.0, 1.5e-3), None);
    let broken = format!("{text}0,0,abc,1,1,0,0,,,,,,\n");
    assert_eq!(damage_of_csv(&broken, 300.0, 1.5e-3), None);
}

#[test]
fn analyse_reads_curves_and_csv_works() {
    let dir = std::env::temp_dir().join(format!("hfdem-weibull-modulus-{}", std::process::id()));
    let run_dir = dir.join("runs").join("m0-9-case2-s1");
    std::fs::create_dir_all(&run_dir).unwrap();
    std::fs::write(run_dir.join("stress_strain.csv"), rows_csv(&rows())).unwrap();
    let mut m = Measures::of(&summary_example());
    (m.strength, m.strain_at_peak, m.modulus, m.cohesive) = (300.0, 1.5e-3, Some(E), 1000);
    let mut scene = Scene::default();
    scene.weibull.modulus = 9.0;
    let spec = |id: &str| RunSpec {
        id: id.into(),
        group: "m0 = 9".into(),
        series: "case 2".into(),
        seed: 1,
        scene: scene.clone(),
        write: true,
        keep_fragments: false,
    };
    let record = |id: &str| Record {
        id: id.into(),
        group: "m0 = 9".into(),
        series: "case 2".into(),
        seed: 1,
        measures: Some(m.clone()),
        error: None,
        curve: bent(),
        scene_key: None,
    };
    let specs = [spec("m0-9-case2-s1"), spec("m0-9-case2-s2"), spec("failed")];
    let failed = Record {
        measures: None,
        ..record("failed")
    };
    let runs = analyse(
        &dir,
        &specs,
        &[
            Some(record("m0-9-case2-s1")),
            Some(record("m0-9-case2-s2")),
            Some(failed),
        ],
    );
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(runs.len(), 2);
    assert!(close(runs[0].gpa[OURS], 300.0) && close(runs[0].gpa[AT_PEAK], 200.0));
    assert!(close(runs[0].bend_percent(), 100.0 / 3.0));
    assert_eq!(runs[0].damage.map(|d| d.half), Some(0));
    // The second run's folder keeps no CSV.
    assert_eq!(runs[1].damage, None);
    let text = csv(&runs);
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "id,m0,seed,slope_10_50_gpa,slope_10_90_gpa,slope_50_90_gpa,secant_90_gpa,secant_peak_gpa,stored_modulus_gpa,cohesive,damaged_at_50,damaged_at_90,damaged_at_peak"
    );
    assert!(lines.next().unwrap().starts_with("m0-9-case2-s1,9,1,300.000000,"));
    assert!(lines.next().unwrap().ends_with(",300.000000,1000,,,"));
}

/// A run of m0 and seed with these moduli (GPa, in [`DEFINITIONS`] order).
fn run(m0: f64, seed: u64, gpa: [f64; 5], damage: Option<(usize, usize)>) -> RunModuli {
    RunModuli {
        id: format!("m0-{m0}-s{seed}"),
        m0,
        seed,
        gpa: gpa.map(Some),
        stored_gpa: Some(gpa[0]),
        cohesive: 1000,
        damage: damage.map(|(half, peak)| Damage {
            half,
            ninety: peak / 2,
            peak,
        }),
    }
}

const FRACTIONS: [(f64, f64); 2] = [(9.0, 0.1222), (13.0, 0.0512)];

#[test]
fn section_sentences_follow_the_numbers_works() {
    // Like the study: the initial slope flat, the secant at the peak rising,
    // more facets damaged at the peak for small m0, none by 50 %.
    let bending: Vec<RunModuli> = (1..=3)
        .flat_map(|s| {
            let x = s as f64;
            [
                run(
                    9.0,
                    s,
                    [
                        306.4 + 0.1 * x,
                        306.0 + 0.1 * x,
                        305.0 + 0.1 * x,
                        300.0 + 0.1 * x,
                        296.0 + x,
                    ],
                    Some((0, 44 - 2 * s as usize)),
                ),
                run(
                    13.0,
                    s,
                    [
                        306.5 + 0.1 * x,
                        306.1 + 0.1 * x,
                        305.1 + 0.1 * x,
                        300.1 + 0.1 * x,
                        301.0 + x,
                    ],
                    Some((0, 24 - 2 * s as usize)),
                ),
            ]
        })
        .collect();
    let a = section(&[9.0, 13.0], &bending, &FRACTIONS);
    for want in [
        "the slope 10-50 % of the peak (ours) is flat in m0",
        "the secant at the peak (strength / strain at peak) rises with m0: from m0 = 9 to 13 +5.0 GPa",
        "on the 3 shared seeds +5.0 ± 0.0 GPa (2 s.e.), resolved",
        "the curve bends down before the peak, more at small m0",
        "the count falls with m0",
        "No run has a damaged facet at 50 % of the peak",
        "Rising with m0: the secant at the peak",
        "if the paper's modulus is the secant at the peak (strength / strain at peak), not with our slope 10-50 %",
        "by up to +1.7 % (secant at the peak",
        "more facets are damaged at the peak at small m0 and the curve bends more",
        "which is why the slope 10-50 % does not follow",
        "12.2 % of the facets below 350 MPa at m0 = 9",
        "the stiffness loss, 1 - slope 50-90 % / slope 10-50 %, is flat in m0",
        "at every m0 the slope 50-90 % lies 0.46 to 0.46 % below the slope 10-50 %: the curve softens before the peak",
        "differs from the runs' own moduli by at most 0.00e0 GPa",
    ] {
        assert!(a.contains(want), "{want}\n{a}");
    }
    assert!(!a.contains("cannot be counted"), "{a}");
    // Every definition flat and no damage counts: no rise, and what is missing said.
    let flat: Vec<RunModuli> = (1..=3)
        .flat_map(|s| {
            let x = 0.1 * s as f64;
            [
                run(
                    9.0,
                    s,
                    [306.4 + x, 306.0 + x, 305.0 + x, 300.0 + x, 298.0 + x],
                    None,
                ),
                run(
                    13.0,
                    s,
                    [306.5 + x, 306.1 + x, 305.0 + x, 300.0 + x, 298.1 + x],
                    None,
                ),
            ]
        })
        .collect();
    let b = section(&[9.0, 13.0], &flat, &FRACTIONS);
    assert_ne!(a, b);
    for want in [
        "No definition of the modulus rises with m0 beyond its scatter",
        "cannot be counted",
        "Missing: the damaged facets at the peak",
        "the bend, 1 - secant at the peak / slope 10-50 %, is flat in m0",
        "at every m0 the secant at the peak lies below the slope 10-50 % (bend 2.74 to 2.74 %)",
        "The largest rise the scatter leaves open (change plus twice its standard error) is +0.3 GPa",
        "On the shared seeds alone (paired differences, 3 seeds) the slope 10-50 % of the peak (ours) (+0.1 GPa, +0.03 %)",
    ] {
        assert!(b.contains(want), "{want}\n{b}");
    }
    assert!(!b.contains("Rising with m0"), "{b}");
    // A falling secant is named as such.
    let falling: Vec<RunModuli> = bending
        .iter()
        .map(|r| RunModuli {
            m0: if r.m0 == 9.0 { 13.0 } else { 9.0 },
            ..r.clone()
        })
        .collect();
    let c = section(&[9.0, 13.0], &falling, &FRACTIONS);
    assert!(
        c.contains("the secant at the peak (strength / strain at peak) falls with m0"),
        "{c}"
    );
    assert!(c.contains("Falling with m0: the secant at the peak"), "{c}");
    assert!(!c.contains("On the shared seeds alone"), "{c}");
    assert!(section(&[9.0, 13.0], &[], &FRACTIONS).contains("No run has results"));
    // One realization per m0: no verdict.
    let single: Vec<RunModuli> = bending.iter().filter(|r| r.seed == 1).cloned().collect();
    let d = section(&[9.0, 13.0], &single, &FRACTIONS);
    assert!(d.contains("Without the scatter this study cannot say"), "{d}");
    assert!(!d.contains("No definition of the modulus rises"), "{d}");
    assert!(!d.contains("Neither the bend"), "{d}");
}
