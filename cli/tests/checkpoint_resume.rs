//! Checkpoint and restart of a single run (issue 19), through the `hfdem`
//! binary as a user runs it.
//!
//! - `killed_runs_resume_to_the_same_files`: a run is started in a child
//!   process with `output.checkpoint_every`, killed with SIGKILL at a
//!   point drawn from a seeded stream (after the k-th checkpoint appeared,
//!   k random, then a random delay), resumed with `hfdem run --resume`
//!   (killed again once, then resumed again), on another thread count
//!   than it started with. Its `stress_strain.csv`, `fragments.csv`, VTU
//!   snapshots and `snapshots.pvd` are byte-identical to an uninterrupted
//!   run *without* checkpoints, and `summary.json` too once the fields
//!   that describe the process rather than the result are taken out
//!   (wall times, the thread count, the output folder, the checkpoint
//!   report); f64 and f32, 1 and 2 threads.
//! - `a_truncated_checkpoint_is_refused_and_the_previous_one_used`: the
//!   newest checkpoint cut short is reported by name and the one before
//!   it resumes the run to the same files; with every checkpoint cut, the
//!   resume fails with a message naming them and writes no result.
//! - `extrinsic_runs_refuse_checkpoints`: the scene field is refused by
//!   name where checkpoints are not written yet.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const HFDEM: &str = env!("CARGO_BIN_EXE_hfdem");

