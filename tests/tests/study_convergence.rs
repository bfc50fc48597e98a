//! Goal: `hfdem study convergence` runs its series on the cases, the
//! fine meshes and the rate check in its fixed order, writes every file
//! it promises from a partial shard and from the merged shards, and its
//! table and rate check are the records' numbers.
//!
//! Setup: the built-in paper scene at v0 = 300 mm/s without VTU; Case 1
//! (681 tets) with the series {paper, flaws} x {intrinsic, extrinsic}, one
//! seed; a fine mesh h = 0.3 mm with paper-intrinsic and the best pair
//! flaws-extrinsic; the rate check on Case 1 at 600 mm/s (faster than the
//! study, so that it stays cheap). Eight runs of well under a second each
//! in the test profile, run as shards 1/2 and 2/2 and merged.
//! Expected: the run ids in the plan's order (cases, fine mesh, rate
//! runs); shard 1/2 alone writes a report that says it is partial and what
//! is missing; the merge has every run, `convergence.csv` one row per mesh
//! and series (case 1 coarser than h 0.3 in both the table's h and the
//! tets), crack measures in every record, the rate differences of the
//! report equal to those of the records, the flaw model's same-seed table
//! on both meshes; a rerun on the merged folder runs nothing.

use std::path::{Path, PathBuf};

use hfdem::scene::Scene;
use hfdem::study::convergence::{ConvergenceStudy, Law, Model, facet_edge};
use hfdem::study::{Ensemble, Execute, Plan, Record, Shard, execute, merge, signed_percent};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hfdem-study-convergence-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn quiet(shard: &str) -> Execute {
    Execute {
        shard: Shard::parse(shard).unwrap(),
        jobs: 2,
        quiet: true,
        ..Execute::default()
    }
}

fn plan() -> Plan {
    let mut base = Scene::default();
    base.loading.velocity = 300.0;
    base.output.vtu = false;
    Plan::Convergence(ConvergenceStudy {
        ensemble: Ensemble {
            base,
            realizations: 1,
            first_seed: 1,
        },
        cases: vec![1],
        fine_h: vec![0.3],
        fine_realizations: 1,
        models: vec![Model::Paper, Model::Flaws],
        laws: vec![Law::Intrinsic, Law::Extrinsic],
        best: "flaws-extrinsic".parse().unwrap(),
        rate_cases: vec![1],
        rate_velocity: 600.0,
    })
}

