//! `hfdem study pareto`: speed against error of the direct tension scene.
//!
//! Every setting changes knobs of the reference setting (by default v0 =
//! 1 mm/s, 0.5 x the critical step, f64, the base scene's mesh and
//! integration) and runs on the same seeds, so that the errors measure the
//! method, not the random flaws. Per setting and seed:
//!
//! - relative errors of the strength, the modulus and the dissipated
//!   energy: |x - x_ref| / |x_ref|;
//! - the relative L2 distance of the stress-strain curves up to the
//!   earlier of the two peaks, on a uniform strain grid with linear interpolation:
//!   sqrt(sum (s - s_ref)^2 / sum s_ref^2).
//!
//! The table, a log-log chart of wall time against strength error with the
//! Pareto front, and the recommendation (the fastest setting within 1 % of
//! the reference strength) go to `pareto.csv`, `pareto.json`,
//! `pareto.png/svg` and `report.md`.
//!
//! The plan (`plan.rs`: the knobs, the settings, the runs), the error
//! measures against the reference (`errors.rs`), the table with its
//! Pareto front and recommendation (`table.rs`) and the outputs
//! (`report.rs`).

mod errors;
mod plan;
mod report;
mod table;

pub use self::errors::curve_distance;
pub use self::plan::{Knobs, ParetoStudy, Setting};
pub use self::table::{ParetoRow, STRENGTH_TOLERANCE, recommend};
