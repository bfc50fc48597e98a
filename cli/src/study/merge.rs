//! `hfdem study merge`: the shards' runs gathered into one study folder.

use std::path::{Path, PathBuf};

use super::execution::Execution;
use super::plan::{PLAN, Plan, read_plan};
use super::record::Record;
use super::store::{collect, json, read_record};
use crate::Error;

fn copy_dir(from: &Path, to: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(to).map_err(|e| Error::io(to, e))?;
    for entry in std::fs::read_dir(from).map_err(|e| Error::io(from, e))? {
        let entry = entry.map_err(|e| Error::io(from, e))?;
        let src = entry.path();
        let dst = to.join(entry.file_name());
        if src.is_dir() {
            copy_dir(&src, &dst)?;
        } else {
            std::fs::copy(&src, &dst).map_err(|e| Error::io(&src, e))?;
        }
    }
    Ok(())
}

/// `hfdem study merge`: gathers the finished runs of the shard folders
/// `dirs` (which must hold the same plan) into `out` and writes the study's
/// outputs there. `out` may be one of `dirs`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<(Plan, Vec<Option<Record>>, Execution), Error> {
    let first = dirs.first().ok_or_else(|| Error::InvalidValue {
        field: "DIR".into(),
        reason: "give at least one study folder".into(),
    })?;
    let plan = read_plan(first)?;
    for d in &dirs[1..] {
        if read_plan(d)? != plan {
            return Err(Error::InvalidValue {
                field: "DIR".into(),
                reason: format!("{} holds a different plan from {}", d.display(), first.display()),
            });
        }
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let specs = plan.specs(out)?;
    for spec in &specs {
        if read_record(out, spec).is_some() {
            continue;
        }
        if let Some(d) = dirs.iter().find(|d| read_record(d, spec).is_some()) {
            copy_dir(&d.join("runs").join(&spec.id), &out.join("runs").join(&spec.id))?;
        }
    }
    let plan_path = out.join(PLAN);
    crate::output::write_text(out, PLAN, &json(&plan_path, &plan)?)?;
    let records = collect(out, &specs);
    let ex = Execution {
        planned: specs.len(),
        failed: records.iter().flatten().filter(|r| r.measures.is_none()).count(),
        missing: records.iter().filter(|r| r.is_none()).count(),
        ..Execution::default()
    };
    plan.write_outputs(out, &specs, &records)?;
    Ok((plan, records, ex))
}