fn read(dir: &Path, f: &str) -> String {
    std::fs::read_to_string(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"))
}

fn measured(records: &[Option<Record>], id: &str) -> hfdem::study::Measures {
    records
        .iter()
        .flatten()
        .find(|r| r.id == id)
        .and_then(|r| r.measures.clone())
        .unwrap_or_else(|| panic!("{id} has no measures"))
}

#[test]
fn convergence_study_shards_merge_and_numbers_works() {
    let plan = plan();
    let (a, b, merged) = (temp("a"), temp("b"), temp("merged"));
    let (partial, ex) = execute(&plan, &a, quiet("1/2")).unwrap();
    assert_eq!(
        (ex.planned, ex.executed, ex.other_shards, ex.missing),
        (8, 4, 4, 4)
    );
    assert_eq!(partial.iter().flatten().count(), 4);
    let report = read(&a, "report.md");
    assert!(
        report.contains("4 of 8 runs have results") && report.contains("**Partial study**"),
        "{report}"
    );
    assert!(report.contains("4 run(s) have no result yet"), "{report}");
    assert!(!read(&a, "convergence.csv").is_empty());

    let (_, ex) = execute(&plan, &b, quiet("2/2")).unwrap();
    assert_eq!((ex.executed, ex.missing), (4, 4));
    let (_, records, ex) = merge(&[a.clone(), b.clone()], &merged).unwrap();
    assert_eq!((ex.planned, ex.failed, ex.missing), (8, 0, 0));
    for f in [
        "plan.json",
        "report.md",
        "runs.csv",
        "groups.csv",
        "results.json",
        "convergence.csv",
        "fig_strength_h.png",
        "fig_strength_h.svg",
        "fig_modulus_h.png",
        "fig_modulus_h.svg",
    ] {
        let m = std::fs::metadata(merged.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(m.len() > 0, "{f} is empty");
    }
    let ids: Vec<&str> = records.iter().map(|r| r.as_ref().unwrap().id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "paper-intrinsic-case1-s1",
            "paper-extrinsic-case1-s1",
            "flaws-intrinsic-case1-s1",
            "flaws-extrinsic-case1-s1",
            "paper-intrinsic-h0.3-s1",
            "flaws-extrinsic-h0.3-s1",
            "paper-intrinsic-case1-s1-v600",
            "flaws-extrinsic-case1-s1-v600",
        ]
    );
    // The merged records are the shards' own.
    for r in records.iter().flatten() {
        let own = partial.iter().flatten().find(|p| p.id == r.id);
        if let Some(own) = own {
            assert_eq!(own.without_timing(), r.without_timing());
        }
        let m = r.measures.as_ref().unwrap();
        let c = m.crack.expect("every record keeps its crack measures");
        assert!(m.failed > 0 && c.projected_area > 0.0, "{}: {c:?}", r.id);
        assert!(m.dissipated_per_crack_area().unwrap().is_finite());
    }

    let csv = read(&merged, "convergence.csv");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let col = |r: &[&str], name: &str| r[header.iter().position(|h| *h == name).unwrap()].to_string();
    let keys: Vec<String> = rows
        .iter()
        .map(|r| format!("{} {}", col(r, "mesh"), col(r, "series")))
        .collect();
    assert_eq!(
        keys,
        [
            "case 1 paper-intrinsic",
            "case 1 paper-extrinsic",
            "case 1 flaws-intrinsic",
            "case 1 flaws-extrinsic",
            "h 0.3 paper-intrinsic",
            "h 0.3 flaws-extrinsic",
        ]
    );
    for r in &rows {
        assert_eq!(r.len(), header.len());
        assert_eq!(
            (col(r, "runs"), col(r, "strength_se_mpa")),
            ("1".into(), String::new())
        );
    }
    let num = |r: &[&str], name: &str| col(r, name).parse::<f64>().unwrap();
    // The rate runs are not pooled with the study's: the row is the record.
    let m = measured(&records, "paper-intrinsic-case1-s1");
    assert!((num(&rows[0], "strength_mean_mpa") - m.strength).abs() < 1e-3);
    assert!((num(&rows[0], "h_mm") - facet_edge(m.mean_facet_area)).abs() < 1e-5);
    assert!(num(&rows[4], "h_mm") < num(&rows[0], "h_mm"));
    assert!(num(&rows[4], "tets_mean") > num(&rows[0], "tets_mean"));
    assert_eq!(num(&rows[4], "mesher_h_mm"), 0.3);

    let report = read(&merged, "report.md");
    assert!(report.contains("8 of 8 runs have results"), "{report}");
    assert!(report.contains("Every planned run has a result."), "{report}");
    assert!(
        report.contains("`hfdem study convergence --v0 300 --initial rest --no-vtu --realizations 1 --first-seed 1 --cases 1 --models paper,flaws --laws intrinsic,extrinsic --h 0.3"),
        "{report}"
    );
    for series in ["paper-intrinsic", "flaws-extrinsic"] {
        let slow = measured(&records, &format!("{series}-case1-s1-v600"));
        let twin = measured(&records, &format!("{series}-case1-s1"));
        let d = signed_percent(twin.strength / slow.strength - 1.0);
        let line = format!(
            "| 1 | {series} | 1 | {:.1} | {:.1} | {d} |",
            slow.strength, twin.strength
        );
        assert!(report.contains(&line), "{line} not in\n{report}");
    }
    assert!(report.contains("Verdict: on all 2 pairs"), "{report}");
    let flaws = measured(&records, "flaws-extrinsic-h0.3-s1");
    assert!(
        report.contains(&format!("| h 0.3 | – | – | {:.1} |", flaws.strength)),
        "{report}"
    );
    assert!(
        report.contains("- flaws-extrinsic, seed 1 over 2 meshes"),
        "{report}"
    );

    let (_, again) = execute(&plan, &merged, quiet("1/1")).unwrap();
    assert_eq!((again.executed, again.skipped), (0, 8));
    for d in [a, b, merged] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn only_runs_the_named_runs_and_refuses_unknown_ids() {
    let plan = plan();
    let dir = temp("only");
    let only = |ids: &[&str]| Execute {
        only: ids.iter().map(|s| s.to_string()).collect(),
        ..quiet("1/1")
    };
    // The last run of the plan first: `--only` picks runs, not a prefix.
    let (records, ex) = execute(&plan, &dir, only(&["flaws-extrinsic-case1-s1-v600"])).unwrap();
    assert_eq!((ex.planned, ex.executed, ex.left_out, ex.missing), (8, 1, 7, 7));
    let done: Vec<&str> = records.iter().flatten().map(|r| r.id.as_str()).collect();
    assert_eq!(done, ["flaws-extrinsic-case1-s1-v600"]);
    // A named run that exists is skipped, not rerun.
    let (_, ex) = execute(&plan, &dir, only(&["flaws-extrinsic-case1-s1-v600"])).unwrap();
    assert_eq!((ex.executed, ex.skipped), (0, 1));
    let err = execute(&plan, &dir, only(&["paper-intrinsic-case9-s1"]))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("--only") && err.contains("paper-intrinsic-case9-s1"),
        "{err}"
    );
}
