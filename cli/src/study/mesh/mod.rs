//! `hfdem study mesh`: the paper's Section 3.1 mesh study. Table 2's
//! meshes x realizations -> Figure 3a (stress-strain curves), Figure 3b
//! (strength per mesh: runs, mean and spread), Figure 4 data (each run's
//! VTU failure pattern in `runs/<id>/snapshots.pvd`, coloured by U3).
//!
//! Besides the paper's m_a (-11, larger facets stronger) it can run the
//! weakest-link series m_a = +m0 (larger facets weaker, Eq. (8) with the
//! factor A/A0), which is what mesh objectivity of the strength needs.
//!
//! The plan (`plan.rs`: Table 2, the series, the runs), the figures and
//! the report (`report.rs`), the report's view of the results per series
//! and mesh (`points.rs`), its comparison with the paper
//! (`comparison.rs`) and its explanation of the differences
//! (`explanation.rs`).

mod comparison;
mod explanation;
mod plan;
mod points;
mod report;

pub use self::comparison::PAPER_SPREAD;
pub use self::plan::{MeshStudy, PAPER, TABLE2_FACET_AREA_MM2, TABLE2_SIZE_MM, WEAKEST_LINK};
