//! Goal: fragment-fragment contact (issue 20, `hfdem::solver::contact`)
//! as a contributor of a whole model: two fragments thrown at each other
//! rebound with momentum and energy kept and no deep interpenetration,
//! bitwise the same on 1 and 2 threads; an intact block feels no contact
//! at all (a default model with contact steps exactly as without); bad
//! parameters are refused by name.
//!
//! Geometry (collision): two cubes of side L = 0.5 mm, each meshed by the
//! box mesher (h = 0.125 mm, seed 1) with every interior facet cohesive
//! (intact: the fragments are fully split blocks, as the paper's), the
//! second a copy of the first translated by (L + gap, 0.031 L, 0.027 L),
//! gap = 1e-4 mm: no mesh edge of one block lines up with the other's,
//! and the offset is small enough that the impact hardly spins them (at
//! 0.3 L the spin took 40 % of the rebound). Parts of 128 tets, so the
//! model's assembly runs in parallel on 2 threads. Every node free; the
//! first cube at +V x, the second at -V x, V = 500 mm/s.
//!
//! Contact: penalty k = 200 N/mm per pair (with the 357 pairs that touch
//! at once, a contact spring that lasts about five times a wave's
//! crossing of a block, so that little of the impact is left ringing),
//! depth cap 0.005 mm (a sixth of the smallest tet altitude, 0.029 mm), skin
//! 0.005 mm.
//!
//! Expected:
//! - total momentum (full-step velocities) constant to round-off: below
//!   1e-12 of one block's |p| (the contact's forces sum to zero by the
//!   barycentric weights, the tets' and facets' by construction);
//! - the first block's x-momentum reversed: at the end below -0.9 of its
//!   initial value (the rest rings in the blocks or spins them; measured
//!   -0.974);
//! - energy (kinetic + tets + facets + damage + contact) within 1e-3 of
//!   the initial kinetic energy throughout. Why 1e-3: the
//!   central-difference error of the energy at full steps is of order
//!   (omega dt)^2 for the modes the impact excites, and the contact force
//!   is the gradient of k g^2 / 2 up to the normal's rotation (relative
//!   order g / h, below 1e-3 here); a bookkeeping error (the contact
//!   energy left out, say) is of the order of the energy itself;
//! - the deepest penetration below a tenth of the cap (so no node ever
//!   reaches it) and of the order of the spring estimate;
//! - 1 and 2 threads: the same displacements, bit for bit.

use hfdem::insertion::{Region, insert};
use hfdem::mesh::{BoxMethod, BoxSpec, TetMesh, box_mesh};
use hfdem::run::{build_model, facet_strengths, scene_mesh, time_step};
use hfdem::scene::Scene;
use hfdem::solver::contact::{Contact, ContactError, ContactParams};
use hfdem::solver::contributor::{Contributor, ForceArray};
use hfdem::solver::{Model, ModelSpec};

const L: f64 = 0.5;
const GAP: f64 = 1e-4;
const V: f64 = 500.0;
const PARAMS: ContactParams = ContactParams {
    penalty: 200.0,
    skin: 0.005,
    depth: 0.005,
};

/// The two cubes, a small gap apart along x, fully split, every node free.
fn two_blocks() -> Model {
    let spec = BoxSpec {
        lx: L,
        ly: L,
        lz: L,
        h: 0.125,
        seed: 1,
        method: BoxMethod::Unstructured,
    };
    let a = box_mesh(&spec).unwrap();
    let shift = [L + GAP, 0.031 * L, 0.027 * L];
    let n = a.nodes.len() as u32;
    let mut mesh = TetMesh {
        nodes: a.nodes.clone(),
        tets: a.tets.clone(),
        tags: a.tags.clone(),
    };
    mesh.nodes
        .extend(a.nodes.iter().map(|p| [0, 1, 2].map(|d| p[d] + shift[d])));
    mesh.tets.extend(a.tets.iter().map(|t| t.map(|v| v + n)));
    mesh.tags.extend(&a.tags);
    let cmesh = insert(&mesh, &Region::All).unwrap();
    let scene = Scene::default();
    let (law, strengths) = facet_strengths(&scene, &cmesh, &[]).unwrap();
    let spec = ModelSpec {
        elastic: scene.elastic(),
        law,
        strength: &strengths.strength,
        integration: scene.cohesive.integration.into(),
        scale: &[],
    };
    let mut model = Model::with_part_tets(&cmesh, spec, 128).unwrap();
    model.update_bc(|flags| flags.fill(0));
    model
}

