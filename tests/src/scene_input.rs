//! The invariant of the scene input, checked by the `scene_file` fuzz
//! target and by the replay of its corpus: any text either is refused with
//! a message, or is a scene whose run starts and whose first steps stay
//! finite (or stop with a message of their own, such as an instability
//! report).
//!
//! Scenes that name a mesh file are only parsed and validated (the Gmsh
//! reader has its own target, and a fuzzed path may name any file); a run
//! is started only where the mesh is small (at most [`MAX_TETS`] tets by
//! the validation's estimate), and it stops after about [`STEPS`] steps.

use std::path::Path;

use hfdem::insertion::insert;
use hfdem::mesh::paper_case;
use hfdem::run::{Quiet, build_model, run, scene_mesh, time_step};
use hfdem::scene::Scene;

/// Largest estimated mesh a fuzzed scene is run on.
pub const MAX_TETS: f64 = 3000.0;
/// Steps a fuzzed scene is run for (about: the intrinsic model's step).
pub const STEPS: f64 = 20.0;

/// Tets of the scene's box mesh by the validation's rule of thumb
/// (8.5 per h^3 of volume); `None` for a mesh file.
fn estimated_tets(scene: &Scene) -> Option<f64> {
    if scene.mesh.file.is_some() {
        return None;
    }
    let h = match scene.mesh.h {
        Some(h) => h,
        None => paper_case(scene.mesh.case, 1).ok()?.h,
    };
    let s = scene.specimen;
    Some(8.5 * s.lx * s.ly * s.lz / (h * h * h))
}

/// See the module documentation.
pub fn scene_file(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut scene = match Scene::from_toml(text, Path::new("fuzz.toml")) {
        Ok(s) => s,
        Err(e) => {
            assert!(!e.to_string().trim().is_empty(), "a refusal without a message");
            return;
        }
    };
    if estimated_tets(&scene).is_none_or(|n| n > MAX_TETS) {
        return;
    }
    scene.threads = 1;
    scene.output.checkpoint_every = None;
    // The first steps: the intrinsic model's step times STEPS.
    let dt = scene_mesh(&scene)
        .and_then(|mesh| insert(&mesh, &scene.cohesive.region))
        .and_then(|cmesh| build_model(&scene, &cmesh))
        .map(|built| time_step(&scene, &built.model).dt);
    let dt = match dt {
        Ok(dt) => dt,
        Err(e) => {
            assert!(
                !e.to_string().trim().is_empty(),
                "a set-up failure without a message"
            );
            return;
        }
    };
    assert!(dt.is_finite() && dt > 0.0, "time step {dt}");
    scene.loading.end_time = STEPS * dt;
    match run(&scene, &mut Quiet, false) {
        Ok(r) => {
            let s = &r.summary;
            assert!(s.steps >= 1, "no step taken");
            for (what, x) in [
                ("peak stress", s.peak_stress),
                ("external work", s.external_work),
                ("kinetic energy", s.energy.kinetic),
                ("dissipated energy", s.energy.dissipated),
                ("balance error", s.max_balance_error),
            ] {
                assert!(x.is_finite(), "{what} = {x}");
            }
            for row in &r.rows {
                assert!(row.stress.is_finite() && row.strain.is_finite(), "row {row:?}");
            }
        }
        Err(e) => assert!(
            !e.to_string().trim().is_empty(),
            "a run failure without a message"
        ),
    }
}
