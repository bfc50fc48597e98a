//! The runs' results in the study folder: `runs/<id>/result.json`, written
//! atomically and read back to resume.

use std::path::Path;

use serde::Serialize;

use super::record::Record;
use super::spec::RunSpec;
use crate::Error;

const RESULT: &str = "result.json";

/// A study file's text: `value` as pretty JSON (`path`: for the error).
pub(super) fn json<T: Serialize>(path: &Path, value: &T) -> Result<String, Error> {
    serde_json::to_string_pretty(value).map_err(|e| Error::io(path, std::io::Error::other(e)))
}

/// Reads a run's result, `None` if absent or unreadable (then it is rerun).
pub fn read_record(dir: &Path, id: &str) -> Option<Record> {
    let text = std::fs::read_to_string(dir.join("runs").join(id).join(RESULT)).ok()?;
    let r: Record = serde_json::from_str(&text).ok()?;
    (r.id == id).then_some(r)
}

/// Writes a run's result atomically (temporary file, then rename), so a
/// killed study never leaves a half-written result that resume would trust.
pub(super) fn write_record(dir: &Path, record: &Record) -> Result<(), Error> {
    let run_dir = dir.join("runs").join(&record.id);
    std::fs::create_dir_all(&run_dir).map_err(|e| Error::io(&run_dir, e))?;
    let tmp = run_dir.join("result.json.tmp");
    std::fs::write(&tmp, json(&tmp, record)?).map_err(|e| Error::io(&tmp, e))?;
    let path = run_dir.join(RESULT);
    std::fs::rename(&tmp, &path).map_err(|e| Error::io(&path, e))
}

/// The records of `specs` present in `dir`, in the plan's order.
pub fn collect(dir: &Path, specs: &[RunSpec]) -> Vec<Option<Record>> {
    specs.iter().map(|s| read_record(dir, &s.id)).collect()
}