/// Whether node `i` is in the first cube.
fn first(model: &Model, i: usize) -> bool {
    model.x0[i][0] < L + 0.5 * GAP
}

/// Momentum along x (N s) of the nodes `pick` selects, full-step velocities.
fn momentum_x(model: &Model, dt: f64, pick: impl Fn(usize) -> bool) -> f64 {
    (0..model.x0.len())
        .filter(|i| pick(*i))
        .map(|i| model.mass[i] * model.full_step_velocity(i, dt)[0])
        .sum()
}

/// The contact of a model.
fn contact(model: &Model) -> Contact {
    Contact::new(&model.x0, &model.tets, PARAMS).unwrap()
}

/// What a collision run measured.
#[derive(Debug)]
struct Collision {
    /// Largest |energy - E0| / E0 over the run.
    energy: f64,
    /// Largest |total momentum| over one block's initial |p|.
    momentum: f64,
    /// The first block's x-momentum at the end over its initial one.
    reversal: f64,
    /// Deepest penetration (mm), most pairs in contact at once, steps in
    /// contact, broad-phase builds.
    deepest: f64,
    most: usize,
    touching: usize,
    builds: usize,
    /// The final displacements' bits.
    bits: Vec<u64>,
}

/// A copy of the model's contact evaluated at the model's displacements
/// after each step: it sees what the model's own copy sees (the same
/// displacements at the same steps), and its counters can be read.
struct Probe {
    contact: Contact,
    scratch: Vec<[f64; 3]>,
}

impl Probe {
    fn new(model: &Model) -> Self {
        Probe {
            contact: contact(model),
            scratch: vec![[0.0; 3]; model.x0.len()],
        }
    }

    /// The contact's energy at the model's displacements.
    fn look(&mut self, model: &Model) -> f64 {
        self.contact
            .add_forces(&model.u, &mut ForceArray(&mut self.scratch), true)
    }
}

/// Steps the thrown blocks until the contact has been over for as many
/// steps as it lasted (at most `max` steps).
fn collide(model: &mut Model, dt: f64, max: usize) -> Collision {
    let mut probe = Probe::new(model);
    let e0 = model.kinetic(dt);
    let p0 = momentum_x(model, dt, |i| first(model, i));
    let (mut energy, mut momentum, mut deepest) = (0.0f64, 0.0f64, 0.0f64);
    let (mut most, mut touching, mut after) = (0, 0, 0);
    model.compute_forces(false);
    probe.look(model);
    for step in 0..max {
        model.advance(dt, 0.0);
        let check = step % 10 == 0;
        let (mut e, _) = model.compute_forces(check);
        let stored = probe.look(model);
        let c = &probe.contact;
        deepest = deepest.max(c.deepest());
        most = most.max(c.active());
        if c.active() > 0 {
            touching += 1;
        } else if touching > 0 {
            after += 1;
        }
        if check {
            assert_eq!(e.other, stored, "the model's contact and the probe differ");
            e.kinetic = model.kinetic(dt);
            energy = energy.max((e.total() - e0).abs() / e0);
            momentum = momentum.max(momentum_x(model, dt, |_| true).abs() / p0.abs());
        }
        if touching > 0 && after > touching {
            break;
        }
    }
    let p1 = momentum_x(model, dt, |i| first(model, i));
    Collision {
        energy,
        momentum,
        reversal: p1 / p0,
        deepest,
        most,
        touching,
        builds: probe.contact.builds(),
        bits: model.u.iter().flatten().map(|x| x.to_bits()).collect(),
    }
}

