//! Goal: extrinsic insertion's node splitting (`hfdem::solver::extrinsic`,
//! docs/theory.md#extrinsic-insertion, Node splitting) creates or loses
//! no mass or momentum, moves no tet corner, splits nodes only at the
//! facets just inserted, and keeps every cohesive element and its state
//! on its own facet, on models of one and of several parallel parts.
//!
//! Geometry: unstructured block 0.5 x 0.5 x 0.5 mm, h = 0.1 mm (1514
//! tets, two parallel parts), and 0.4 mm (773 tets, one part), every
//! interior facet a candidate, seeded random strengths (30-300 MPa) and a
//! seeded random velocity field (ChaCha8).
//!
//! Boundary conditions: the solver's (bottom u_z = 0 with two pins), the
//! top pulled at 1000 mm/s on top of the random velocities.
//!
//! Expected, across every rebuild: total mass and momentum unchanged to
//! 1e-12 (relative to the mass and to sum m |v|), each old node's mass
//! split among its copies to 1e-12, every tet corner's position,
//! displacement, velocity and boundary flags unchanged (bitwise), nodes
//! split only at the vertices of the facets just inserted, at most 3 new
//! nodes per facet, every element with its own facet's strength; every
//! element is the facet its `source` names and the states of the facets
//! inserted before stay on their facets. Without a rebuild (no node
//! split), the model is unchanged. The tolerance is in
//! `tests/reference/solver_extrinsic_insertion.json`.

use hfdem::insertion::{CohesiveMesh, Region, insert};
use hfdem::mesh::{BoxMethod, BoxSpec, TetMesh, box_mesh};
use hfdem::solver::Model;
use hfdem::solver::cohesive::{POINTS, Rule};
use hfdem::solver::extrinsic::{Extrinsic, ExtrinsicSpec};
use hfdem::solver::solid::Elastic;
use hfdem_kernel::{CohesiveLaw, LawParams, Softening};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

#[derive(serde::Deserialize)]
struct Reference {
    /// Relative change of mass and momentum across a rebuild.
    conservation_tolerance: f64,
}

