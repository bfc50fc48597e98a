//! What the cohesive elements of a model say about the damage: counts,
//! the largest damage of each tet, the fragments.

use hfdem_kernel::Real;

use crate::fragments;
use crate::insertion::CohesiveMesh;
use crate::solver::Model;

/// Damaged and failed cohesive elements.
pub fn count_damage<T: Real>(model: &Model<T>) -> (usize, usize) {
    let c = &model.cohesive;
    let mut damaged = 0;
    let mut failed = 0;
    for e in 0..c.len() {
        damaged += usize::from(c.damaged(e));
        failed += usize::from(c.failed(e));
    }
    (damaged, failed)
}

/// Tet-wise largest damage of its cohesive faces.
pub fn tet_damage<T: Real>(model: &Model<T>, cmesh: &CohesiveMesh) -> Vec<f64> {
    let mut d = vec![0.0f64; model.tets.len()];
    for (e, source) in model.cohesive.source.iter().enumerate() {
        let de = model.cohesive.damage(e);
        for t in cmesh.cohesive[*source as usize].tets {
            d[t as usize] = d[t as usize].max(de);
        }
    }
    d
}

/// Fragment label of every tet and the fragment count.
pub fn fragment_labels<T: Real>(model: &Model<T>, cmesh: &CohesiveMesh) -> (Vec<u32>, usize) {
    let c = &model.cohesive;
    let links = (0..c.len())
        .filter(|e| !c.failed(*e))
        .map(|e| cmesh.cohesive[c.source[e] as usize].tets);
    fragments::label(model.tets.len(), &model.tets, model.x0.len(), links)
}
