//! Extrinsic insertion (docs/theory.md#extrinsic-insertion): the run
//! starts on the conforming mesh, with shared nodes and no cohesive
//! element, and a cohesive element is inserted at a candidate facet in
//! the step where the traction the bulk puts on it reaches its Eq. (8)
//! strength (the kernel's [`ExtrinsicLaw::inserts`]).
//!
//! Each step, before the forces: [`criterion`] computes every intact
//! candidate facet's traction from the stresses of its two tets and lists
//! the facets due, in facet order; [`topology`] says whether they split a
//! node; if so, [`split`] rebuilds the model with every cracked facet
//! inserted, the nodes split where the tets around them are now
//! disconnected, every state carried over. The candidate facets are
//! those of the scene's region, in the order (and with the Eq. (8)
//! strengths) of the intrinsic run's elements, so that the same seed gives
//! both runs the same facet strengths.

mod criterion;
mod split;
mod topology;

use hfdem_kernel::{CohesiveLaw, ExtrinsicLaw, Real};

use super::cohesive::Rule;
use super::model::Model;
use super::solid::Elastic;
use crate::Error;
use crate::insertion::{CohesiveElement, CohesiveMesh, Region, insert_with};
use crate::mesh::{Facets, TetMesh};
use topology::Stars;

pub use criterion::facet_traction;

/// The law of the inserted facets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InsertedLaw {
    /// The kernel's extrinsic law ([`ExtrinsicLaw`]): no elastic branch.
    #[default]
    Rigid,
    /// The intrinsic law (Eqs. 1-6) with the opening shifted by the
    /// insertion traction over the penalty (docs/theory.md#shifted-insertion):
    /// the element starts on its elastic branch at that traction.
    Shifted,
}

/// What extrinsic insertion needs besides the mesh.
#[derive(Debug, Clone, Copy)]
pub struct ExtrinsicSpec<'a> {
    /// Bulk material.
    pub elastic: Elastic,
    /// The intrinsic law of the same parameters: its penalty `K1` is the
    /// contact of closed cracks, and its stable-step estimate with every
    /// candidate facet inserted bounds the step once a crack closes.
    pub law: CohesiveLaw<f64>,
    /// Normal strength of each candidate facet (MPa), in the order of the
    /// candidates' cohesive mesh ([`crate::insertion::insert`] on the region).
    pub strength: &'a [f64],
    /// Facet rule of the inserted elements.
    pub integration: Rule,
    /// Where facets may crack.
    pub region: Region,
    /// The law of the inserted facets.
    pub inserted_law: InsertedLaw,
}

/// One candidate facet.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Candidate {
    /// Its index among the mesh's interior facets ([`TetMesh::facets`]).
    interior: u32,
    /// Tets A and B.
    tets: [u32; 2],
    /// Tet A and its local face.
    face: (u32, u8),
    /// Reference unit normal from A to B.
    normal: [f64; 3],
}

/// What extrinsic insertion reports.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct InsertionReport {
    /// Candidate facets (interior facets of the region).
    pub candidates: usize,
    /// Facets inserted.
    pub inserted: usize,
    /// Steps in which some facet was inserted.
    pub events: usize,
    /// Of those, the steps whose insertions split a node and rebuilt the
    /// model (the others' elements join at the next rebuild: until a node
    /// splits their jumps are zero).
    pub rebuilds: usize,
    /// Step of the first insertion (0: none).
    pub first_step: u64,
    /// Wall time from the first step to the first insertion (s): the
    /// loop on the conforming mesh.
    pub seconds_to_first: f64,
    /// Nodes of the conforming mesh the run started on.
    pub nodes_at_start: usize,
    /// Wall time spent checking the criterion (s).
    pub criterion_seconds: f64,
    /// Wall time spent splitting and rebuilding the model (s).
    pub split_seconds: f64,
    /// Step at which the step bound by the inserted facets first took
    /// over (0: never).
    pub bounded_step_from: u64,
    /// Steps taken at the bounded step (the young ones included).
    pub bounded_steps: u64,
    /// Steps taken at the young-facet fraction of it.
    pub young_steps: u64,
    /// Changes of step (to the bounded one and back).
    pub step_changes: u64,
    /// The critical step with the undamaged penalty on every candidate
    /// facet, which bounds the step while facets are active or closed
    /// (s; 0: not needed).
    pub bounded_critical_step: f64,
}