fn reference() -> Reference {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/solver_extrinsic_insertion.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn start(
    mesh: &TetMesh,
    cands: &CohesiveMesh,
    region: Region,
    p: LawParams<f64>,
    strength: &[f64],
) -> (Extrinsic, Model) {
    let spec = ExtrinsicSpec {
        elastic: Elastic::ALUMINA,
        law: CohesiveLaw::new(p, Softening::Linear).unwrap(),
        strength,
        integration: Rule::Nodal,
        region,
        inserted_law: hfdem::solver::extrinsic::InsertedLaw::Rigid,
    };
    Extrinsic::start(mesh, cands, spec).unwrap()
}

/// What [`random_insertions`] measured.
#[derive(Default)]
struct Splits {
    tets: usize,
    parts: usize,
    candidates: usize,
    steps: u64,
    inserted: usize,
    events: usize,
    max_at_once: usize,
    nodes: [usize; 2],
    dt: f64,
    /// Worst relative change across a rebuild: total mass, momentum (over
    /// sum m |v|), an old node's mass against the sum of its copies'.
    worst_mass: f64,
    worst_momentum: f64,
    worst_node_mass: f64,
    /// Elements checked after rebuilds, and those whose `source` names
    /// another facet than their own (by their vertices).
    elements: usize,
    wrong_source: usize,
    /// States of facets inserted before a rebuild, and those not found
    /// on the same facet after it.
    carried: usize,
    wrong_state: usize,
}

/// The candidate facet of each set of vertex positions (sorted bit patterns).
fn facet_key(mut v: [[f64; 3]; 3]) -> [[u64; 3]; 3] {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v.map(|p| p.map(f64::to_bits))
}

/// Extrinsic insertion on every interior facet of `spec`'s block, seeded
/// random strengths in [30, 300] MPa, a seeded random velocity field of
/// components up to 3000 mm/s and the top pulled at 1000 mm/s, until a
/// quarter of the candidates are inserted; every rebuild checked (the
/// checks that must hold bitwise assert, the measures are returned).
fn random_insertions(spec: &BoxSpec, seed: u64) -> Splits {
    let mesh = box_mesh(spec).unwrap();
    let cands = insert(&mesh, &Region::All).unwrap();
    let nc = cands.cohesive.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut uniform = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let strength: Vec<f64> = (0..nc).map(|_| 30.0 + 270.0 * uniform()).collect();
    let (mut x, mut model) = start(&mesh, &cands, Region::All, LawParams::PAPER, &strength);
    for v in model.v.iter_mut() {
        *v = [0; 3].map(|_| 3000.0 * (2.0 * uniform() - 1.0));
    }
    let dt = 0.5 * x.bounded_critical_step().unwrap();
    let v0 = 1000.0;
    // Facet vertex positions, by candidate, and the candidate of each vertex set.
    let vertices: Vec<[[f64; 3]; 3]> = cands
        .cohesive
        .iter()
        .map(|c| c.nodes_a.map(|v| cands.nodes[v as usize]))
        .collect();
    let by_key: std::collections::HashMap<_, usize> = vertices
        .iter()
        .enumerate()
        .map(|(k, v)| (facet_key(*v), k))
        .collect();
    assert_eq!(by_key.len(), nc);
    let facet_of = |m: &Model, e: usize| by_key[&facet_key(m.cohesive.x0[e])];
    let momentum = |m: &Model| {
        let mut p = [0.0f64; 3];
        let mut scale = [0.0f64; 3];
        for (mass, v) in m.mass.iter().zip(&m.v) {
            for d in 0..3 {
                p[d] += mass * v[d];
                scale[d] += mass * v[d].abs();
            }
        }
        (p, scale)
    };
    let mut out = Splits {
        tets: model.tets.len(),
        candidates: nc,
        dt,
        ..Splits::default()
    };
    model.compute_forces(false);
    let target = nc / 4;
    while out.steps < 4000 && x.report().inserted < target {
        out.steps += 1;
        model.advance(dt, v0);
        let old = model.clone();
        let before = x.inserted().to_vec();
        let rebuilds_before = x.report().rebuilds;
        let done = x.step(&mut model).unwrap();
        let new_ids: Vec<usize> = (0..nc).filter(|k| x.inserted()[*k] && !before[*k]).collect();
        assert_eq!(done.inserted, new_ids.len());
        assert_eq!(model.tets.len(), old.tets.len());
        if done.inserted == 0 {
            assert_eq!(model.x0.len(), old.x0.len());
            assert_eq!(model.u, old.u);
            assert_eq!(model.v, old.v);
            model.compute_forces(false);
            continue;
        }
        out.events += 1;
        out.max_at_once = out.max_at_once.max(done.inserted);
        let (m0, m1) = (old.total_mass(), model.total_mass());
        out.worst_mass = out.worst_mass.max((m1 - m0).abs() / m0);
        let ((p0, scale), (p1, _)) = (momentum(&old), momentum(&model));
        for d in 0..3 {
            out.worst_momentum = out.worst_momentum.max((p1[d] - p0[d]).abs() / scale[d]);
        }
        // Corners: same position, displacement, velocity, flags; each new node part of one old node.
        let mut parent = vec![u32::MAX; model.x0.len()];
        for (nt, ot) in model.tets.iter().zip(&old.tets) {
            for l in 0..4 {
                let (nn, on) = (nt[l] as usize, ot[l] as usize);
                assert_eq!(model.x0[nn], old.x0[on]);
                assert_eq!(model.u[nn], old.u[on]);
                assert_eq!(model.v[nn], old.v[on]);
                assert_eq!(model.bc()[nn], old.bc()[on]);
                assert!(
                    parent[nn] == u32::MAX || parent[nn] == on as u32,
                    "node {nn} joins two old nodes"
                );
                parent[nn] = on as u32;
            }
        }
        assert!(parent.iter().all(|p| *p != u32::MAX), "a node of no tet");
        // Each old node's mass is shared among its copies; copies only at the new facets.
        let mut copies = vec![0usize; old.x0.len()];
        let mut mass = vec![0.0f64; old.x0.len()];
        for (nn, on) in parent.iter().enumerate() {
            copies[*on as usize] += 1;
            mass[*on as usize] += model.mass[nn];
        }
        for o in 0..old.x0.len() {
            assert!(copies[o] >= 1);
            out.worst_node_mass = out
                .worst_node_mass
                .max((mass[o] - old.mass[o]).abs() / old.mass[o]);
            if copies[o] > 1 {
                let p = old.x0[o];
                assert!(
                    new_ids.iter().any(|k| vertices[*k].contains(&p)),
                    "node {o} at {p:?} split but on no facet inserted this step"
                );
            }
        }
        assert!(model.x0.len() >= old.x0.len());
        let grown = model.x0.len() - old.x0.len();
        assert!(
            grown <= 3 * done.inserted,
            "{grown} new nodes for {} facets",
            done.inserted
        );
        // The elements are the inserted facets; each is the facet its source names.
        let mut element_of = vec![usize::MAX; nc];
        for e in 0..model.cohesive.len() {
            let k = facet_of(&model, e);
            assert!(x.inserted()[k], "element {e} on candidate {k}, not inserted");
            assert!(
                model.cohesive.strength[POINTS * e..POINTS * (e + 1)]
                    .iter()
                    .all(|v| *v == strength[k]),
                "element {e} on candidate {k} has not its strength"
            );
            element_of[k] = e;
            out.elements += 1;
            if model.cohesive.source[e] as usize != k {
                out.wrong_source += 1;
            }
        }
        // Elements join at a rebuild (an insertion that splits a node):
        // without one, the model is unchanged.
        if x.report().rebuilds > rebuilds_before {
            assert_eq!(model.cohesive.len(), x.inserted().iter().filter(|i| **i).count());
        } else {
            assert_eq!(model.x0.len(), old.x0.len());
            assert_eq!(model.cohesive.len(), old.cohesive.len());
        }
        // The states of the facets inserted before stay on their facets.
        for e in 0..old.cohesive.len() {
            let f = element_of[facet_of(&old, e)];
            out.carried += 1;
            if old.cohesive.state[POINTS * e..POINTS * (e + 1)]
                != model.cohesive.state[POINTS * f..POINTS * (f + 1)]
            {
                out.wrong_state += 1;
            }
        }
        model.compute_forces(false);
    }
    let report = x.report();
    out.parts = model.parts.len();
    out.inserted = report.inserted;
    out.nodes = [report.nodes_at_start, model.x0.len()];
    assert_eq!(report.events, out.events);
    assert!(
        out.inserted >= target,
        "only {} facets inserted in {} steps",
        out.inserted,
        out.steps
    );
    assert!(out.events >= 5, "only {} insertion events", out.events);
    println!(
        "block: {} tets, {} parts, {} candidates, dt {:.3e} s; {} steps, {} facets inserted in {} events (at most {} \
         at once), nodes {} -> {}; worst relative change: mass {:.2e}, momentum {:.2e}, a node's mass among its \
         copies {:.2e}; elements naming another facet {} of {}, states off their facet {} of {}",
        out.tets,
        out.parts,
        out.candidates,
        out.dt,
        out.steps,
        out.inserted,
        out.events,
        out.max_at_once,
        out.nodes[0],
        out.nodes[1],
        out.worst_mass,
        out.worst_momentum,
        out.worst_node_mass,
        out.wrong_source,
        out.elements,
        out.wrong_state,
        out.carried
    );
    out
}

fn block(l: f64, seed: u64) -> BoxSpec {
    BoxSpec {
        lx: l,
        ly: l,
        lz: l,
        h: 0.1,
        seed,
        method: BoxMethod::Unstructured,
    }
}

#[test]
fn insertion_conserves_mass_and_momentum() {
    let r = reference();
    let s = random_insertions(&block(0.5, 7), 0x4d4f_4d45);
    assert!(s.worst_mass <= r.conservation_tolerance, "mass {}", s.worst_mass);
    assert!(
        s.worst_momentum <= r.conservation_tolerance,
        "momentum {}",
        s.worst_momentum
    );
    assert!(
        s.worst_node_mass <= r.conservation_tolerance,
        "node mass {}",
        s.worst_node_mass
    );
}

#[test]
fn inserted_elements_keep_their_facet_and_state_on_one_part() {
    let s = random_insertions(&block(0.4, 3), 0x4f4e_4531);
    assert_eq!(s.parts, 1);
    assert!(s.carried > 0);
    assert_eq!(s.wrong_source, 0, "of {} elements", s.elements);
    assert_eq!(s.wrong_state, 0, "of {} carried states", s.carried);
}

/// Failed on 3755314 (120406 of 161423 element checks named the wrong
/// facet): with several parallel parts `Model::new` orders the cohesive
/// elements by part (`build::group_cohesive`), and `Extrinsic::model_of`
/// overwrote `source` with the candidate ids in candidate order, so
/// elements named other facets and `Extrinsic::insert` carried states to
/// the wrong facets. Fixed by mapping `source` through the candidates.
#[test]
fn inserted_elements_keep_their_facet_and_state_on_two_parts() {
    let s = random_insertions(&block(0.5, 7), 0x4d4f_4d45);
    assert!(s.parts > 1);
    assert!(s.carried > 0);
    assert_eq!(s.wrong_source, 0, "of {} elements", s.elements);
    assert_eq!(s.wrong_state, 0, "of {} carried states", s.carried);
}
