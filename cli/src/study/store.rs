//! The runs' results in the study folder: `runs/<id>/result.json`, written
//! atomically and read back to resume.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::record::Record;
use super::spec::RunSpec;
use crate::Error;
use crate::scene::Scene;

const RESULT: &str = "result.json";

/// A study file's text: `value` as pretty JSON (`path`: for the error).
pub(super) fn json<T: Serialize>(path: &Path, value: &T) -> Result<String, Error> {
    serde_json::to_string_pretty(value).map_err(|e| Error::io(path, std::io::Error::other(e)))
}

/// The key of a run's scene: FNV-1a (64 bits, hex) of its JSON with what
/// does not change the results cleared: the output folder, the thread
/// count (runs are bitwise identical on any) and the plot. (VTU snapshots
/// stay in: the energy balance is also checked at them.)
pub fn scene_key(scene: &Scene) -> String {
    let mut s = scene.clone();
    s.threads = 0;
    s.output.dir = PathBuf::new();
    s.output.plot = false;
    s.output.checkpoint_every = None;
    let text = serde_json::to_string(&s).unwrap_or_default();
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{hash:016x}")
}

/// Reads the result of `spec`'s run, `None` if absent, unreadable or made
/// for another scene (then it is rerun; a record without a key, written
/// before keys were kept, is taken as it is).
pub fn read_record(dir: &Path, spec: &RunSpec) -> Option<Record> {
    let text = std::fs::read_to_string(dir.join("runs").join(&spec.id).join(RESULT)).ok()?;
    let r: Record = serde_json::from_str(&text).ok()?;
    let same_scene = r.scene_key.as_ref().is_none_or(|k| *k == scene_key(&spec.scene));
    if r.id == spec.id && !same_scene {
        eprintln!(
            "{}: recorded for another scene than the plan's; it will be rerun",
            dir.join("runs").join(&spec.id).display()
        );
    }
    (r.id == spec.id && same_scene).then_some(r)
}

/// Writes a run's result atomically (temporary file, then rename), so a
/// killed study never leaves a half-written result that resume would trust.
pub(super) fn write_record(dir: &Path, record: &Record) -> Result<(), Error> {
    let run_dir = dir.join("runs").join(&record.id);
    std::fs::create_dir_all(&run_dir).map_err(|e| Error::io(&run_dir, e))?;
    let path = run_dir.join(RESULT);
    crate::output::write_atomic(&path, json(&path, record)?.as_bytes())
}

/// The records of `specs` present in `dir` (and made for their scenes), in
/// the plan's order.
pub fn collect(dir: &Path, specs: &[RunSpec]) -> Vec<Option<Record>> {
    specs.iter().map(|s| read_record(dir, s)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(scene: Scene) -> RunSpec {
        RunSpec {
            id: "paper-case1-s1".into(),
            group: "case 1".into(),
            series: "paper".into(),
            seed: 1,
            scene,
            write: false,
            keep_fragments: false,
        }
    }

    #[test]
    fn a_record_for_another_scene_is_rerun_works() {
        let dir = std::env::temp_dir().join(format!("hfdem-store-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let a = spec(Scene::default());
        let record = Record {
            id: a.id.clone(),
            group: a.group.clone(),
            series: a.series.clone(),
            seed: 1,
            measures: None,
            error: Some("a failed run is a result too".into()),
            curve: Vec::new(),
            scene_key: Some(scene_key(&a.scene)),
        };
        write_record(&dir, &record).unwrap();
        assert_eq!(read_record(&dir, &a), Some(record.clone()));
        // Where the outputs go and how many threads: the same results.
        let mut same = Scene {
            threads: 2,
            ..Scene::default()
        };
        same.output.dir = "elsewhere".into();
        assert!(read_record(&dir, &spec(same)).is_some());
        // A changed physical input: rerun.
        let mut other = Scene::default();
        other.loading.velocity = 100.0;
        assert_eq!(read_record(&dir, &spec(other.clone())), None);
        // A record written before keys were kept is taken as it is.
        write_record(
            &dir,
            &Record {
                scene_key: None,
                ..record
            },
        )
        .unwrap();
        assert!(read_record(&dir, &spec(other)).is_some());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
