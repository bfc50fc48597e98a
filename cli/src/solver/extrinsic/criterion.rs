//! The insertion criterion (docs/theory.md#extrinsic-insertion): the
//! traction of an intact facet from the stresses of its two tets, and
//! the facets due for insertion.

use hfdem_kernel::{Real, Traction};
use rayon::prelude::*;

use super::Extrinsic;
use crate::mesh::dot;
use crate::solver::layout::{CHUNK, PARALLEL_PARTS};
use crate::solver::model::Model;
use crate::solver::solid;

/// Extrinsic insertion (docs/theory.md#extrinsic-insertion): the traction
/// on an intact facet of unit normal `n` between tets of stresses `a` and
/// `b` (Voigt xx, yy, zz, yz, xz, xy; MPa): the mean stress
/// `(sigma_a + sigma_b)/2` times `n`, as normal part `t . n` and the
/// magnitude of the shear part (in `shear1`; `shear2` = 0). The effective
/// traction of the criterion needs only these two.
pub fn facet_traction(a: &[f64; 6], b: &[f64; 6], n: [f64; 3]) -> Traction<f64> {
    let s: [f64; 6] = [0, 1, 2, 3, 4, 5].map(|k| 0.5 * (a[k] + b[k]));
    let t = [
        s[0] * n[0] + s[5] * n[1] + s[4] * n[2],
        s[5] * n[0] + s[1] * n[1] + s[3] * n[2],
        s[4] * n[0] + s[3] * n[1] + s[2] * n[2],
    ];
    let normal = dot(t, n);
    let shear = [0, 1, 2].map(|i| t[i] - normal * n[i]);
    Traction {
        normal,
        shear1: dot(shear, shear).sqrt(),
        shear2: 0.0,
    }
}

impl Extrinsic {
    /// The intact candidate facets whose traction reaches their strength
    /// at the model's displacements ([`hfdem_kernel::ExtrinsicLaw::inserts`]),
    /// in candidate order. Tet stresses and facet checks are in f64 and
    /// independent of one another, so the list is the same on any number
    /// of threads.
    pub(super) fn due<T: Real>(&mut self, model: &Model<T>) -> Vec<u32> {
        let parallel = model.parts.len() >= PARALLEL_PARTS;
        let (lambda, mu) = model.elastic.lame();
        let tet_stress = |t: usize| -> [f64; 6] {
            let g = model.geo[t].cast::<f64>();
            let u = model.tets[t].map(|v| model.u[v as usize]);
            solid::stress(lambda, mu, &solid::strain(&g, &u))
        };
        self.stress.resize(model.tets.len(), [0.0; 6]);
        if parallel {
            self.stress.par_chunks_mut(CHUNK).enumerate().for_each(|(c, s)| {
                s.iter_mut()
                    .enumerate()
                    .for_each(|(k, s)| *s = tet_stress(c * CHUNK + k))
            });
        } else {
            self.stress
                .iter_mut()
                .enumerate()
                .for_each(|(t, s)| *s = tet_stress(t));
        }
        let (stress, law) = (&self.stress, &self.law);
        let check = |(k, c): (usize, &super::Candidate)| {
            let t = facet_traction(&stress[c.tets[0] as usize], &stress[c.tets[1] as usize], c.normal);
            law.inserts(self.strength[k], &t).then_some(k as u32)
        };
        let open = |k: &(usize, &super::Candidate)| !self.inserted[k.0];
        if parallel {
            self.candidates
                .par_iter()
                .enumerate()
                .filter(open)
                .filter_map(check)
                .collect()
        } else {
            self.candidates
                .iter()
                .enumerate()
                .filter(open)
                .filter_map(check)
                .collect()
        }
    }

    /// True if some inserted facet is closed: the jump of a node pair along
    /// the facet's reference normal is negative (the contact penalty acts).
    pub(super) fn contact<T: Real>(&self, model: &Model<T>) -> bool {
        let c = &model.cohesive;
        (0..c.len()).any(|e| {
            let n = self.candidates[c.source[e] as usize].normal;
            let nodes = c.nodes[e];
            (0..3).any(|k| {
                let (a, b) = (model.u[nodes[k] as usize], model.u[nodes[3 + k] as usize]);
                dot([b[0] - a[0], b[1] - a[1], b[2] - a[2]], n) < 0.0
            })
        })
    }
}
