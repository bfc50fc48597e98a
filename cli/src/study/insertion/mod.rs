//! `hfdem study insertion`: the same facet strengths (same seed) run with
//! intrinsic and with extrinsic cohesive elements on Table 2's cases:
//! strength, strain at peak, modulus and fragments side by side, with the
//! conforming run (no cohesive element) whose modulus is the reference
//! (docs/theory.md#extrinsic-insertion,
//! docs/theory.md#intrinsic-compliance-of-pre-inserted-elements).
//!
//! The plan (`plan.rs`: the three series, the cases, the runs), the table
//! of cases and series with the modulus against the conforming run
//! (`table.rs`, `insertion.csv`), the figures (`figures.rs`), the report
//! (`report.rs`) and its sentences computed from the table (`findings.rs`).

mod figures;
mod findings;
mod plan;
mod report;
mod table;

use std::path::Path;

pub use self::plan::{CONFORMING_END_STRAIN, InsertionStudy, Series};
pub use self::table::{InsertionMeans, Row, insertion_csv, rows};
use crate::Error;
use crate::study::groups::GroupStats;
use crate::study::record::Record;
use crate::study::spec::RunSpec;

impl InsertionStudy {
    /// `insertion.csv`, the figures and the report (the data:
    /// [`crate::study::Plan::write_outputs`]).
    pub fn write_outputs(
        &self,
        dir: &Path,
        specs: &[RunSpec],
        records: &[Option<Record>],
        stats: &[GroupStats],
    ) -> Result<(), Error> {
        let rows = rows(&self.cases, specs, records, stats);
        crate::output::write_text(dir, "insertion.csv", &insertion_csv(&rows))?;
        self.figures(dir, specs, records)?;
        crate::output::write_text(dir, "report.md", &self.report(specs, records, &rows))?;
        Ok(())
    }
}