#[test]
fn two_fragments_thrown_at_each_other_rebound_works() {
    let mut model = two_blocks();
    model.contributors.push(Box::new(contact(&model)));
    let dt = time_step(&Scene::default(), &model).dt;
    for i in 0..model.x0.len() {
        model.v[i] = if first(&model, i) {
            [V, 0.0, 0.0]
        } else {
            [-V, 0.0, 0.0]
        };
    }
    assert!(
        model.parts.len() >= 3,
        "{} parts: the 2-thread run would be serial",
        model.parts.len()
    );
    let max = (4.0 * GAP / (2.0 * V) / dt) as usize + 20_000;
    let runs: Vec<Collision> = [1, 2]
        .into_iter()
        .map(|threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| collide(&mut model.clone(), dt, max))
        })
        .collect();
    let r = &runs[0];
    let tets = model.tets.len();
    let altitude = model
        .geo
        .iter()
        .map(|g| g.min_altitude())
        .fold(f64::INFINITY, f64::min);
    let crossing = L / Scene::default().elastic().wave_speed();
    println!(
        "collision: smallest tet altitude {altitude:.3e} mm (cap {:.1e}); contact {:.3e} s, {:.1} wave crossings of a block",
        PARAMS.depth,
        r.touching as f64 * dt,
        r.touching as f64 * dt / crossing
    );
    assert!(
        PARAMS.depth <= 0.25 * altitude,
        "the cap is not well below the tets"
    );
    let mass: f64 = model.total_mass();
    println!(
        "collision: {tets} tets, {} parts, dt {dt:.3e} s; {} steps in contact, at most {} pairs, {} builds; \
         energy error {:.3e}, momentum drift {:.3e}, x-momentum of the first block {:.4} of the initial, \
         deepest {:.3e} mm",
        model.parts.len(),
        r.touching,
        r.most,
        r.builds,
        r.energy,
        r.momentum,
        r.reversal,
        r.deepest
    );
    assert!(r.bits == runs[1].bits, "1 and 2 threads differ");
    assert!(r.touching > 0, "no contact");
    assert!(r.momentum <= 1e-12, "momentum drift {}", r.momentum);
    assert!(r.reversal < -0.9, "momentum ratio {}", r.reversal);
    assert!(r.energy <= 1e-3, "energy error {}", r.energy);
    // Spring estimate: the relative speed 2V over omega = sqrt(n k / mu),
    // mu = M/4 the reduced mass of the two blocks of M/2.
    let estimate = 2.0 * V / (r.most as f64 * PARAMS.penalty / (0.25 * mass)).sqrt();
    assert!(r.deepest <= 0.1 * PARAMS.depth, "deepest {}", r.deepest);
    assert!(
        r.deepest <= 10.0 * estimate,
        "deepest {} against {estimate}",
        r.deepest
    );
}

/// Steps `model` `steps` times at `dt`, the top driven at `v_top`, by
/// hand (forces, then the node update: the path of a model with a
/// contributor); the displacements' bits after each step, and the
/// probe's largest active count and its builds.
fn drive(model: &mut Model, dt: f64, v_top: f64, steps: usize, probe: Option<&mut Probe>) -> Vec<u64> {
    let mut probe = probe;
    model.compute_forces(false);
    let mut bits = Vec::new();
    for _ in 0..steps {
        model.advance(dt, v_top);
        model.compute_forces(false);
        if let Some(p) = probe.as_deref_mut() {
            let e = p.look(model);
            assert_eq!((p.contact.active(), e), (0, 0.0), "an intact neighbour touched");
        }
        bits.extend(model.u.iter().flatten().map(|x| x.to_bits()));
    }
    bits
}

#[test]
fn an_intact_block_feels_no_contact_works() {
    // The paper's specimen, Case 1 (fully split, every cohesive element
    // intact), loaded in tension then in compression at 5000 mm/s for
    // the time a wave needs to cross it twice: strains of 1e-3, far into
    // the cohesive elements' penalty (they open) but short of damage.
    let scene = Scene::default();
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    let plain = build_model(&scene, &cmesh).unwrap().model;
    let dt = time_step(&scene, &plain).dt;
    let lz = plain.size[2];
    let steps = (2.0 * lz / 1.0e7 / dt) as usize;
    for v in [5000.0, -5000.0] {
        let mut with = plain.clone();
        with.contributors.push(Box::new(contact(&with)));
        let mut probe = Probe::new(&with);
        let a = drive(&mut plain.clone(), dt, v, steps, None);
        let b = drive(&mut with, dt, v, steps, Some(&mut probe));
        let c = &probe.contact;
        let dt_with = time_step(&scene, &with).dt;
        println!(
            "  stable step with the contact {:.4} of the step without",
            dt_with / dt
        );
        println!(
            "intact, v_top {v}: {} tets, {steps} steps, {} surface faces, {} candidate pairs, {} refused by the rule, \
             {} builds, none touching; elongation {:.3e} mm",
            with.tets.len(),
            c.surfaces().faces.len(),
            c.candidates(),
            c.refused(),
            c.builds(),
            with.elongation()
        );
        assert!(
            c.candidates() > 0 && c.refused() > 0,
            "the rule was not exercised"
        );
        assert!(a == b, "contact changed an intact model");
        let damaged = (0..with.cohesive.len())
            .filter(|e| with.cohesive.damaged(*e))
            .count();
        let failed = (0..with.cohesive.len())
            .filter(|e| with.cohesive.failed(*e))
            .count();
        println!("  {damaged} cohesive elements damaged, {failed} failed");
        assert_eq!(failed, 0, "the load broke the block");
    }
}

