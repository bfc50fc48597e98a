//! The paper's Table 2 meshes: the specimen 1.5 x 0.5 x 2.5 mm at each
//! case's average facet area, as a [`BoxSpec`] of the box mesher.

use serde::Serialize;

use super::boxmesh::{BoxMethod, BoxSpec};
use crate::Error;

/// One of the paper's Table 2 meshes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PaperCase {
    /// Case number 1..4.
    pub case: u8,
    /// The paper's nominal mesh size (mm).
    pub paper_h: f64,
    /// The paper's average facet area (mm^2), the target.
    pub mean_facet_area: f64,
    /// The `h` of this mesher that hits `mean_facet_area` (mm).
    pub h: f64,
}

/// Table 2 of the paper: nominal size and average facet area, with the `h`
/// of [`box_mesh`](super::boxmesh::box_mesh) that reproduces that average within 5 % for the specimen
/// 1.5 x 0.5 x 2.5 mm (calibrated with `hfdem mesh`, see the tests).
pub const PAPER_CASES: [PaperCase; 4] = [
    PaperCase {
        case: 1,
        paper_h: 0.25,
        mean_facet_area: 0.038,
        h: 0.33,
    },
    PaperCase {
        case: 2,
        paper_h: 0.15,
        mean_facet_area: 0.01268,
        h: 0.186,
    },
    PaperCase {
        case: 3,
        paper_h: 0.1,
        mean_facet_area: 0.00611,
        h: 0.13,
    },
    PaperCase {
        case: 4,
        paper_h: 0.075,
        mean_facet_area: 0.00336,
        h: 0.096,
    },
];

/// The specimen of the paper (1.5 x 0.5 x 2.5 mm, load along z) meshed for
/// Table 2 case `case` (1..4).
pub fn paper_case(case: u8, seed: u64) -> Result<BoxSpec, Error> {
    let c = PAPER_CASES
        .iter()
        .find(|c| c.case == case)
        .ok_or_else(|| Error::InvalidValue {
            field: "case".into(),
            reason: format!("{case} is not a Table 2 case (1..4)"),
        })?;
    Ok(BoxSpec {
        lx: 1.5,
        ly: 0.5,
        lz: 2.5,
        h: c.h,
        seed,
        method: BoxMethod::Unstructured,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_case_unknown_fails() {
        assert!(paper_case(5, 0).is_err());
    }
}
