//! The size-scaled penalty (docs/theory.md#size-scaled-penalty): each
//! intrinsic cohesive element gets `K1 = alpha E / h`, `h` the mean of its
//! two tets' heights over it (`3 V / A`), and `K2 = K1 K2_table /
//! K1_table`, given to the kernel as the factor `c = K1 / K1_table` on
//! both of the law's penalties ([`hfdem_kernel::CohesiveLaw::update_scaled`]).
//!
//! A pre-inserted element of penalty `K` in series with a tet layer of
//! thickness `h` adds the compliance `1/K` to the layer's `h/E`: with a
//! fixed `K` the added compliance per unit length, `1/(K h)`, grows as
//! the mesh is refined, with `K = alpha E / h` it stays `1/(alpha E)`.

use serde::Serialize;

use crate::Error;
use crate::insertion::CohesiveMesh;
use crate::mesh::tet_volume;

/// Smallest and largest penalty factor the kernel admits
/// ([`hfdem_kernel::MIN_MODE_RATIO`] and its inverse).
const SCALE_RANGE: [f64; 2] = [hfdem_kernel::MIN_MODE_RATIO, 1.0 / hfdem_kernel::MIN_MODE_RATIO];

/// What a run reports of its scaled penalty (`summary.json`, `penalty`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PenaltyReport {
    /// alpha of `K1 = alpha E / h`.
    pub alpha: f64,
    /// Smallest, mean and largest element height `h` (mm).
    pub height: [f64; 3],
    /// Smallest, mean and largest K1 (N/mm^3).
    pub normal_stiffness: [f64; 3],
    /// The table's K1 over the mean scaled K1.
    pub table_over_mean: f64,
}

/// The scaled penalty of a cohesive mesh: the factor on the table's
/// penalties of each element and the report.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaledPenalty {
    /// `c = alpha E / (h K1_table)` of each element of the cohesive mesh.
    pub scale: Vec<f64>,
    /// Its summary.
    pub report: PenaltyReport,
}

/// The height of each cohesive element of `cmesh`: the mean of its two
/// tets' heights over the facet, `(3 V_A / A + 3 V_B / A) / 2` (mm).
pub fn element_heights(cmesh: &CohesiveMesh) -> Vec<f64> {
    let volume = |t: u32| {
        let tet = cmesh.tets[t as usize];
        tet_volume(tet.map(|v| cmesh.nodes[v as usize])).abs()
    };
    cmesh
        .cohesive
        .iter()
        .map(|c| 1.5 * (volume(c.tets[0]) + volume(c.tets[1])) / c.area)
        .collect()
}

/// `K1 = alpha E / h` for every element of `cmesh` (E in MPa, the table's
/// K1 in N/mm^3), as factors on the table's penalty. Fails, naming the
/// element, if a factor is not finite or outside the range the kernel
/// admits (a degenerate facet or tet).
pub fn scaled_penalty(
    cmesh: &CohesiveMesh,
    alpha: f64,
    youngs: f64,
    table_k1: f64,
) -> Result<ScaledPenalty, Error> {
    let heights = element_heights(cmesh);
    let mut scale = Vec::with_capacity(heights.len());
    for (e, h) in heights.iter().enumerate() {
        let c = alpha * youngs / (h * table_k1);
        if !(SCALE_RANGE[0]..=SCALE_RANGE[1]).contains(&c) {
            return Err(Error::Mesh {
                element: format!("cohesive element {e}"),
                reason: format!(
                    "height {h:e} mm gives a scaled penalty alpha E / h = {:e} N/mm^3, {c:e} times \
                     cohesive.normal_stiffness: outside the {:e}..{:e} the kernel admits",
                    c * table_k1,
                    SCALE_RANGE[0],
                    SCALE_RANGE[1]
                ),
            });
        }
        scale.push(c);
    }
    let stats = |x: &mut dyn Iterator<Item = f64>| {
        let (mut lo, mut hi, mut sum, mut n) = (f64::INFINITY, 0.0f64, 0.0, 0usize);
        for v in x {
            (lo, hi, sum, n) = (lo.min(v), hi.max(v), sum + v, n + 1);
        }
        if n == 0 {
            [0.0; 3]
        } else {
            [lo, sum / n as f64, hi]
        }
    };
    let normal_stiffness = stats(&mut scale.iter().map(|c| c * table_k1));
    let report = PenaltyReport {
        alpha,
        height: stats(&mut heights.iter().copied()),
        normal_stiffness,
        table_over_mean: if normal_stiffness[1] > 0.0 {
            table_k1 / normal_stiffness[1]
        } else {
            0.0
        },
    };
    Ok(ScaledPenalty { scale, report })
}
