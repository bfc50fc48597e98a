//! Crack and fragment statistics of the final state, for the summary.

use hfdem_kernel::Real;

use super::damage::fragment_labels;
use super::observer::{Observer, StepView};
use super::summary::Crack;
use crate::Error;
use crate::fragments;
use crate::insertion::CohesiveMesh;
use crate::solver::Model;

/// What the failed facets and the fragments of the final state say.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Fracture {
    /// Where the failed facets are.
    pub crack: Crack,
    /// Failed facets whose reference normal lies within 30 degrees of z.
    pub failed_within_30deg_of_z: usize,
    /// Fragments.
    pub fragments: usize,
    /// Fragment volumes (mm^3), largest first.
    pub volumes: Vec<f64>,
}

/// Observer that takes the [`Fracture`] statistics of the final state.
#[derive(Debug, Clone)]
pub struct FractureStats<'a> {
    cmesh: &'a CohesiveMesh,
    area: f64,
    fracture: Fracture,
}

impl<'a> FractureStats<'a> {
    /// Statistics of a specimen of this cross-section (mm^2).
    pub fn new(cmesh: &'a CohesiveMesh, area: f64) -> Self {
        FractureStats {
            cmesh,
            area,
            fracture: Fracture::default(),
        }
    }

    /// The statistics (all zero before the loop finished).
    pub fn into_fracture(self) -> Fracture {
        self.fracture
    }
}

impl<T: Real> Observer<T> for FractureStats<'_> {
    fn observe(&mut self, _: &StepView<'_, T>) -> Result<(), Error> {
        Ok(())
    }

    fn finish(&mut self, last: &StepView<'_, T>) -> Result<(), Error> {
        if let Some(model) = last.model {
            self.fracture = fracture(model, self.cmesh, self.area);
        }
        Ok(())
    }
}

/// The statistics of a model's state.
fn fracture<T: Real>(model: &Model<T>, cmesh: &CohesiveMesh, area: f64) -> Fracture {
    let (labels, count) = fragment_labels(model, cmesh);
    let volumes = fragments::volumes(&labels, count, model.geo.iter().map(|g| g.volume.to_f64()));
    let cos30 = 30f64.to_radians().cos();
    let failed_z = (0..model.cohesive.len())
        .filter(|e| model.cohesive.failed(*e))
        .filter(|e| cmesh.cohesive[model.cohesive.source[*e] as usize].normal[2].abs() >= cos30)
        .count();
    Fracture {
        crack: crack(model, cmesh, area),
        failed_within_30deg_of_z: failed_z,
        fragments: count,
        volumes,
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
