//! Goal: the studies of `hfdem study` (mesh, weibull, pareto) and
//! `hfdem strengths --plot` produce every file they promise, resume
//! without rerunning finished runs, and give the same results sharded and
//! merged as unsharded.
//!
//! Setup: reduced studies on the built-in paper scene with the Case 1 mesh
//! (681 tets), v0 = 300 mm/s (about 9 000 steps, well under a second per
//! run), 1-2 realizations, Figure 5 with 20 000 samples.
//! Expected: the file lists below exist and are non-empty; a second
//! `execute` executes 0 runs and leaves every `result.json` untouched;
//! shards 1/2 and 2/2 merged give records equal to the unsharded ones
//! (wall times aside); the Figure 5 table carries the paper's fractions
//! (tests/reference/zhou2023_figure5.json).

use std::path::{Path, PathBuf};

use hfdem::scene::Scene;
use hfdem::study::mesh::MeshStudy;
use hfdem::study::pareto::ParetoStudy;
use hfdem::study::weibull::WeibullStudy;
use hfdem::study::{Ensemble, Execute, Plan, Record, Shard, execute, merge};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hfdem-study-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn ensemble(realizations: usize, vtu: bool) -> Ensemble {
    let mut base = Scene::default();
    base.loading.velocity = 300.0;
    base.output.vtu = vtu;
    base.output.snapshots = 1;
    Ensemble {
        base,
        realizations,
        first_seed: 1,
    }
}

fn quiet(shard: Shard) -> Execute {
    Execute {
        shard,
        jobs: 2,
        quiet: true,
        ..Execute::default()
    }
}

fn assert_files(dir: &Path, files: &[&str]) {
    for f in files {
        let m = std::fs::metadata(dir.join(f)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(f).display()));
        assert!(m.len() > 0, "{f} is empty");
    }
}

fn timeless(records: &[Option<Record>]) -> Vec<Record> {
    records
        .iter()
        .map(|r| r.as_ref().expect("every run has a result").without_timing())
        .collect()
}