/// The paper's specimen, Case 1, at v0 = 100 mm/s from the linear field
/// (about 27 500 steps), with or without checkpoints every 1000 steps.
fn scene(dir: &Path, name: &str, precision: &str, threads: usize, checkpoints: bool, extra: &str) -> PathBuf {
    let out = dir.join(name);
    let every = if checkpoints {
        "checkpoint_every = 1000\n"
    } else {
        ""
    };
    let text = format!(
        "threads = {threads}\nprecision = \"{precision}\"\n{extra}\n[loading]\nvelocity = 100.0\ninitial = \"linear\"\n\n\
         [output]\ndir = \"{}\"\nplot = false\n{every}",
        out.display()
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hfdem-ckpt-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> std::process::Output {
    Command::new(HFDEM).args(args).output().unwrap()
}

fn checkpoints(out: &Path) -> usize {
    std::fs::read_dir(out.join("checkpoint"))
        .map(|d| {
            d.filter_map(Result::ok)
                .filter(|e| e.path().extension().is_some_and(|x| x == "ckpt"))
                .count()
        })
        .unwrap_or(0)
}

/// A small xorshift stream for the kill points (seeded: the test is the
/// same every time).
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

/// Starts `args` in a child and kills it with SIGKILL once its output
/// folder holds `after` checkpoint files (counting the rotation: at most
/// two are kept, so `after` > 2 means "written at least so many times",
/// approximated by waiting `after` checkpoint appearances) plus `delay`.
/// Returns false if the child finished first.
fn kill_during(args: &[&str], out: &Path, appearances: usize, delay: Duration) -> bool {
    let mut child = Command::new(HFDEM)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let mut seen = 0;
    let mut newest = None;
    while started.elapsed() < Duration::from_secs(120) {
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        let latest = std::fs::read_dir(out.join("checkpoint")).ok().and_then(|d| {
            d.filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".ckpt"))
                .max()
        });
        if latest.is_some() && latest != newest {
            newest = latest;
            seen += 1;
            if seen >= appearances {
                std::thread::sleep(delay);
                break;
            }
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    let finished = child.try_wait().unwrap().is_some();
    child.kill().unwrap_or(());
    child.wait().unwrap();
    !finished
}

/// The result files of a run folder that must match byte for byte.
fn result_files(out: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(out)
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv") || n.ends_with(".vtu") || n.ends_with(".pvd"))
        .collect();
    names.sort();
    names
}

/// `summary.json` without what describes the process, not the result.
fn summary_result(out: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let s = v["summary"].as_object_mut().unwrap();
    for k in [
        "loop_seconds",
        "setup_seconds",
        "ns_per_tet_step",
        "threads",
        "checkpoints",
    ] {
        s.remove(k);
    }
    let scene = v["scene"].as_object_mut().unwrap();
    scene.remove("threads");
    scene["output"].as_object_mut().unwrap().remove("dir");
    scene["output"]
        .as_object_mut()
        .unwrap()
        .remove("checkpoint_every");
    v
}

fn assert_same_results(reference: &Path, resumed: &Path, label: &str) {
    let names = result_files(reference);
    assert!(
        names.iter().any(|n| n.ends_with(".vtu")) && names.contains(&"stress_strain.csv".to_string()),
        "{label}: reference has {names:?}"
    );
    assert_eq!(names, result_files(resumed), "{label}: file lists");
    for n in &names {
        let a = std::fs::read(reference.join(n)).unwrap();
        let b = std::fs::read(resumed.join(n)).unwrap();
        assert!(a == b, "{label}: {n} differs ({} vs {} bytes)", a.len(), b.len());
    }
    assert_eq!(
        summary_result(reference),
        summary_result(resumed),
        "{label}: summary.json"
    );
    assert!(
        !resumed.join("checkpoint").exists(),
        "{label}: checkpoints left after the run finished"
    );
}

#[test]
fn killed_runs_resume_to_the_same_files() {
    let dir = tmp("kill");
    let mut stream = Stream(0x9e37_79b9_7f4a_7c15);
    for precision in ["f64", "f32"] {
        for threads in [1usize, 2] {
            let label = format!("{precision}, {threads} thread(s)");
            let reference = scene(
                &dir,
                &format!("ref-{precision}-{threads}"),
                precision,
                threads,
                false,
                "",
            );
            let o = run(&["run", reference.to_str().unwrap(), "-q"]);
            assert!(
                o.status.success(),
                "{label}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            let name = format!("killed-{precision}-{threads}");
            let killed = scene(&dir, &name, precision, threads, true, "");
            let out = dir.join(&name);
            // Kill after 2-12 checkpoints and 0-3 ms more.
            let k = 2 + (stream.next() % 11) as usize;
            let delay = Duration::from_micros(stream.next() % 3000);
            assert!(
                kill_during(&["run", killed.to_str().unwrap(), "-q"], &out, k, delay),
                "{label}: the run finished before it could be killed"
            );
            assert!(
                !out.join("summary.json").exists(),
                "{label}: a killed run left a summary"
            );
            assert!(checkpoints(&out) >= 1, "{label}: no checkpoint after the kill");
            // Resume on the other thread count, kill that once more, resume again.
            let other = (3 - threads).to_string();
            let resume = [
                "run",
                "--resume",
                out.to_str().unwrap(),
                "--threads",
                &other,
                "-q",
            ];
            let k = 1 + (stream.next() % 5) as usize;
            kill_during(&resume, &out, k, Duration::from_micros(stream.next() % 3000));
            let o = run(&resume);
            assert!(
                o.status.success(),
                "{label}: resume: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(
                String::from_utf8_lossy(&o.stderr).contains("resuming"),
                "{label}: the resume did not say where it started"
            );
            let resumed: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
            assert!(
                resumed["summary"]["checkpoints"]["resumed_from_step"]
                    .as_u64()
                    .unwrap()
                    >= 2000,
                "{label}: {}",
                resumed["summary"]["checkpoints"]
            );
            assert_same_results(&dir.join(format!("ref-{precision}-{threads}")), &out, &label);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_truncated_checkpoint_is_refused_and_the_previous_one_used() {
    let dir = tmp("trunc");
    let reference = scene(&dir, "ref", "f64", 1, false, "");
    assert!(run(&["run", reference.to_str().unwrap(), "-q"]).status.success());
    let killed = scene(&dir, "cut", "f64", 1, true, "");
    let out = dir.join("cut");
    assert!(kill_during(
        &["run", killed.to_str().unwrap(), "-q"],
        &out,
        4,
        Duration::ZERO
    ));
    let mut files: Vec<PathBuf> = std::fs::read_dir(out.join("checkpoint"))
        .unwrap()
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "ckpt"))
        .collect();
    files.sort();
    // Two are kept; a kill between writing a new one and pruning the oldest
    // (the kill follows the new file's appearance at once) leaves three.
    assert!(
        (2..=3).contains(&files.len()),
        "two checkpoints kept, three at most after a kill: {files:?}"
    );
    let files = files.split_off(files.len() - 2);
    let keep = std::fs::read(&files[0]).unwrap();
    // Cut the newest short: refused by name, the previous one used.
    let newest = std::fs::read(&files[1]).unwrap();
    std::fs::write(&files[1], &newest[..newest.len() / 2]).unwrap();
    let o = run(&["run", "--resume", out.to_str().unwrap(), "-q"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let newest_name = files[1].file_name().unwrap().to_string_lossy().into_owned();
    assert!(
        err.contains(&newest_name) && err.contains("truncated") && err.contains("previous"),
        "{err}"
    );
    assert_same_results(&dir.join("ref"), &out, "after a truncated checkpoint");
    // Every checkpoint cut or corrupt: refused, and no result written.
    let again = dir.join("none");
    std::fs::create_dir_all(again.join("checkpoint")).unwrap();
    std::fs::write(
        again.join("checkpoint").join(files[1].file_name().unwrap()),
        &newest[..100],
    )
    .unwrap();
    let mut corrupt = keep.clone();
    corrupt[200] ^= 0xff;
    std::fs::write(
        again.join("checkpoint").join(files[0].file_name().unwrap()),
        &corrupt,
    )
    .unwrap();
    let o = run(&["run", "--resume", again.to_str().unwrap(), "-q"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("no usable checkpoint") && err.contains("checksum") && err.contains("truncated"),
        "{err}"
    );
    assert!(!again.join("summary.json").exists() && !again.join("stress_strain.csv").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn extrinsic_runs_refuse_checkpoints() {
    let dir = tmp("extrinsic");
    let path = scene(
        &dir,
        "x",
        "f64",
        1,
        true,
        "\n[cohesive]\ninsertion = \"extrinsic\"\n",
    );
    let o = run(&["run", path.to_str().unwrap(), "-q"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("output.checkpoint_every") && err.contains("extrinsic"),
        "{err}"
    );
    assert!(!dir.join("x").join("summary.json").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// A record's result, without its wall times.
fn record_result(path: &Path) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let m = v["measures"].as_object_mut().unwrap();
    for k in ["loop_seconds", "setup_seconds", "ns_per_tet_step"] {
        m.remove(k);
    }
    v
}

#[test]
fn a_killed_study_resumes_its_runs_from_their_checkpoints() {
    let dir = tmp("study");
    let args = |out: &Path, every: bool| {
        let mut a: Vec<String> =
            "study mesh --cases 1 --realizations 2 --v0 100 --initial linear --no-vtu --jobs 1 -q"
                .split(' ')
                .map(String::from)
                .collect();
        a.extend(["--out".into(), out.display().to_string()]);
        if every {
            a.extend(["--checkpoint-every".into(), "1000".into()]);
        }
        a
    };
    let reference = dir.join("ref");
    let o = Command::new(HFDEM)
        .args(args(&reference, false))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Kill the study once its first run is recorded and its second has
    // written a few checkpoints.
    let out = dir.join("killed");
    let mut child = Command::new(HFDEM)
        .args(args(&out, true))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let (first, second) = (out.join("runs/paper-case1-s1"), out.join("runs/paper-case1-s2"));
    let started = Instant::now();
    while !(first.join("result.json").exists() && checkpoints(&second) >= 2) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the study finished before it could be killed"
        );
        // A watchdog only: the loop also ends when the study does (the
        // assertion above); 120 s was too short for a debug build beside
        // two busy cores.
        assert!(started.elapsed() < Duration::from_secs(1200));
        std::thread::sleep(Duration::from_micros(200));
    }
    std::thread::sleep(Duration::from_millis(3));
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !second.join("result.json").exists(),
        "the unfinished run has a record"
    );
    let first_record = std::fs::read(first.join("result.json")).unwrap();
    // Again: the finished run is not redone, the other resumes.
    let o = Command::new(HFDEM).args(args(&out, true)).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{text}");
    assert!(text.contains("1 executed now, 1 already done"), "{text}");
    assert_eq!(
        std::fs::read(first.join("result.json")).unwrap(),
        first_record,
        "the finished run was redone"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(second.join("summary.json")).unwrap()).unwrap();
    assert!(
        summary["summary"]["checkpoints"]["resumed_from_step"]
            .as_u64()
            .unwrap()
            >= 2000,
        "{}",
        summary["summary"]["checkpoints"]
    );
    for id in ["paper-case1-s1", "paper-case1-s2"] {
        let rel = format!("runs/{id}/result.json");
        assert_eq!(
            record_result(&reference.join(&rel)),
            record_result(&out.join(&rel)),
            "{id}"
        );
        let csv = format!("runs/{id}/stress_strain.csv");
        assert!(
            std::fs::read(reference.join(&csv)).unwrap() == std::fs::read(out.join(&csv)).unwrap(),
            "{id}: curve"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