/// What one step of insertion did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepInsertions {
    /// Facets inserted this step.
    pub inserted: usize,
    /// Some inserted facet that can open (a node pair split) has not
    /// failed: its secant and contact stiffness bound the step.
    pub active: bool,
    /// Some inserted facet that can open is young: a point not failed whose
    /// largest opening is below `s/K1` (its secant exceeds the penalty).
    /// Never with the shifted law, whose stiffness never exceeds it.
    pub young: bool,
    /// Some inserted facet that can open is closed (normal opening < 0 at
    /// a node pair): the contact penalty bounds the step.
    pub contact: bool,
}

/// Extrinsic insertion over a run (see the module docs).
#[derive(Debug, Clone)]
pub struct Extrinsic {
    mesh: TetMesh,
    /// Its facets, paired once.
    facets: Facets,
    /// Its vertex stars: which insertions split a node.
    stars: Stars,
    candidates: Vec<Candidate>,
    strength: Vec<f64>,
    inserted: Vec<bool>,
    /// Per-tet stresses of the last check (scratch).
    stress: Vec<[f64; 6]>,
    /// Their Frobenius norms (MPa; scratch).
    norm: Vec<f64>,
    /// The largest opening of each inserted candidate's points at the
    /// last step (mm).
    largest_opening: Vec<f64>,
    /// The smallest strength of the intact candidates (MPa; infinite if
    /// none is left).
    weakest_intact: f64,
    law: ExtrinsicLaw<f64>,
    intrinsic: CohesiveLaw<f64>,
    inserted_law: InsertedLaw,
    elastic: Elastic,
    integration: Rule,
    steps: u64,
    /// When the first step began.
    started: Option<std::time::Instant>,
    report: InsertionReport,
}

impl Extrinsic {
    /// Extrinsic insertion on `mesh` (conforming) and the model it starts
    /// from: the conforming mesh, no cohesive element. `candidates` is
    /// the cohesive mesh of the region (its elements are the candidate
    /// facets, in order). Fails on a mesh the insertion refuses, on
    /// strengths of another count, or on a law the extrinsic law refuses.
    pub fn start(
        mesh: &TetMesh,
        candidates: &CohesiveMesh,
        spec: ExtrinsicSpec<'_>,
    ) -> Result<(Self, Model<f64>), Error> {
        if spec.strength.len() != candidates.cohesive.len() {
            return Err(Error::InvalidValue {
                field: "strengths".into(),
                reason: format!(
                    "{} strengths for {} candidate facets",
                    spec.strength.len(),
                    candidates.cohesive.len()
                ),
            });
        }
        let law = ExtrinsicLaw::new(spec.law.params()).map_err(|e| Error::InvalidValue {
            field: "cohesive".into(),
            reason: format!("the extrinsic law refuses these parameters: {e}"),
        })?;
        // The interior index of each candidate, in the insertion's order.
        let facets = mesh.facets()?;
        let mut interior = Vec::with_capacity(candidates.cohesive.len());
        let conforming = insert_with(mesh, &facets, |i, centroid| {
            if spec.region.contains(centroid) {
                interior.push(i as u32);
            }
            false
        })?;
        if interior.len() != candidates.cohesive.len() {
            return Err(Error::InvalidValue {
                field: "cohesive.region".into(),
                reason: format!(
                    "{} facets of the region, but {} candidate elements",
                    interior.len(),
                    candidates.cohesive.len()
                ),
            });
        }
        let candidates: Vec<Candidate> = interior
            .iter()
            .zip(&candidates.cohesive)
            .map(|(i, c): (&u32, &CohesiveElement)| Candidate {
                interior: *i,
                tets: c.tets,
                face: (c.tets[0], c.faces[0]),
                normal: c.normal,
            })
            .collect();
        let mut candidate_of = vec![u32::MAX; facets.interior.len()];
        for (k, i) in interior.iter().enumerate() {
            candidate_of[*i as usize] = k as u32;
        }
        let pairs: Vec<([u32; 2], [u8; 2])> = facets
            .interior
            .iter()
            .map(|(a, b)| ([a.tet, b.tet], [a.face, b.face]))
            .collect();
        let x = Extrinsic {
            stars: Stars::new(mesh, &pairs, &candidate_of),
            facets,
            mesh: mesh.clone(),
            inserted: vec![false; candidates.len()],
            report: InsertionReport {
                candidates: candidates.len(),
                nodes_at_start: conforming.nodes.len(),
                ..InsertionReport::default()
            },
            candidates,
            strength: spec.strength.to_vec(),
            stress: Vec::new(),
            norm: Vec::new(),
            largest_opening: vec![0.0; spec.strength.len()],
            weakest_intact: spec.strength.iter().copied().fold(f64::INFINITY, f64::min),
            law,
            intrinsic: spec.law,
            inserted_law: spec.inserted_law,
            elastic: spec.elastic,
            integration: spec.integration,
            steps: 0,
            started: None,
        };
        let model = x.model_of(&conforming, &[])?;
        Ok((x, model))
    }

