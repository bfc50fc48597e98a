//! Goal: `hfdem study rate` (issue 17) runs its rates, keeps every
//! fragment's size, computes the table and writes every file it promises.
//!
//! Setup: the reduced study of the issue: the built-in scene on Case 1
//! (681 tets), flaws with extrinsic insertion, two rates (40 /s and
//! 4e4 /s), one seed, and a 0.3 mm cube (h = 0.1 mm) at 4e4 /s; well
//! under a second per run in release.
//! Expected: the files exist and are non-empty; each record keeps one size
//! per fragment, and the sizes' spheres add up to the specimen's volume;
//! the lowest rate's DIF is 1 and the higher rate breaks the specimen into
//! more pieces at a higher peak; the table carries the rate laws' values;
//! a second `execute` runs nothing.

use std::f64::consts::PI;

use hfdem::fragmentation::Brittle;
use hfdem::scene::Scene;
use hfdem::study::rate::{Cube, Geometry, RateStudy, rate_rows};
use hfdem::study::{Ensemble, Execute, Plan, Shard, execute};

#[test]
fn rate_study_fragments_table_and_files_works() {
    let mut base = Scene::default();
    base.output.vtu = false;
    let study = RateStudy {
        ensemble: Ensemble {
            base: base.clone(),
            realizations: 1,
            first_seed: 1,
        },
        rates: vec![4e4, 40.0],
        case: 1,
        pair: "flaws-extrinsic".parse().unwrap(),
        cube: Some(Cube {
            from: 1e4,
            size: 0.3,
            h: 0.1,
        }),
    };
    let plan = Plan::Rate(study.clone());
    let dir = std::env::temp_dir().join(format!("hfdem-study-rate-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let how = Execute {
        shard: Shard::default(),
        jobs: 2,
        quiet: true,
        ..Execute::default()
    };
    let (records, ex) = execute(&plan, &dir, how.clone()).unwrap();
    assert_eq!((ex.planned, ex.executed, ex.failed, ex.missing), (3, 3, 0, 0));
    for f in [
        "rate.csv",
        "report.md",
        "runs.csv",
        "fig_strength_rate.png",
        "fig_dif_rate.svg",
        "fig_fragment_size_rate.png",
        "fig_size_distribution.svg",
        "runs/rate40-s1/fragments.csv",
        "runs/cube-rate40000-s1/fragments.csv",
    ] {
        let m = std::fs::metadata(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(m.len() > 0, "{f} is empty");
    }
    for r in records.iter().flatten() {
        let volume = if r.id.starts_with("cube") {
            0.3f64.powi(3)
        } else {
            base.specimen.lx * base.specimen.ly * base.specimen.lz
        };
        let m = r.measures.as_ref().unwrap();
        let sizes = m.fragment_sizes.as_ref().expect("the rate study keeps sizes");
        assert_eq!(sizes.len(), m.fragments, "{}", r.id);
        let v: f64 = sizes.iter().map(|s| PI / 6.0 * s.powi(3)).sum();
        assert!((v / volume - 1.0).abs() < 1e-9, "{}: {v} of {volume} mm^3", r.id);
    }
    let specs = plan.specs(&dir).unwrap();
    let rows = rate_rows(&study, &specs, &records, Geometry::Bar);
    let cube = rate_rows(&study, &specs, &records, Geometry::Cube);
    assert_eq!(cube.len(), 1);
    assert_eq!((cube[0].rate, cube[0].v0, cube[0].dif), (4e4, 4e4 * 0.3, None));
    assert_eq!(rows.iter().map(|r| r.rate).collect::<Vec<_>>(), [40.0, 4e4]);
    assert_eq!(rows[0].dif, Some(1.0));
    assert!(rows[1].fragments.mean > rows[0].fragments.mean, "{rows:?}");
    assert!(rows[1].strength.mean > rows[0].strength.mean);
    let m = Brittle::of(&base);
    assert_eq!(rows[1].grady, m.grady(4e4));
    assert_eq!(rows[1].v0, 4e4 * base.specimen.lz);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("| 40000 | 100000 | 1 |"), "{report}");
    let csv = std::fs::read_to_string(dir.join("rate.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4);
    assert!(csv.lines().nth(3).unwrap().starts_with("cube,40000,"), "{csv}");
    assert!(report.contains("## The cube under uniform expansion"), "{report}");

    let (_, again) = execute(&plan, &dir, how).unwrap();
    assert_eq!((again.executed, again.skipped), (0, 3));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn rate_study_refuses_bad_rates() {
    let study = RateStudy {
        ensemble: Ensemble {
            base: Scene::default(),
            realizations: 1,
            first_seed: 1,
        },
        rates: vec![40.0, -1.0],
        case: 1,
        pair: "flaws-extrinsic".parse().unwrap(),
        cube: None,
    };
    let err = Plan::Rate(study)
        .specs(std::path::Path::new("/tmp"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("--rates"), "{err}");
}
