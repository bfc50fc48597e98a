//! Goal (issue 20): a crack carries compression through the contact of
//! its faces and no tension.
//!
//! Geometry: the paper's specimen on the structured mesh (cubes split
//! into tets, h = 0.25 mm, so that the facets of the plane z = Lz/2 are
//! a plane of the mesh), intrinsic cohesive elements, Gauss integration
//! (the element-by-element path, whose states can be set from outside).
//! The pre-crack: every cohesive element in the plane z = Lz/2 failed
//! (damage 1 at its points).
//!
//! Loading: the top face driven at +-V = 100 mm/s from rest for the
//! time a wave needs to cross the specimen 16 times, the bottom fixed;
//! the top reaction averaged over the second half (eight crossings, so
//! that the ringing of a free piece, started by the jump to V, averages
//! out).
//!
//! Expected: in compression the cracked block carries what the intact
//! one does, within 2 % (the crack's faces in contact take the undamaged
//! normal penalty K1; only their shear stiffness is gone, which the
//! Poisson coupling at the plane feels a little); in tension it carries
//! under 1 % of what the intact one does (the pieces above the crack
//! move with the top).

use hfdem::insertion::insert;
use hfdem::run::{build_model, scene_mesh, time_step};
use hfdem::scene::{Integration, Scene};
use hfdem::solver::Model;

const V: f64 = 100.0;

fn specimen(cracked: bool) -> (Model, f64, f64) {
    let mut scene = Scene::default();
    scene.mesh.structured = true;
    scene.mesh.h = Some(0.25);
    scene.cohesive.integration = Integration::Gauss;
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    let mut model = build_model(&scene, &cmesh).unwrap().model;
    assert!(model.faces.is_none(), "the test needs the element path");
    let lz = model.size[2];
    let zmin = model.x0.iter().map(|x| x[2]).fold(f64::INFINITY, f64::min);
    let mid = zmin + 0.5 * lz;
    let mut cut = 0;
    if cracked {
        let c = &mut model.cohesive;
        for e in 0..c.nodes.len() {
            let on_plane = c.nodes[e][..3]
                .iter()
                .all(|&n| (model.x0[n as usize][2] - mid).abs() < 1e-9);
            if on_plane {
                for g in 0..3 {
                    c.state[3 * e + g].damage = 1.0;
                }
                c.elastic[e] = false;
                cut += 1;
            }
        }
        assert!(cut > 0, "no facet in the plane z = {mid}");
    }
    let dt = time_step(&scene, &model).dt;
    (model, dt, lz)
}

/// Mean top reaction (N) over the second half of the loading.
fn reaction(cracked: bool, v: f64) -> f64 {
    let (mut model, dt, lz) = specimen(cracked);
    // Wave speed of alumina, about 1e7 mm/s.
    let steps = (16.0 * lz / 1.0e7 / dt) as usize;
    let top = model.top.clone();
    let mut sum = 0.0;
    let mut count = 0;
    model.compute_forces(false);
    for step in 0..steps {
        model.advance(dt, v);
        model.compute_forces(false);
        if step >= steps / 2 {
            sum += model.force_z(&top);
            count += 1;
        }
    }
    sum / count as f64
}

#[test]
fn a_crack_carries_compression_and_no_tension_works() {
    let (push_intact, push_cracked) = (reaction(false, -V), reaction(true, -V));
    let (pull_intact, pull_cracked) = (reaction(false, V), reaction(true, V));
    println!(
        "compression: intact {push_intact:.4e} N, cracked {push_cracked:.4e} N; \
         tension: intact {pull_intact:.4e} N, cracked {pull_cracked:.4e} N"
    );
    assert!(
        push_intact < 0.0 && pull_intact > 0.0,
        "{push_intact} {pull_intact}"
    );
    let ratio = push_cracked / push_intact;
    assert!((ratio - 1.0).abs() <= 0.02, "compression ratio {ratio}");
    let ratio = pull_cracked / pull_intact;
    assert!(ratio.abs() <= 0.01, "tension ratio {ratio}");
}