    /// One step of insertion, at the current displacements and before the
    /// forces: the candidate facets whose traction reaches their strength
    /// are inserted (the model rebuilt with its nodes split if one of them
    /// splits a node, see [`topology`]). Also says whether inserted facets
    /// are active, young or closed (after the insertion).
    pub fn step<T: Real>(&mut self, model: &mut Model<T>) -> Result<StepInsertions, Error> {
        self.steps += 1;
        let t = std::time::Instant::now();
        self.started.get_or_insert(t);
        let due = self.due(model);
        self.report.criterion_seconds += t.elapsed().as_secs_f64();
        if !due.is_empty() {
            let t = std::time::Instant::now();
            for k in &due {
                self.inserted[*k as usize] = true;
            }
            self.weakest_intact = self
                .strength
                .iter()
                .zip(&self.inserted)
                .filter(|(_, i)| !**i)
                .fold(f64::INFINITY, |m, (s, _)| m.min(*s));
            let faces: Vec<(u32, u8)> = due.iter().map(|k| self.candidates[*k as usize].face).collect();
            if self.stars.splits(&self.mesh, &faces, &self.inserted) {
                self.rebuild(model)?;
                self.report.rebuilds += 1;
            }
            self.report.split_seconds += t.elapsed().as_secs_f64();
            self.report.events += 1;
            self.report.inserted += due.len();
            if self.report.first_step == 0 {
                self.report.first_step = self.steps;
                self.report.seconds_to_first = self.started.map_or(0.0, |t0| t0.elapsed().as_secs_f64());
            }
        }
        let (active, young, contact) = self.activity(model);
        Ok(StepInsertions {
            inserted: due.len(),
            active,
            young,
            contact,
        })
    }

    /// Records the step rule of this step: `bounded` (the step bound by
    /// the inserted facets, of critical step `critical`, s) or not, at its
    /// `young` fraction or not, and whether the step changed.
    pub fn record_step(&mut self, bounded: bool, young: bool, changed: bool, critical: f64) {
        let r = &mut self.report;
        if bounded {
            r.bounded_steps += 1;
            r.young_steps += u64::from(young);
            if r.bounded_step_from == 0 {
                r.bounded_step_from = self.steps;
                r.bounded_critical_step = critical;
            }
        }
        r.step_changes += u64::from(changed);
    }

