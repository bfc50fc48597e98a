//! The insertion criterion (docs/theory.md#extrinsic-insertion): the
//! traction of an intact facet from the stresses of its two tets, and
//! the facets due for insertion.

use hfdem_kernel::{Real, Traction};
use rayon::prelude::*;

use super::Extrinsic;
use crate::mesh::dot;
use crate::solver::cohesive::POINTS;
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
    let (normal, shear) = mean_traction(a, b, n);
    Traction {
        normal,
        shear1: dot(shear, shear).sqrt(),
        shear2: 0.0,
    }
}

/// The mean-stress traction of [`facet_traction`] as its normal part
/// `t . n` and its shear vector `t - (t . n) n`.
fn mean_traction(a: &[f64; 6], b: &[f64; 6], n: [f64; 3]) -> (f64, [f64; 3]) {
    let s: [f64; 6] = [0, 1, 2, 3, 4, 5].map(|k| 0.5 * (a[k] + b[k]));
    let t = [
        s[0] * n[0] + s[5] * n[1] + s[4] * n[2],
        s[5] * n[0] + s[1] * n[1] + s[3] * n[2],
        s[4] * n[0] + s[3] * n[1] + s[2] * n[2],
    ];
    let normal = dot(t, n);
    (normal, [0, 1, 2].map(|i| t[i] - normal * n[i]))
}

/// The squared Frobenius norm of a symmetric tensor in Voigt order.
fn frobenius2(s: &[f64; 6]) -> f64 {
    s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])
}

impl Extrinsic {
    /// The intact candidate facets whose traction reaches their strength
    /// at the model's displacements ([`hfdem_kernel::ExtrinsicLaw::inserts`]),
    /// in candidate order; none, without looking at the facets, if no
    /// tet's stress could reach the weakest intact facet's strength. Tet stresses and facet checks are in f64 and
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
        self.norm.resize(model.tets.len(), 0.0);
        // Each tet's stress and its Frobenius norm; the chunk's largest.
        let fill = |c: usize, (s, n): (&mut [[f64; 6]], &mut [f64])| {
            s.iter_mut().zip(n).enumerate().fold(0.0f64, |m, (k, (s, n))| {
                *s = tet_stress(c * CHUNK + k);
                *n = frobenius2(s).sqrt();
                m.max(*n)
            })
        };
        let largest = if parallel {
            self.stress
                .par_chunks_mut(CHUNK)
                .zip(self.norm.par_chunks_mut(CHUNK))
                .enumerate()
                .map(|(c, s)| fill(c, s))
                .reduce(|| 0.0, f64::max)
        } else {
            self.stress
                .chunks_mut(CHUNK)
                .zip(self.norm.chunks_mut(CHUNK))
                .enumerate()
                .fold(0.0, |m, (c, s)| m.max(fill(c, s)))
        };
        // |sigma n| <= the Frobenius norm of the mean stress <= the larger
        // of the two tets', and t_eff <= |t| max(1, 1/beta): a facet whose
        // strength exceeds that bound is not due, and none is if the
        // weakest intact one is not (the margin covers the rounding of
        // both sides).
        let widen = 1.0f64.max(1.0 / self.law.beta()) * (1.0 + 1e-9);
        if largest * widen < self.weakest_intact {
            return Vec::new();
        }
        let (stress, norm, law) = (&self.stress, &self.norm, &self.law);
        let check = |(k, c): (usize, &super::Candidate)| {
            let [a, b] = c.tets.map(|t| t as usize);
            if norm[a].max(norm[b]) * widen < self.strength[k] {
                return None;
            }
            let t = facet_traction(&stress[a], &stress[b], c.normal);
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

    /// Extrinsic insertion (docs/theory.md#extrinsic-insertion): the
    /// traction (MPa, global frame) candidate `k` carries from its
    /// insertion until it first opens, from the stresses of the last
    /// check: the bulk traction `t = sigma n` without its compressive
    /// normal part, `<t_n> n + t_s`, scaled to the effective traction of
    /// the facet's strength (the law's envelope at zero opening); zero if
    /// that part is zero.
    pub(super) fn insertion_traction(&self, k: usize) -> [f64; 3] {
        let c = &self.candidates[k];
        let [a, b] = c.tets.map(|t| t as usize);
        let (Some(sa), Some(sb)) = (self.stress.get(a), self.stress.get(b)) else {
            return [0.0; 3];
        };
        let n = c.normal;
        let (tn, shear) = mean_traction(sa, sb, n);
        let effective = self.law.effective_traction(&Traction {
            normal: tn,
            shear1: dot(shear, shear).sqrt(),
            shear2: 0.0,
        });
        if !(effective > 0.0 && effective.is_finite()) {
            return [0.0; 3];
        }
        let scale = self.strength[k] / effective;
        [0, 1, 2].map(|i| scale * (tn.max(0.0) * n[i] + shear[i]))
    }

    /// What the inserted facets that can open (some node pair split) say
    /// of the step: `(active, young, contact)`, some such facet is still
    /// active (a point with D < 1), some is young (not yet opened, or its
    /// largest opening grew since the last step and is still below `s/K1`,
    /// where its unloading secant `s (1 - D)/d_max` exceeds the penalty: a
    /// facet about to open or opening for the first time; one whose
    /// opening stopped there is not), some is
    /// closed (the jump of a node pair along the facet's reference normal
    /// is negative: the contact penalty acts, failed or not).
    pub(super) fn activity<T: Real>(&mut self, model: &Model<T>) -> (bool, bool, bool) {
        let c = &model.cohesive;
        let k1 = self.law.params().normal_stiffness;
        let (mut active, mut young, mut contact) = (false, false, false);
        for e in 0..c.len() {
            let nodes = c.nodes[e];
            if (0..3).all(|k| nodes[k] == nodes[3 + k]) {
                continue;
            }
            active |= !c.failed(e);
            let id = c.source[e] as usize;
            let onset = self.strength[id] / k1;
            let points = &c.state[POINTS * e..POINTS * (e + 1)];
            let largest = points.iter().fold(0.0f64, |m, s| m.max(s.max_opening.to_f64()));
            let last = core::mem::replace(&mut self.largest_opening[id], largest);
            young |= self.inserted_law == super::InsertedLaw::Rigid
                && (largest > last || !(largest > 0.0))
                && points
                    .iter()
                    .any(|s| s.damage.to_f64() < 1.0 && s.max_opening.to_f64() < onset);
            let n = self.candidates[c.source[e] as usize].normal;
            contact |= (0..3).any(|k| {
                let (a, b) = (model.u[nodes[k] as usize], model.u[nodes[3 + k] as usize]);
                dot([b[0] - a[0], b[1] - a[1], b[2] - a[2]], n) < 0.0
            });
        }
        (active, young, contact)
    }
}
