//! The seeded Poisson process of penny cracks in the specimen box
//! (docs/theory.md#flaw-model).

use rand_chacha::ChaCha12Rng;
use rand_core::{Rng, SeedableRng};

use super::{Flaw, FlawParams};

/// The ChaCha12 stream of the flaws: apart from stream 0, the Eq. (8)
/// facet strengths of the same seed.
pub const FLAW_STREAM: u64 = 0x666c_6177; // "flaw"

/// A uniform number in the open interval (0, 1): 53 bits centred in their
/// cell.
fn open_unit(rng: &mut ChaCha12Rng) -> f64 {
    ((rng.next_u64() >> 11) as f64 + 0.5) * (1.0 / 9_007_199_254_740_992.0)
}

/// The flaws of the specimen box `[0,size[0]] x [0,size[1]] x [0,size[2]]`
/// (mm) for `seed`: a Poisson process of density
/// `lambda = (2m+1)/V0 (sigma_i/sigma_0)^m`, its count exact by
/// exponential arrivals (unit-rate arrival times `t_k = sum -ln U` below
/// `lambda V`). Each flaw then takes six numbers of the stream, in order:
/// centre `(U lx, U ly, U lz)`; normal `z = 2U - 1`, `phi = 2 pi U`
/// (uniform on the sphere); radius `a_min U^(-2/m)`, the Pareto law
/// `P(radius >= a) = (a_min/a)^(m/2)`. Depends on `(params, size, seed)`
/// only, never on a mesh or on threads.
pub fn generate(params: &FlawParams, size: [f64; 3], seed: u64) -> Vec<Flaw> {
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    rng.set_stream(FLAW_STREAM);
    let mean = params.expected_count(size);
    let a_min = params.min_radius();
    let mut flaws = Vec::with_capacity((mean + 4.0 * mean.sqrt() + 1.0) as usize);
    let mut t = 0.0;
    loop {
        t -= open_unit(&mut rng).ln();
        if !(t <= mean) {
            break;
        }
        let centre = size.map(|l| open_unit(&mut rng) * l);
        let z = 2.0 * open_unit(&mut rng) - 1.0;
        let phi = 2.0 * core::f64::consts::PI * open_unit(&mut rng);
        let r = (1.0 - z * z).max(0.0).sqrt();
        let normal = [r * phi.cos(), r * phi.sin(), z];
        let radius = a_min * open_unit(&mut rng).powf(-2.0 / params.modulus);
        flaws.push(Flaw {
            centre,
            normal,
            radius,
        });
    }
    flaws
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flaws::tests::paper;

    #[test]
    fn generate_is_seeded_works() {
        let p = paper();
        let size = [1.5, 0.5, 2.5];
        let a = generate(&p, size, 3);
        assert_eq!(a, generate(&p, size, 3));
        assert_ne!(a, generate(&p, size, 4));
        for f in &a {
            assert!((0..3).all(|k| f.centre[k] > 0.0 && f.centre[k] < size[k]));
            let n2: f64 = f.normal.iter().map(|x| x * x).sum();
            assert!((n2 - 1.0).abs() < 1e-12);
            assert!(f.radius >= p.min_radius());
        }
    }

    #[test]
    fn generate_count_is_poisson_works() {
        // Mean and variance of the count over 400 seeds, both lambda V for a
        // Poisson count; standard errors sqrt(mu/400) and about
        // mu sqrt(2/400) (the count's variance estimator).
        let p = paper();
        let size = [1.5, 0.5, 2.5];
        let mu = p.expected_count(size);
        let n: Vec<f64> = (0..400).map(|s| generate(&p, size, s).len() as f64).collect();
        let mean = n.iter().sum::<f64>() / 400.0;
        let var = n.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 399.0;
        assert!((mean - mu).abs() < 4.0 * (mu / 400.0).sqrt(), "{mean} vs {mu}");
        assert!(
            (var - mu).abs() < 4.0 * mu * (2.0f64 / 400.0).sqrt(),
            "{var} vs {mu}"
        );
    }
}