#[test]
fn bad_parameters_are_refused_by_name_works() {
    let model = two_blocks();
    for (field, bad) in [
        ("penalty", 0.0),
        ("penalty", f64::NAN),
        ("skin", -1e-3),
        ("skin", f64::INFINITY),
        ("depth", 0.0),
    ] {
        let mut p = PARAMS;
        match field {
            "penalty" => p.penalty = bad,
            "skin" => p.skin = bad,
            _ => p.depth = bad,
        }
        let err = Contact::new(&model.x0, &model.tets, p).unwrap_err();
        assert!(
            matches!(err, ContactError::Parameter(f, _) if f == field),
            "{err}"
        );
        assert!(err.to_string().contains(field), "{err}");
    }
}

/// The steps timed by the cost measurement (callgrind's
/// `--toggle-collect` names it).
#[inline(never)]
fn steps_for_cost(model: &mut Model, dt: f64, steps: usize, fused: bool) {
    for _ in 0..steps {
        if fused {
            model.forces_then_advance(dt, 0.0);
        } else {
            model.compute_forces(false);
            model.advance(dt, 0.0);
        }
    }
}

/// Cost of the contact (run by hand, see BENCHMARKS.md#contact):
/// `HFDEM_CONTACT_COST` = `model:mode`, model `intact` (Case 1, 681 tets,
/// every node free, a random-free uniform drift so nothing touches) or
/// `collision` (the two blocks, stepped from 150 steps before the impact
/// through it), mode `fused` (no contact, the default fused step),
/// `plain` (no contact, forces then update) or `contact`.
#[test]
#[ignore = "a measurement: run under callgrind by hand"]
fn contact_cost() {
    let what = std::env::var("HFDEM_CONTACT_COST").unwrap_or_else(|_| "intact:contact".into());
    let (name, mode) = what.split_once(':').expect("model:mode");
    let scene = Scene::default();
    let (mut model, steps) = match name {
        "intact" => {
            let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
            let mut m = build_model(&scene, &cmesh).unwrap().model;
            m.update_bc(|flags| flags.fill(0));
            for v in &mut m.v {
                *v = [V, 0.0, 0.0];
            }
            (m, 300)
        }
        "collision" => {
            let mut m = two_blocks();
            for i in 0..m.x0.len() {
                m.v[i] = if first(&m, i) {
                    [V, 0.0, 0.0]
                } else {
                    [-V, 0.0, 0.0]
                };
            }
            (m, 450)
        }
        _ => panic!("model {name}"),
    };
    let dt = time_step(&scene, &model).dt;
    if mode == "contact" {
        model.contributors.push(Box::new(contact(&model)));
    }
    model.compute_forces(false);
    let t = std::time::Instant::now();
    steps_for_cost(&mut model, dt, steps, mode == "fused");
    let ns = t.elapsed().as_secs_f64() * 1e9 / (steps * model.tets.len()) as f64;
    let mut probe = Probe::new(&model);
    probe.look(&model);
    println!(
        "{name}:{mode}: {} tets, {steps} steps, {ns:.1} ns per tet-step; {} surface nodes, {} faces, {} candidate pairs",
        model.tets.len(),
        probe.contact.surfaces().nodes.len(),
        probe.contact.surfaces().faces.len(),
        probe.contact.candidates()
    );
}
