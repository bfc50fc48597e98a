//! Mesh generation plus cohesive insertion for the h = 0.075 mm specimen
//! (Table 2 case 4: 1.5 x 0.5 x 2.5 mm, about 25k tets and 50k cohesive
//! elements). Issue 3 target: under 1 s. Also prints the memory of the
//! inserted mesh per tet.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hfdem::insertion::{CohesiveElement, CohesiveMesh, Region, insert};
use hfdem::mesh::{TetMesh, box_mesh, paper_case};

/// Heap bytes of the mesh before and after insertion.
fn bytes(m: &TetMesh, c: &CohesiveMesh) -> (usize, usize) {
    let before = m.nodes.len() * 24 + m.tets.len() * (16 + 4);
    let after =
        c.nodes.len() * (24 + 4) + c.tets.len() * (16 + 4) + c.cohesive.len() * size_of::<CohesiveElement>();
    (before, after)
}

fn mesh(c: &mut Criterion) {
    let spec = paper_case(4, 0).unwrap();
    let m = box_mesh(&spec).unwrap();
    let coh = insert(&m, &Region::All).unwrap();
    let (before, after) = bytes(&m, &coh);
    eprintln!(
        "case 4 (h = {} mm): {} nodes, {} tets, {} cohesive; {:.0} B/tet before insertion, {:.0} B/tet after ({} B per cohesive element)",
        spec.h,
        m.nodes.len(),
        m.tets.len(),
        coh.cohesive.len(),
        before as f64 / m.tets.len() as f64,
        after as f64 / m.tets.len() as f64,
        size_of::<CohesiveElement>()
    );
    let mut g = c.benchmark_group("mesh");
    g.sample_size(10);
    g.bench_function("box_mesh_case4", |b| {
        b.iter(|| box_mesh(black_box(&spec)).unwrap())
    });
    g.bench_function("insert_all_case4", |b| {
        b.iter(|| insert(black_box(&m), &Region::All).unwrap())
    });
    g.bench_function("box_mesh_plus_insert_case4", |b| {
        b.iter(|| {
            let m = box_mesh(black_box(&spec)).unwrap();
            insert(&m, &Region::All).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, mesh);
criterion_main!(benches);
