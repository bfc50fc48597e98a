//! Studies: ensembles of direct tension runs that reproduce the paper's
//! figures (Section 3.1 mesh study, Section 3.2 Weibull study), the
//! speed-against-error sweep the paper could not show, the comparison
//! of intrinsic with extrinsic cohesive elements and the convergence of
//! strength models and cohesive laws with mesh size.
//!
//! A study is a [`Plan`] (what to run, with the base scene) turned into a
//! list of [`RunSpec`]s, one per realization and setting. The engine
//! ([`execute`]) runs the pending ones in parallel, one single-threaded run
//! per core, each writing `runs/<id>/result.json` when it finishes, so that
//!
//! - a rerun skips finished runs (resume),
//! - `--shard i/n` runs only the specs whose index is `i mod n` (a fixed,
//!   deterministic assignment), and `hfdem study merge` gathers the
//!   `runs/` folders of the shards and writes the study's outputs.
//!
//! Each kind of study turns the [`Record`]s into CSV + JSON data, PNG + SVG
//! figures and a `report.md` ([`mesh`], [`weibull`], [`pareto`], [`insertion`],
//! [`convergence`]).
//!
//! The shared machinery, one file per concept: what a study runs
//! (`spec.rs`: [`Ensemble`], [`RunSpec`], run ids), the study kinds
//! (`plan.rs`: [`Plan`], `plan.json`), what a run leaves ([`Record`],
//! `record.rs`) and where (`store.rs`: `runs/<id>/result.json`), the
//! parallel, resumable execution (`execution.rs`), shards (`shard.rs`) and
//! their merge (`merge.rs`), the statistics ([`Moments`], [`Change`]:
//! `statistics.rs`; per group: `groups.rs`), the data every study writes
//! (`data.rs`) and the pieces of its report (`report.rs`).

pub mod convergence;
pub mod figures;
pub mod insertion;
pub mod mesh;
pub mod pareto;
pub mod rate;
pub mod weibull;

mod data;
mod execution;
mod groups;
mod merge;
mod plan;
mod record;
mod report;
mod shard;
mod spec;
mod statistics;
mod store;

pub use self::data::{groups_csv, runs_csv, write_data};
pub use self::execution::{Execute, Execution, execute};
pub use self::groups::{GroupStats, group_stats};
pub use self::merge::merge;
pub use self::plan::{Plan, read_plan};
pub use self::record::{CrackMeasures, InsertionMeasures, Measures, Record};
pub use self::report::{group_table, report_header, signed_percent};
pub use self::shard::Shard;
pub use self::spec::{Ensemble, RunSpec, tag};
pub use self::statistics::{Change, Moments};
pub use self::store::{collect, read_record};
