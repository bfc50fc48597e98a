//! Goal: the shifted law of extrinsic insertion
//! (`cohesive.inserted_law = "shifted"`, docs/theory.md#shifted-insertion)
//! starts every inserted facet exactly where the docs say, and a run with
//! it keeps its energy account.
//!
//! - `shifted_offset_starts_at_the_insertion_traction_and_onset`: for
//!   insertion tractions on the ellipse t_eff = s of the extrinsic
//!   criterion, in 200 seeded directions (normal part >= 0, shear in any
//!   tangent direction), strengths 200-700 MPa, Table 1 law with tau_0 =
//!   0.6 sigma_0 and K2 = K1/2 (so that neither the two strengths nor the
//!   two stiffnesses coincide), the intrinsic law at the offset opening
//!   `(t_1/K1, t_2/K2, t_3/K2)` returns the insertion traction (1e-12
//!   relative) with no damage (below 1e-12: the offset sits on the
//!   criterion, so round-off may put it an ulp past), and 1e-6 further
//!   along the same direction it damages (D > 1e-10): the intrinsic onset (Eqs. 3-4) and the insertion ellipse
//!   are one criterion, so the element starts at onset.
//! - `shifted_law_is_refused_without_extrinsic_insertion`: the option with
//!   intrinsic insertion is an error naming `cohesive.inserted_law`.
//! - `shifted_case_1_run_keeps_its_balance`: Case 1 at v0 = 100 mm/s,
//!   seed 1: the run inserts facets, books a positive energy brought in,
//!   takes no young step, and its largest balance error (external work
//!   plus that energy against everything stored, kinetic and dissipated)
//!   is below 1 %, the run's own warning threshold; the rigid law's run of
//!   the same scene is the comparison printed beside it. Its fitted
//!   modulus is within 1 % of E = 335 GPa (the shifted elements add
//!   compliance at inserted facets only).

use hfdem::run::{Quiet, run};
use hfdem::scene::{InsertedLaw, Insertion, Scene};
use hfdem_kernel::{CohesiveLaw, CohesiveState, LawParams, Opening, Softening};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

#[test]
fn shifted_offset_starts_at_the_insertion_traction_and_onset() {
    let params = LawParams {
        shear_strength: 0.6 * LawParams::PAPER.normal_strength,
        shear_stiffness: 0.5 * LawParams::PAPER.normal_stiffness,
        ..LawParams::PAPER
    };
    let law = CohesiveLaw::new(params, Softening::Linear).unwrap();
    let beta = params.shear_strength / params.normal_strength;
    let (k1, k2) = (params.normal_stiffness, params.shear_stiffness);
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let mut uniform = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let s = 200.0 + 500.0 * uniform();
        // A direction on the ellipse: normal share cos(a), shear sin(a).
        let a = 0.5 * std::f64::consts::PI * uniform();
        let phi = 2.0 * std::f64::consts::PI * uniform();
        let (tn, ts) = (s * a.cos(), beta * s * a.sin());
        let t = [tn, ts * phi.cos(), ts * phi.sin()];
        let offset = Opening {
            normal: t[0] / k1,
            shear1: t[1] / k2,
            shear2: t[2] / k2,
        };
        let at = law.update(s, &CohesiveState::default(), &offset);
        let got = [at.traction.normal, at.traction.shear1, at.traction.shear2];
        let err = (0..3).map(|i| (got[i] - t[i]).abs()).fold(0.0, f64::max) / s;
        worst = worst.max(err);
        assert!(err < 1e-12, "traction {got:?} vs insertion traction {t:?}");
        // At onset to round-off (the offset sits on the criterion).
        assert!(
            at.state.damage < 1e-12,
            "damage {} at the offset: {t:?}",
            at.state.damage
        );
        let further = Opening {
            normal: offset.normal * (1.0 + 1e-6),
            shear1: offset.shear1 * (1.0 + 1e-6),
            shear2: offset.shear2 * (1.0 + 1e-6),
        };
        let past = law.update(s, &CohesiveState::default(), &further);
        assert!(
            past.state.damage > 1e-10,
            "no damage just past the offset {t:?} (s = {s})"
        );
    }
    println!("200 insertion tractions: largest traction error at the offset {worst:.2e} s");
}

#[test]
fn shifted_law_is_refused_without_extrinsic_insertion() {
    let mut scene = Scene::default();
    scene.cohesive.inserted_law = InsertedLaw::Shifted;
    let e = scene.validate().unwrap_err().to_string();
    println!("validate: {e}");
    assert!(e.contains("cohesive.inserted_law"), "{e}");
    let e = run(&scene, &mut Quiet, false).unwrap_err().to_string();
    assert!(e.contains("cohesive.inserted_law"), "{e}");
    scene.cohesive.insertion = Insertion::Extrinsic;
    assert!(scene.validate().is_ok());
}

#[test]
fn shifted_case_1_run_keeps_its_balance() {
    let mut scene = Scene::default();
    scene.loading.velocity = 100.0;
    scene.output.dir = std::env::temp_dir().join("hfdem-test-shifted-case-1");
    scene.output.vtu = false;
    scene.cohesive.insertion = Insertion::Extrinsic;
    let rigid = run(&scene, &mut Quiet, false).unwrap().summary;
    scene.cohesive.inserted_law = InsertedLaw::Shifted;
    let shifted = run(&scene, &mut Quiet, false).unwrap().summary;
    let (xr, xs) = (rigid.insertion.unwrap(), shifted.insertion.unwrap());
    let e = scene.material.youngs_modulus;
    for (name, s, x) in [("rigid", &rigid, &xr), ("shifted", &shifted, &xs)] {
        println!(
            "{name}: {} steps ({} bounded, {} young), {} inserted, strength {:.2} MPa at strain {:.4e}, \
             modulus {:.1} GPa, balance error {:.3} %, brought in {:.3e} N mm, dissipated {:.3e} N mm",
            s.steps,
            x.bounded_steps,
            x.young_steps,
            x.inserted,
            s.peak_stress,
            s.strain_at_peak,
            s.modulus.unwrap_or(f64::NAN) / 1e3,
            100.0 * s.max_balance_error,
            s.energy.inserted,
            s.energy.dissipated
        );
    }
    assert!(xs.inserted > 0, "no facet inserted");
    assert_eq!(xs.young_steps, 0, "young steps with the shifted law");
    assert!(shifted.energy.inserted > 0.0, "no energy booked for the offsets");
    assert_eq!(rigid.energy.inserted, 0.0);
    assert!(
        shifted.max_balance_error < 0.01,
        "balance error {:.3} %",
        100.0 * shifted.max_balance_error
    );
    let modulus = shifted.modulus.expect("no fitted modulus");
    assert!(
        (modulus / e - 1.0).abs() < 0.01,
        "modulus {modulus} MPa vs E {e} MPa"
    );
}
