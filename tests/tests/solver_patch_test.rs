//! Goal: the patch test of the explicit solver. A uniform strain field is
//! reproduced exactly by the constant-strain tets, with or without cohesive
//! elements between them: every tet carries the same stress, the internal
//! forces vanish at every interior node, and the boundary forces are the
//! tractions of that stress.
//!
//! Geometry: unstructured box mesh 1.0 x 0.6 x 1.4 mm, h = 0.3 mm (the
//! built-in mesher), once with no cohesive elements (`Region::None`) and
//! once with one on every interior facet (`Region::All`).
//!
//! Boundary conditions: none are used; the displacement u = A x + b (A a
//! general non-symmetric gradient of size 1e-5; the jumps across the
//! cohesive elements are then exactly zero) is
//! imposed on every node and `Model::compute_forces` is evaluated once.
//!
//! Expected (exact, linear elasticity): stress = lambda tr(eps) I + 2 mu eps
//! with eps = sym(A), in every tet to round-off (1e-12 relative); interior
//! node forces 0 (1e-12 of a typical tet node force, sigma h^2), summed over
//! the split copies of each original node when cohesive elements are
//! inserted (the jumps are zero, so the cohesive forces are zero); sum of the node forces
//! of each boundary face node set equals the integral of sigma n over that
//! face, e.g. the z-forces on the top face sum to sigma_zz Lx Ly; strain
//! energy = V sigma:eps / 2; no cohesive energy.

use hfdem::insertion::{Region, insert};
use hfdem::mesh::{BoxMethod, BoxSpec, box_mesh};
use hfdem::scene::{Integration, Scene};
use hfdem::solver::solid::{self, Elastic};
use hfdem::solver::{Model, ModelSpec};
use hfdem_kernel::CohesiveLaw;

// Non-symmetric (a small rotation on top of the strain); eps_xz = eps_yz = 0
// so that the side faces carry no z traction and the top face's z-force
// is sigma_zz Lx Ly alone.
const A: [[f64; 3]; 3] = [
    [1.0e-5, 0.3e-5, -0.5e-5],
    [0.1e-5, -0.4e-5, 0.15e-5],
    [0.5e-5, -0.15e-5, 0.8e-5],
];
const B: [f64; 3] = [2e-4, -1e-4, 3e-4];

fn mesh() -> hfdem::mesh::TetMesh {
    box_mesh(&BoxSpec {
        lx: 1.0,
        ly: 0.6,
        lz: 1.4,
        h: 0.3,
        seed: 5,
        method: BoxMethod::Unstructured,
    })
    .unwrap()
}