#[test]
fn mesh_study_files_resume_and_shards_works() {
    let plan = Plan::Mesh(MeshStudy {
        ensemble: ensemble(2, true),
        cases: vec![1],
        paper_series: true,
        weakest_link: false,
    });
    let full = temp("mesh-full");
    let (records, ex) = execute(&plan, &full, quiet(Shard::default())).unwrap();
    assert_eq!((ex.planned, ex.executed, ex.skipped, ex.missing), (2, 2, 0, 0));
    assert_files(
        &full,
        &[
            "plan.json",
            "report.md",
            "runs.csv",
            "groups.csv",
            "results.json",
            "fig3a_stress_strain_paper.png",
            "fig3a_stress_strain_paper.svg",
            "fig3b_strength.png",
            "fig3b_strength.svg",
            "runs/paper-case1-s1/result.json",
            "runs/paper-case1-s1/summary.json",
            "runs/paper-case1-s1/stress_strain.csv",
            "runs/paper-case1-s1/snapshots.pvd",
            "runs/paper-case1-s2/snapshots.pvd",
        ],
    );
    let report = std::fs::read_to_string(full.join("report.md")).unwrap();
    assert!(report.contains("| paper | case 1 | 2/2 |"), "{report}");

    // Resume: nothing reruns, no result is rewritten.
    let result = full.join("runs/paper-case1-s1/result.json");
    let before = std::fs::metadata(&result).unwrap().modified().unwrap();
    let (again, ex) = execute(&plan, &full, quiet(Shard::default())).unwrap();
    assert_eq!((ex.executed, ex.skipped), (0, 2));
    assert_eq!(std::fs::metadata(&result).unwrap().modified().unwrap(), before);
    assert_eq!(again, records);

    // Shards 1/2 and 2/2 in their own folders, merged.
    let (a, b, merged) = (temp("mesh-shard1"), temp("mesh-shard2"), temp("mesh-merged"));
    let (_, ex1) = execute(&plan, &a, quiet(Shard::parse("1/2").unwrap())).unwrap();
    let (_, ex2) = execute(&plan, &b, quiet(Shard::parse("2/2").unwrap())).unwrap();
    assert_eq!(
        (ex1.executed, ex1.other_shards, ex2.executed, ex2.other_shards),
        (1, 1, 1, 1)
    );
    let (_, merged_records, ex) = merge(&[a.clone(), b.clone()], &merged).unwrap();
    assert_eq!(ex.missing, 0);
    assert_eq!(timeless(&merged_records), timeless(&records));
    assert_files(
        &merged,
        &[
            "report.md",
            "fig3b_strength.png",
            "runs/paper-case1-s2/snapshots.pvd",
        ],
    );

    // A folder of another plan is refused, not silently reused.
    let other = Plan::Mesh(MeshStudy {
        ensemble: ensemble(3, true),
        cases: vec![1],
        paper_series: true,
        weakest_link: false,
    });
    assert!(execute(&other, &full, quiet(Shard::default())).is_err());
    for d in [full, a, b, merged] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn weibull_study_files_and_figure5_works() {
    #[derive(serde::Deserialize)]
    struct Case {
        modulus: f64,
        fraction_below: f64,
    }
    #[derive(serde::Deserialize)]
    struct Reference {
        cases: Vec<Case>,
    }
    let reference: Reference =
        serde_json::from_str(include_str!("../reference/zhou2023_figure5.json")).unwrap();
    let plan = Plan::Weibull(WeibullStudy {
        ensemble: ensemble(1, false),
        moduli: vec![9.0, 13.0],
        case: 1,
        figure5_area: 0.01268,
        samples: 20_000,
        bins: 30,
    });
    let dir = temp("weibull");
    let (_, ex) = execute(&plan, &dir, quiet(Shard::default())).unwrap();
    assert_eq!((ex.executed, ex.failed), (2, 0));
    assert_files(
        &dir,
        &[
            "report.md",
            "runs.csv",
            "results.json",
            "fig5_strength_histograms.png",
            "fig5_strength_histograms.svg",
            "fig5_m0-9.png",
            "fig5_m0-13.svg",
            "fig5_fractions.csv",
            "fig5_histogram_m0-9.csv",
            "fig6a_stress_strain.png",
            "fig6b_strength.png",
            "fig6b_modulus.svg",
            "fig6b_modulus_definitions.png",
            "modulus_definitions.csv",
        ],
    );
    // The modulus by other definitions: one row per run, the 10-50 % refit
    // equal to the run's own modulus, the damage counted from its CSV.
    let defs = std::fs::read_to_string(dir.join("modulus_definitions.csv")).unwrap();
    let rows: Vec<Vec<&str>> = defs.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2, "{defs}");
    for f in &rows {
        let (refit, own): (f64, f64) = (f[3].parse().unwrap(), f[8].parse().unwrap());
        assert!((refit - own).abs() < 1e-6 * own, "{defs}");
        assert!(f[10..].iter().all(|x| x.parse::<usize>().is_ok()), "{defs}");
    }
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(
        report.contains("## Does the elastic modulus rise with m0?"),
        "{report}"
    );
    assert!(
        report.contains("counted from `runs/<id>/stress_strain.csv`"),
        "{report}"
    );
    assert!(report.contains("### What our model predicts"), "{report}");
    let fractions = std::fs::read_to_string(dir.join("fig5_fractions.csv")).unwrap();
    for line in fractions.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let m0: f64 = f[0].parse().unwrap();
        let mc: f64 = f[4].parse().unwrap();
        let paper: f64 = f[6].parse().unwrap();
        let expected = reference
            .cases
            .iter()
            .find(|c| c.modulus == m0)
            .unwrap()
            .fraction_below;
        assert_eq!(paper, expected);
        // 20 000 samples: binomial standard error about 0.23 points.
        assert!((mc - expected).abs() < 0.01, "m0 {m0}: {mc} against {expected}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn pareto_study_table_chart_and_recommendation_works() {
    let plan = Plan::Pareto(ParetoStudy {
        ensemble: ensemble(1, false),
        reference_velocity: 300.0,
        reference_safety: 0.5,
        velocities: vec![1000.0],
        ramps: true,
        ramp_fraction: 0.1,
        velocity_safeties: vec![],
        safeties: vec![0.9],
        paper_rule: false,
        other_integration: false,
        cases: vec![],
        knob_velocity: None,
        fast_velocities: vec![],
        adaptive_velocities: vec![],
        mass_scalings: vec![],
        precision_velocities: vec![],
    });
    let dir = temp("pareto");
    let (records, ex) = execute(&plan, &dir, quiet(Shard::default())).unwrap();
    assert_eq!(ex.executed, 4);
    assert!(records.iter().all(Option::is_some));
    assert_files(
        &dir,
        &[
            "pareto.csv",
            "pareto.json",
            "pareto.png",
            "pareto.svg",
            "report.md",
            "runs.csv",
        ],
    );
    let csv = std::fs::read_to_string(dir.join("pareto.csv")).unwrap();
    let names: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(names, ["reference", "v0-1000", "v0-1000-ramp", "safety-0.9"]);
    let reference = csv.lines().nth(1).unwrap();
    assert!(reference.contains(",0.000000e0,"), "{reference}");
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("## Recommendation"));
    // Settings may be added to a Pareto folder: only the new ones run.
    let Plan::Pareto(first) = &plan else {
        unreachable!()
    };
    let more = Plan::Pareto(ParetoStudy {
        mass_scalings: vec![4.0],
        fast_velocities: vec![3000.0],
        ..first.clone()
    });
    let (records, ex) = execute(&more, &dir, quiet(Shard::default())).unwrap();
    assert_eq!((ex.executed, ex.skipped), (2, 4));
    assert!(records.iter().all(Option::is_some));
    let csv = std::fs::read_to_string(dir.join("pareto.csv")).unwrap();
    assert!(
        csv.contains("\nv0-300-fast-3000,") && csv.contains("\nmass-4,"),
        "{csv}"
    );
    // Another reference is another study.
    let other = Plan::Pareto(ParetoStudy {
        reference_safety: 0.4,
        ..first.clone()
    });
    assert!(execute(&other, &dir, quiet(Shard::default())).is_err());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn strengths_plot_writes_figure2_works() {
    let dir = temp("figure2");
    let args = hfdem::strengths_command::StrengthsArgs {
        m0: 11.0,
        ma: -11.0,
        area: 0.01268,
        a0: 0.013,
        sigma0: 440.0,
        threshold: 350.0,
        samples: 20_000,
        bins: 30,
        seed: 1,
        csv: None,
        json: true,
        plot: Some(dir.clone()),
    };
    hfdem::strengths_command::run(&args).unwrap();
    assert_files(&dir, &["strength_histogram.png", "strength_histogram.svg"]);
    let _ = std::fs::remove_dir_all(dir);
}
