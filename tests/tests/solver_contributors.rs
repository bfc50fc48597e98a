//! Goal: a force that is neither a tet nor a cohesive facet joins the
//! model as a `Contributor`, with no edit of the block loop, the node
//! update or the explicit loop: its forces are in every step, its energy
//! in the account, its stiffness in the stable-step estimate.
//!
//! Geometry: the paper's specimen, Case 1 mesh (681 tets, fully split,
//! so the model has the face assembly and would fuse its steps), seed 1.
//!
//! Contributor: a linear spring from every node to its reference place,
//! `f = k u` (internal, resisting), k = 100 N/mm (about 1/20 of a tet's
//! stiffness, so that the step stays the tets' and facets').
//!
//! Expected: 40 steps of the model with the spring are bitwise the same
//! (displacements, velocities) as the model without it, stepped by hand:
//! `compute_forces`, the spring's `k u` added to every node, `advance`;
//! the spring's energy `k |u|^2 / 2` summed over the nodes in
//! `Energy::other`; the Gershgorin bound raised by at least `k / m` of
//! the lightest node; the power-iteration estimate raised, staying below
//! the bound, by at most `k max(1/m)` (what `M^-1 k I` can add to the
//! largest eigenvalue; 10 % allowed for the iteration's tolerance).

use hfdem::insertion::insert;
use hfdem::run::{build_model, scene_mesh, time_step};
use hfdem::scene::Scene;
use hfdem::solver::Model;
use hfdem::solver::contributor::{Contributor, NodeForceSink};

/// `f = k u` at every node.
#[derive(Debug, Clone)]
struct Spring {
    k: f64,
}

impl Contributor for Spring {
    fn add_forces(&mut self, u: &[[f64; 3]], force: &mut dyn NodeForceSink, energy: bool) -> f64 {
        let mut e = 0.0;
        for (i, ui) in u.iter().enumerate() {
            force.add(i, ui.map(|x| self.k * x));
            if energy {
                e += 0.5 * self.k * (ui[0] * ui[0] + ui[1] * ui[1] + ui[2] * ui[2]);
            }
        }
        e
    }

    fn stiffness_apply(&self, z: &[[f64; 3]], out: &mut [[f64; 3]]) {
        for (o, zi) in out.iter_mut().zip(z) {
            for d in 0..3 {
                o[d] += self.k * zi[d];
            }
        }
    }

    fn stiffness_rows(&self, rows: &mut [[f64; 3]]) {
        for r in rows {
            for x in r.iter_mut() {
                *x += self.k;
            }
        }
    }

    fn boxed(&self) -> Box<dyn Contributor> {
        Box::new(self.clone())
    }
}

const K: f64 = 100.0;

fn model() -> (Model, f64) {
    let scene = Scene::default();
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    let model = build_model(&scene, &cmesh).unwrap().model;
    let dt = time_step(&scene, &model).dt;
    (model, dt)
}

#[test]
fn a_contributor_joins_every_step_works() {
    let (plain, dt) = model();
    assert!(
        plain.faces.is_some(),
        "the test needs a model that would fuse its steps"
    );
    let mut with = plain.clone();
    with.contributors.push(Box::new(Spring { k: K }));
    let mut by_hand = plain.clone();
    // A start away from rest, so that the spring pulls from the first step.
    for m in [&mut with, &mut by_hand] {
        for (u, x) in m.u.iter_mut().zip(&m.x0) {
            *u = [1e-5 * x[1], -1e-5 * x[0], 2e-5 * x[2]];
        }
    }
    for step in 0..40 {
        with.forces_then_advance(dt, 10.0);
        by_hand.compute_forces(false);
        for (f, u) in by_hand.force.iter_mut().zip(&by_hand.u) {
            for d in 0..3 {
                f[d] += K * u[d];
            }
        }
        by_hand.advance(dt, 10.0);
        let bits =
            |m: &Model| -> Vec<u64> { m.u.iter().chain(&m.v).flatten().map(|x| x.to_bits()).collect() };
        assert!(
            bits(&with) == bits(&by_hand),
            "step {step}: the spring's forces are not in the step"
        );
    }
    let (e, _) = with.compute_forces(true);
    let expected: f64 = with
        .u
        .iter()
        .map(|u| 0.5 * K * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]))
        .sum();
    assert!(
        expected > 0.0 && (e.other - expected).abs() <= 1e-12 * expected,
        "{} {expected}",
        e.other
    );
    let (e_plain, _) = by_hand.compute_forces(true);
    assert_eq!(e_plain.other, 0.0);
}

#[test]
fn a_contributor_stiffens_the_stable_step_works() {
    let (plain, _) = model();
    let mut with = plain.clone();
    with.contributors.push(Box::new(Spring { k: K }));
    let max_inv_mass = plain.inv_mass.iter().fold(0.0f64, |a, b| a.max(*b));
    let (bound_plain, bound_with) = (plain.omega2_bound(), with.omega2_bound());
    assert!(
        bound_with - bound_plain >= 0.999 * K * max_inv_mass,
        "{bound_plain} {bound_with}"
    );
    let (power_plain, _) = plain.omega2_power(5000, 1e-10);
    let (power_with, _) = with.omega2_power(5000, 1e-10);
    let shift = power_with - power_plain;
    assert!(
        shift > 0.0 && power_with <= bound_with,
        "{power_plain} {power_with} {bound_with}"
    );
    assert!(
        shift <= 1.1 * K * max_inv_mass,
        "{shift} against {}",
        K * max_inv_mass
    );
}