fn check(region: Region, integration: Integration) {
    let cmesh = insert(&mesh(), &region).unwrap();
    let scene = Scene::default();
    let law = CohesiveLaw::new(scene.cohesive.params(), scene.cohesive.softening()).unwrap();
    let strength = vec![scene.cohesive.normal_strength; cmesh.cohesive.len()];
    let spec = ModelSpec {
        elastic: Elastic::ALUMINA,
        law,
        strength: &strength,
        integration: integration.into(),
        scale: &[],
    };
    let mut model = Model::new(&cmesh, spec).unwrap();
    for (u, x) in model.u.iter_mut().zip(&model.x0) {
        *u = [0, 1, 2].map(|i| B[i] + A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2]);
    }
    let (energy, rejected) = model.compute_forces(true);
    assert_eq!(rejected, 0);

    let (lambda, mu) = Elastic::ALUMINA.lame();
    let eps = [
        A[0][0],
        A[1][1],
        A[2][2],
        0.5 * (A[1][2] + A[2][1]),
        0.5 * (A[0][2] + A[2][0]),
        0.5 * (A[0][1] + A[1][0]),
    ];
    let sigma = solid::stress(lambda, mu, &eps);
    let smax = sigma.iter().fold(0.0f64, |a, s| a.max(s.abs()));
    // Every tet: the same strain and stress.
    let mut worst_stress = 0.0f64;
    for (tet, g) in model.tets.iter().zip(&model.geo) {
        let e = solid::strain(g, &tet.map(|v| model.u[v as usize]));
        let s = solid::stress(lambda, mu, &e);
        for k in 0..6 {
            worst_stress = worst_stress.max((s[k] - sigma[k]).abs() / smax);
        }
    }
    // Node forces: interior nodes zero; scale = a typical boundary node force.
    let [lx, ly, lz] = model.size;
    let tol = 1e-9 * lx.max(ly).max(lz);
    let on_boundary = |p: &[f64; 3]| (0..3).any(|a| p[a].abs() <= tol || (p[a] - model.size[a]).abs() <= tol);
    // A tet's node force is about sigma times a face area.
    let fscale = smax * ((lx * ly * lz) / model.tets.len() as f64).powf(2.0 / 3.0);
    // With cohesive elements every tet owns its nodes and a uniform strain
    // opens nothing, so the cohesive forces are zero and the tets' forces
    // must cancel over the copies of each original node.
    let mut by_parent = vec![[0.0f64; 3]; cmesh.parent.iter().max().map_or(0, |m| *m as usize + 1)];
    for (f, p) in model.force.iter().zip(&cmesh.parent) {
        for d in 0..3 {
            by_parent[*p as usize][d] += f[d];
        }
    }
    let mut x_parent = vec![[0.0f64; 3]; by_parent.len()];
    for (x, p) in model.x0.iter().zip(&cmesh.parent) {
        x_parent[*p as usize] = *x;
    }
    let mut worst_interior = 0.0f64;
    let mut interior = 0;
    for (f, x) in by_parent.iter().zip(&x_parent) {
        if !on_boundary(x) {
            interior += 1;
            worst_interior = worst_interior.max(f.iter().fold(0.0f64, |a, v| a.max(v.abs())) / fscale);
        }
    }
    // Top face: sum of z-forces = sigma_zz Lx Ly (traction of the face).
    let top = model.force_z(&model.top);
    let expected_top = sigma[2] * lx * ly;
    let bottom = model.force_z(&model.bottom);
    let volume: f64 = model.geo.iter().map(|g| g.volume).sum();
    let w = 0.5
        * volume
        * (sigma[0] * eps[0]
            + sigma[1] * eps[1]
            + sigma[2] * eps[2]
            + 2.0 * (sigma[3] * eps[3] + sigma[4] * eps[4] + sigma[5] * eps[5]));
    println!(
        "{region:?} {integration:?}: {} tets, {} nodes ({interior} interior mesh nodes), {} cohesive; \
         worst stress deviation {worst_stress:.2e} (rel.), worst interior force {worst_interior:.2e} \
         (rel.), top force {top:.9e} N vs sigma_zz A = {expected_top:.9e} N, bottom {bottom:.9e} N, \
         energy {:.9e} vs {w:.9e} N mm",
        model.tets.len(),
        model.x0.len(),
        model.cohesive.len(),
        energy.tets
    );
    assert!(interior > 0);
    assert!(worst_stress < 1e-12, "stress not uniform: {worst_stress:e}");
    assert!(worst_interior < 1e-12, "interior node force {worst_interior:e}");
    assert!(
        (top - expected_top).abs() < 1e-12 * expected_top.abs(),
        "{top} vs {expected_top}"
    );
    assert!(
        (bottom + expected_top).abs() < 1e-12 * expected_top.abs(),
        "{bottom}"
    );
    assert!((energy.tets - w).abs() < 1e-12 * w, "{} vs {w}", energy.tets);
    assert!(energy.cohesive.abs() < 1e-30 && energy.dissipated == 0.0);
}

#[test]
fn patch_test_continuum() {
    check(Region::None, Integration::Nodal);
}

#[test]
fn patch_test_all_facets_nodal() {
    check(Region::All, Integration::Nodal);
}

#[test]
fn patch_test_all_facets_gauss() {
    check(Region::All, Integration::Gauss);
}
