//! Crack and fragment statistics of the final state, for the summary.

use hfdem_kernel::Real;

use super::damage::fragment_labels;
use super::summary::Crack;
use crate::fragments::{self, Fragment};
use crate::insertion::CohesiveMesh;
use crate::solver::Model;

/// What the failed facets and the fragments of the final state say.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Fracture {
    /// Where the failed facets are.
    pub crack: Crack,
    /// Failed facets whose reference normal lies within 30 degrees of z.
    pub failed_within_30deg_of_z: usize,
    /// The fragments, in id order (`fragments.csv`).
    pub fragments: Vec<Fragment>,
}

impl Fracture {
    /// Fragment volumes (mm^3), largest first.
    pub fn volumes(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.fragments.iter().map(|f| f.volume).collect();
        v.sort_by(|a, b| b.total_cmp(a));
        v
    }
}

/// The statistics of a model's final state, whose last step was `dt`
/// (the fragments' velocities are the full-step ones of
/// [`Model::full_step_velocity`]).
pub fn fracture<T: Real>(model: &Model<T>, cmesh: &CohesiveMesh, area: f64, dt: f64) -> Fracture {
    let (labels, count) = fragment_labels(model, cmesh);
    let volumes: Vec<f64> = model.geo.iter().map(|g| g.volume.to_f64()).collect();
    let position: Vec<[f64; 3]> = model
        .x0
        .iter()
        .zip(&model.u)
        .map(|(x, u)| std::array::from_fn(|d| x[d] + u[d]))
        .collect();
    let velocity: Vec<[f64; 3]> = (0..model.v.len())
        .map(|i| model.full_step_velocity(i, dt))
        .collect();
    let nodes = fragments::Nodes {
        mass: &model.mass,
        position: &position,
        velocity: &velocity,
    };
    let cos30 = 30f64.to_radians().cos();
    let failed_z = (0..model.cohesive.len())
        .filter(|e| model.cohesive.failed(*e))
        .filter(|e| cmesh.cohesive[model.cohesive.source[*e] as usize].normal[2].abs() >= cos30)
        .count();
    Fracture {
        crack: crack(model, cmesh, area),
        failed_within_30deg_of_z: failed_z,
        fragments: fragments::table(&labels, count, &model.tets, &volumes, nodes),
    }
}

/// The crack pattern of the failed facets (see [`Crack`]).
fn crack<T: Real>(model: &Model<T>, cmesh: &CohesiveMesh, area: f64) -> Crack {
    let (mut a, mut az, mut azz, mut proj) = (0.0, 0.0, 0.0, 0.0);
    for e in (0..model.cohesive.len()).filter(|e| model.cohesive.failed(*e)) {
        let c = &cmesh.cohesive[model.cohesive.source[e] as usize];
        let z = c.nodes_a.iter().map(|v| cmesh.nodes[*v as usize][2]).sum::<f64>() / 3.0;
        a += c.area;
        az += c.area * z;
        azz += c.area * z * z;
        proj += c.area * c.normal[2].abs();
    }
    if a > 0.0 {
        let mean_z = az / a;
        Crack {
            mean_z,
            std_z: (azz / a - mean_z * mean_z).max(0.0).sqrt(),
            projected_area_ratio: proj / area,
            mean_abs_nz: proj / a,
        }
    } else {
        Crack::default()
    }
}
