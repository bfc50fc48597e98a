//! Per-facet strengths: each cohesive element draws its Eq. (8) strength
//! from its own reference facet area through the kernel sampler.

use rayon::prelude::*;

use crate::Error;
use crate::insertion::CohesiveMesh;

/// Cohesive elements per parallel chunk.
const CHUNK: usize = 4096;

/// Eq. (8): `s_i = s0 ((-ln(1-U_i)) / (A_i/A0)^(m0/ma))^(1/m0)` for every
/// cohesive element `i` of `mesh` (MPa), with `A_i` its reference area and
/// `U_i` number `i` of the ChaCha12 stream of `seed`
/// ([`hfdem_kernel::Weibull::facet_strengths`]). Element `i`'s strength
/// depends only on `(seed, i, A_i)`: not on thread count or chunking.
pub fn assign_strengths(
    mesh: &CohesiveMesh,
    weibull: &hfdem_kernel::Weibull<f64>,
    seed: u64,
) -> Result<Vec<f64>, Error> {
    let areas = mesh.areas();
    let mut out = vec![0.0; areas.len()];
    out.par_chunks_mut(CHUNK)
        .zip(areas.par_chunks(CHUNK))
        .enumerate()
        .try_for_each(|(c, (o, a))| weibull.facet_strengths(seed, (c * CHUNK) as u64, a, o))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::insertion::{Region, insert};
    use crate::mesh::{BoxMethod, BoxSpec, box_mesh};
    use hfdem_kernel::{Weibull, WeibullParams};

    #[test]
    fn assign_strengths_matches_serial_works() {
        let m = box_mesh(&BoxSpec {
            lx: 1.0,
            ly: 1.0,
            lz: 2.0,
            h: 0.1,
            seed: 7,
            method: BoxMethod::Unstructured,
        })
        .unwrap();
        let c = insert(&m, &Region::All).unwrap();
        assert!(c.cohesive.len() > CHUNK, "needs several chunks");
        let w = Weibull::new(WeibullParams::PAPER).unwrap();
        let par = assign_strengths(&c, &w, 11).unwrap();
        let mut ser = vec![0.0; c.cohesive.len()];
        w.facet_strengths(11, 0, &c.areas(), &mut ser).unwrap();
        assert_eq!(par, ser);
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        assert_eq!(one.install(|| assign_strengths(&c, &w, 11).unwrap()), ser);
    }

    #[test]
    fn assign_strengths_zero_area_fails() {
        let mut c = CohesiveMesh::default();
        c.cohesive.push(crate::insertion::CohesiveElement {
            tets: [0, 1],
            faces: [0, 0],
            nodes_a: [0, 1, 2],
            nodes_b: [3, 4, 5],
            area: 0.0,
            normal: [0.0, 0.0, 1.0],
        });
        let w = Weibull::new(WeibullParams::PAPER).unwrap();
        assert!(assign_strengths(&c, &w, 1).is_err());
    }
}
