//! `hfdem study convergence` (issue 16): strength and modulus against
//! the mesh size for each strength model (Eq. 8 with the paper's m_a,
//! Eq. 8 with weakest-link m_a = +m0, the flaw model) with each cohesive
//! law (intrinsic, scaled penalty, extrinsic), on Table 2's cases and on
//! finer meshes past Case 4 (the paper's series and the best pair), with
//! the rate check of the study's v0 against the paper's 1 mm/s.
//!
//! The plan (`plan.rs`: models, laws, meshes, the runs in their order),
//! the table of meshes and series with standard errors (`table.rs`,
//! `convergence.csv`), the figures against h (`figures.rs`), the rate
//! check (`rate.rs`), the report (`report.rs`), its sentences computed
//! from the table (`findings.rs`) and the flaw model's runs against the
//! law it was derived from (`flaw_law.rs`).

mod figures;
mod findings;
mod flaw_law;
mod plan;
mod rate;
mod report;
mod table;

use std::path::Path;

pub use self::findings::{MODULUS_TARGET, STRENGTH_TARGET, spread};
pub use self::plan::{ConvergenceStudy, Law, Mesh, Model, Pair, Planned, STUDY_INITIAL, STUDY_VELOCITY};
pub use self::rate::{Outcome, RATE_TOLERANCE, RatePair, rate_pairs};
pub use self::table::{Row, convergence_csv, facet_edge, rows, standard_error};
use crate::Error;
use crate::study::record::Record;
use crate::study::spec::RunSpec;

impl ConvergenceStudy {
    /// `convergence.csv`, the figures and the report (the data:
    /// [`crate::study::Plan::write_outputs`]).
    pub fn write_outputs(
        &self,
        dir: &Path,
        specs: &[RunSpec],
        records: &[Option<Record>],
    ) -> Result<(), Error> {
        let runs = self.runs();
        debug_assert_eq!(runs.len(), records.len());
        let rows = rows(self, &runs, records);
        crate::output::write_text(dir, "convergence.csv", &convergence_csv(&rows))?;
        figures::figures(dir, &self.series(), &rows)?;
        crate::output::write_text(dir, "report.md", &self.report(specs, &runs, records, &rows))?;
        Ok(())
    }
}