    /// The critical step (s) once facets are inserted: that of the model
    /// with every candidate facet inserted and its undamaged penalty (`K1`
    /// normal, `K2` shear), by power iteration. It bounds the contact
    /// penalty `K1` of any set of closed cracks (the shear penalty only
    /// adds to it) and the unloading secant `s (1 - D)/d_max` of an
    /// inserted facet once `d_max` exceeds `s/K1`
    /// (docs/theory.md#extrinsic-insertion). With the shifted law each
    /// element enters at its onset and softens along a slope of up to
    /// `r/(1 - r)` times its penalty, `r = (s/s_limit)^2/(1 + MIN_SOFTENING)`
    /// the ratio of its onset to its final opening in the worse pure mode
    /// ([`softening_factor`]); where that exceeds one the element's
    /// penalty is scaled by it here, so that the bounded step resolves the
    /// softening too (docs/theory.md#shifted-insertion).
    pub fn bounded_critical_step(&self) -> Result<f64, Error> {
        let all = insert_with(&self.mesh, &self.facets, |i, _| {
            self.candidates
                .binary_search_by_key(&(i as u32), |c| c.interior)
                .is_ok()
        })?;
        let scale: Vec<f64> = match self.inserted_law {
            InsertedLaw::Shifted => {
                let limit = self.intrinsic.strength_limit();
                let factors: Vec<f64> = self
                    .strength
                    .iter()
                    .map(|s| softening_factor(*s, limit))
                    .collect();
                if factors.iter().all(|c| *c == 1.0) {
                    Vec::new()
                } else {
                    factors
                }
            }
            InsertedLaw::Rigid => Vec::new(),
        };
        let model = Model::new(
            &all,
            super::ModelSpec {
                elastic: self.elastic,
                law: self.intrinsic,
                strength: &self.strength,
                integration: self.integration,
                scale: &scale,
            },
        )?;
        let (omega2, _) = model.omega2_power(5000, 1e-7);
        Ok(2.0 / omega2.sqrt())
    }

    /// What insertion did so far.
    pub fn report(&self) -> InsertionReport {
        self.report
    }

    /// The candidate facets' inserted flags, in candidate order.
    pub fn inserted(&self) -> &[bool] {
        &self.inserted
    }

    /// The candidate facets' strengths (MPa).
    pub fn strengths(&self) -> &[f64] {
        &self.strength
    }

    /// The f64 extrinsic law of the criterion.
    pub fn law(&self) -> &ExtrinsicLaw<f64> {
        &self.law
    }
}

/// How much steeper than its penalty an element of normal strength `s`
/// softens once it is past its onset, for a law of strength limit `limit`
/// (linear softening, the worse pure mode): the slope `s/(delta_c -
/// delta_0)` over the penalty is `r/(1 - r)`, `r = delta_0/delta_c =
/// (s/limit)^2/(1 + MIN_SOFTENING)`; at least one. Used by
/// [`Extrinsic::bounded_critical_step`] for the shifted law, whose
/// elements enter at their onset (docs/theory.md#shifted-insertion).
pub fn softening_factor(s: f64, limit: f64) -> f64 {
    let r = (s / limit).powi(2) / (1.0 + hfdem_kernel::MIN_SOFTENING);
    if r.is_finite() && r < 1.0 {
        (r / (1.0 - r)).max(1.0)
    } else {
        1.0 / hfdem_kernel::MIN_SOFTENING
    }
}

#[cfg(test)]
mod tests {
    use super::softening_factor;

    #[test]
    fn softening_factor_is_one_up_to_half_the_final_opening_and_steep_at_the_limit() {
        let margin = 1.0 + hfdem_kernel::MIN_SOFTENING;
        // r = 1/2 exactly: slope equal to the penalty.
        let half = (0.5 * margin).sqrt();
        assert!((softening_factor(half, 1.0) - 1.0).abs() < 1e-12);
        assert_eq!(softening_factor(0.3, 1.0), 1.0);
        // r = 3/4: slope three times the penalty.
        assert!((softening_factor((0.75 * margin).sqrt(), 1.0) - 3.0).abs() < 1e-12);
        // At the limit, r = 1/(1 + MIN_SOFTENING): 1/MIN_SOFTENING.
        assert!((softening_factor(1.0, 1.0) - 1.0 / hfdem_kernel::MIN_SOFTENING).abs() < 1e-6);
        assert_eq!(softening_factor(f64::NAN, 1.0), 1.0 / hfdem_kernel::MIN_SOFTENING);
    }
}
