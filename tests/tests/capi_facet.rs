//! Goal: the six-node facet element through the C ABI (`hfdem_facet_f64`,
//! `hfdem_facet_f32`) is the Rust `hfdem_kernel::element::facet`, called
//! from a real C program (issue 18).
//!
//! Setup: `tests/c/capi_facet.c` (uniform opening, rigid rotation, mode I
//! failure, bad calls, a degenerate facet; then 40 steps of a mixed-mode
//! Gauss-rule facet with K1 != K2 printed as bit patterns), and the same
//! mixed-mode history through the Rust element.
//! Expected: every C check ok; the C program's forces, states,
//! dissipated energy and pair stiffness equal the Rust element's bit for
//! bit at every step, and the history damages and fails points.

use std::path::PathBuf;

use hfdem_kernel::element::{FacetNodes, Rule, facet};
use hfdem_kernel::nalgebra::{Point3, Vector3};
use hfdem_kernel::{CohesiveLaw, CohesiveState, LawParams, Softening};
use hfdem_tests::c_program::compile_and_run;

/// The Rust twin of the C program's mixed-mode history: per step, the
/// bit patterns of forces, states, dissipated energy and pair stiffness.
fn rust_history() -> Vec<Vec<u64>> {
    let law = CohesiveLaw::new(
        LawParams {
            shear_stiffness: 2.0e7,
            shear_strength: 300.0,
            shear_toughness: 0.06,
            ..LawParams::PAPER
        },
        Softening::Linear,
    )
    .unwrap();
    let reference =
        [[0.1, 0.2, 0.3], [1.2, 0.1, 0.4], [0.3, 0.9, 0.8]].map(|p| Point3::new(p[0], p[1], p[2]));
    let mut state = [CohesiveState::default(); 3];
    (1..=40)
        .map(|step| {
            let displacement = [0, 1, 2, 3, 4, 5].map(|k| {
                let sign = if k < 3 { -1.0 } else { 1.0 };
                let c = |i: u32| sign * 3e-6 * f64::from(step) * (1.0 + 0.3 * f64::from(i) + 0.1 * k as f64);
                Vector3::new(c(0), c(1), c(2))
            });
            let r = facet(
                &law,
                Rule::Gauss,
                &FacetNodes {
                    reference,
                    displacement,
                },
                &state,
                440.0,
                1.0,
            );
            state = r.state;
            let mut bits: Vec<u64> = r
                .force
                .iter()
                .flat_map(|f| f.iter().map(|v| v.to_bits()))
                .collect();
            for s in &r.state {
                bits.extend([s.max_opening, s.damage, s.dissipated].map(f64::to_bits));
            }
            bits.extend([r.dissipated.to_bits(), r.pair_stiffness.to_bits()]);
            bits
        })
        .collect()
}

#[test]
fn c_facet_equals_rust_element_works() {
    let out_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("capi_c");
    let out = compile_and_run("capi_facet", &out_dir, &[]);
    let checks: Vec<&str> = out.lines().filter(|l| l.starts_with("check ")).collect();
    assert!(checks.len() >= 9, "C checks did not run:\n{out}");
    assert!(checks.iter().all(|l| l.ends_with(" ok")), "C checks:\n{out}");
    let c: Vec<Vec<u64>> = out
        .lines()
        .filter_map(|l| l.strip_prefix("FACET "))
        .map(|l| {
            l.split_whitespace()
                .skip(1)
                .map(|h| u64::from_str_radix(h, 16).unwrap())
                .collect()
        })
        .collect();
    let rust = rust_history();
    assert_eq!(c.len(), rust.len(), "steps");
    for (step, (a, b)) in c.iter().zip(&rust).enumerate() {
        assert_eq!(a, b, "step {}", step + 1);
    }
    // The history reaches damage and failure (state D of the points).
    let last = &rust[rust.len() - 1];
    let damage = [19, 22, 25].map(|i| f64::from_bits(last[i]));
    assert!(
        damage.contains(&1.0) && damage.iter().all(|d| *d > 0.0),
        "{damage:?}"
    );
}
