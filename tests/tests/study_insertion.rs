//! Goal: `hfdem study insertion` runs its three series on one case,
//! writes every file it promises and resumes without rerunning.
//!
//! Setup: the built-in paper scene on Case 1 (681 tets) at v0 = 300 mm/s,
//! one realization: an intrinsic, an extrinsic and a conforming run (well
//! under a second each in release).
//! Expected: the files exist and are non-empty; `insertion.csv` has one
//! row per series in the order intrinsic, extrinsic, conforming, the
//! extrinsic row alone with its insertion counts, the conforming row with
//! a zero modulus difference to itself; the conforming run has no cohesive
//! element and stops at its end strain; the extrinsic record keeps the
//! insertion report; a second `execute` runs nothing.

use std::path::Path;

use hfdem::scene::Scene;
use hfdem::study::insertion::{CONFORMING_END_STRAIN, InsertionStudy};
use hfdem::study::{Ensemble, Execute, Plan, Shard, execute};

#[test]
fn insertion_study_files_and_resume_works() {
    let mut base = Scene::default();
    base.loading.velocity = 300.0;
    base.output.vtu = false;
    let plan = Plan::Insertion(InsertionStudy {
        ensemble: Ensemble {
            base,
            realizations: 1,
            first_seed: 1,
        },
        cases: vec![1],
    });
    let dir = std::env::temp_dir().join(format!("hfdem-study-insertion-{}", std::process::id()));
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
        "plan.json",
        "report.md",
        "runs.csv",
        "groups.csv",
        "results.json",
        "insertion.csv",
        "fig_strength.png",
        "fig_modulus.svg",
        "fig_stress_strain_case1.png",
    ] {
        let m = std::fs::metadata(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(m.len() > 0, "{f} is empty");
    }
    let ids: Vec<&str> = records.iter().map(|r| r.as_ref().unwrap().id.as_str()).collect();
    assert_eq!(
        ids,
        ["intrinsic-case1-s1", "extrinsic-case1-s1", "conforming-case1-s1"]
    );
    let m: Vec<_> = records
        .iter()
        .map(|r| r.as_ref().unwrap().measures.clone().unwrap())
        .collect();
    assert!(m[0].insertion.is_none() && m[2].insertion.is_none());
    let x = m[1]
        .insertion
        .expect("the extrinsic record keeps the insertion report");
    assert!(x.candidates == m[0].cohesive && x.inserted > 0 && x.nodes > x.nodes_at_start);
    assert_eq!((m[2].cohesive, m[2].stop.as_str()), (0, "end_strain"));
    assert!(m[2].strain_at_peak <= CONFORMING_END_STRAIN * (1.0 + 1e-9));

    let csv = std::fs::read_to_string(dir.join("insertion.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let series: Vec<&str> = rows.iter().map(|r| r[1]).collect();
    assert_eq!(series, ["intrinsic", "extrinsic", "conforming"]);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    assert!(rows[0][col("inserted_mean")].is_empty() && !rows[1][col("inserted_mean")].is_empty());
    assert_eq!(rows[2][col("modulus_vs_conforming")].parse::<f64>().unwrap(), 0.0);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("## Case 1") && report.contains("| modulus vs conforming |"));

    let (_, again) = execute(&plan, &dir, how).unwrap();
    assert_eq!((again.executed, again.skipped), (0, 3));
    let _ = std::fs::remove_dir_all(Path::new(&dir));
}
