//! Goal: every cohesive element gets its Eq. (8) strength from its own
//! facet area through the kernel sampler, independently of thread count and
//! order.
//!
//! Geometry: Table 2 case 2 mesh (1.5 x 0.5 x 2.5 mm), full insertion,
//! Table 1 Weibull parameters (m0 = 11, sigma_0 = 440 MPa, A0 = 0.013 mm^2,
//! m_a = -11).
//! Expected: strengths equal `Weibull::facet_strengths(seed, 0, areas)`
//! element by element (the unit test in `cli/src/strength.rs` also checks 1
//! against 2 threads); each equals the kernel's draw
//! for that element alone (index i, area A_i); the fraction below 350 MPa
//! is near the Eq. (8) CDF averaged over the facet areas (binomial 4 sigma).

use hfdem::insertion::{Region, insert};
use hfdem::mesh::{box_mesh, paper_case};
use hfdem::strength::assign_strengths;
use hfdem_kernel::{Weibull, WeibullParams};

#[test]
fn strengths_match_the_kernel_sampler_per_element() {
    let m = box_mesh(&paper_case(2, 0).unwrap()).unwrap();
    let c = insert(&m, &Region::All).unwrap();
    let w = Weibull::new(WeibullParams::PAPER).unwrap();
    let areas = c.areas();
    let mut want = vec![0.0; areas.len()];
    w.facet_strengths(2023, 0, &areas, &mut want).unwrap();
    assert_eq!(assign_strengths(&c, &w, 2023).unwrap(), want);
    for i in [0, 1, areas.len() / 2, areas.len() - 1] {
        let mut one = [0.0];
        w.facet_strengths(2023, i as u64, &areas[i..=i], &mut one)
            .unwrap();
        assert_eq!(one[0], want[i], "element {i}");
    }
    let below = want.iter().filter(|&&s| s < 350.0).count() as f64;
    let expect: f64 = areas.iter().map(|&a| w.strength_cdf(350.0, a).unwrap()).sum();
    let n = areas.len() as f64;
    let p = expect / n;
    assert!(
        (below - expect).abs() < 4.0 * (n * p * (1.0 - p)).sqrt(),
        "{below} vs {expect}"
    );
    let other = assign_strengths(&c, &w, 2024).unwrap();
    assert_ne!(other, want);
}
