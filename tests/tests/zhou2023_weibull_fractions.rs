//! Goal: the Eq. (8) facet-strength sampler reproduces the paper's Figure 5.
//!
//! Setup: 10^6 strengths at facet area A = 0.01268 mm^2 (Case 2), A0 =
//! 0.013 mm^2, sigma_0 = 440 MPa, m_a = -11, for m0 = 9..13, drawn from the
//! seeded ChaCha12 stream of `Weibull::facet_strengths`.
//! Expected: the fractions below 350 MPa are 12.2, 9.9, 7.9, 6.4, 5.1 %
//! (Figure 5), each within +-0.15 % (tests/reference/zhou2023_figure5.json),
//! and the samples pass a Kolmogorov-Smirnov test against `strength_cdf`
//! (D_n below the 0.1 % critical value 1.949/sqrt(n)).

use hfdem_kernel::{Weibull, WeibullParams};
use serde::Deserialize;

#[derive(Deserialize)]
struct Case {
    modulus: f64,
    fraction_below: f64,
}

#[derive(Deserialize)]
struct Reference {
    area_mm2: f64,
    ref_area_mm2: f64,
    scale_mpa: f64,
    area_modulus: f64,
    threshold_mpa: f64,
    samples: usize,
    tolerance: f64,
    cases: Vec<Case>,
}

fn reference() -> Reference {
    let text = include_str!("../reference/zhou2023_figure5.json");
    serde_json::from_str(text).expect("reference file parses")
}

fn sample(r: &Reference, modulus: f64, seed: u64) -> (Weibull<f64>, Vec<f64>) {
    let w = Weibull::new(WeibullParams {
        modulus,
        scale: r.scale_mpa,
        ref_area: r.ref_area_mm2,
        area_modulus: r.area_modulus,
    })
    .unwrap();
    let areas = vec![r.area_mm2; r.samples];
    let mut s = vec![0.0; r.samples];
    w.facet_strengths(seed, 0, &areas, &mut s).unwrap();
    (w, s)
}

#[test]
fn figure_5_fractions_below_350_mpa() {
    let r = reference();
    for (k, case) in r.cases.iter().enumerate() {
        let (w, s) = sample(&r, case.modulus, 1 + k as u64);
        let below = s.iter().filter(|x| **x < r.threshold_mpa).count() as f64 / s.len() as f64;
        assert!(
            (below - case.fraction_below).abs() <= r.tolerance,
            "m0 = {}: {:.4} % below 350 MPa, paper {:.1} %",
            case.modulus,
            100.0 * below,
            100.0 * case.fraction_below
        );
        // And the CDF itself agrees with the sampled fraction to sampling error.
        let cdf = w.strength_cdf(r.threshold_mpa, r.area_mm2).unwrap();
        assert!((below - cdf).abs() < 4.0 * (cdf * (1.0 - cdf) / s.len() as f64).sqrt());
    }
}

#[test]
fn samples_pass_kolmogorov_smirnov() {
    let r = reference();
    for case in &r.cases {
        let (w, mut s) = sample(&r, case.modulus, 99);
        s.sort_by(f64::total_cmp);
        let n = s.len() as f64;
        let mut d: f64 = 0.0;
        for (i, x) in s.iter().enumerate() {
            let f = w.strength_cdf(*x, r.area_mm2).unwrap();
            d = d
                .max((f - i as f64 / n).abs())
                .max(((i + 1) as f64 / n - f).abs());
        }
        let critical = 1.949 / n.sqrt();
        assert!(
            d < critical,
            "m0 = {}: D_n = {d:.2e} >= {critical:.2e}",
            case.modulus
        );
    }
}

#[test]
fn larger_facets_are_stronger_with_paper_area_modulus() {
    // m_a = -11: the median strength grows with the facet area.
    let w = Weibull::new(WeibullParams::PAPER).unwrap();
    let median = |a: f64| w.facet_scale(a).unwrap();
    assert!(median(0.038) > median(0.01268));
    assert!(median(0.01268) > median(0.00336));
    // Weakest-link scaling, m_a = +m0, reverses it.
    let weakest = Weibull::new(WeibullParams {
        area_modulus: 11.0,
        ..WeibullParams::PAPER
    })
    .unwrap();
    assert!(weakest.facet_scale(0.038).unwrap() < weakest.facet_scale(0.00336).unwrap());
}
