//! Goal: extrinsic insertion keeps the step bounded by the inserted facets
//! after they fail (`run/cracking.rs`, docs/theory.md#extrinsic-insertion).
//!
//! Setup: two tiny models the `explicit_loop` fuzz target found (6-50
//! tets, extrinsic insertion with the shifted law, f32, 0.9 of the
//! critical step): a 0.40 x 0.32 x 0.47 mm box at 3467 mm/s from the
//! linear field, and a 0.2 x 0.2 x 0.87 mm box of the flaw model pulled
//! from both ends at 653 mm/s. With the old rule, which went back to the
//! conforming mesh's bulk step once no inserted facet was active or
//! closed (all of them failed), the first ended with a 9.9 % balance
//! error and the second tripped the stability monitor at step 235 (energy
//! 4.6e-2 N mm against 8.2e-3 supplied): a split node keeps only its
//! side's mass, so a tet freed by failed facets vibrates faster than any
//! mode of the conforming mesh.
//!
//! Expected: both runs finish, with a largest balance error below 1 %
//! (the run's own warning threshold; measured 0.19 % and 0.46 %), and
//! the step after the first insertion is never the bulk one again.

use hfdem::run::{Quiet, run};
use hfdem::scene::Scene;

const FAST_BOX: &str = r#"{"seed":15937345791052856138,"threads":1,"precision":"f32","specimen":{"lx":0.3977236640406694,"ly":0.3189473744942593,"lz":0.466617637624022},"mesh":{"case":1,"h":0.2559684439033152,"file":null,"structured":true,"seed":null},"material":{"youngs_modulus":335000.0,"poisson_ratio":0.23,"density":3.8e-9},"cohesive":{"normal_stiffness":94500253.76686639,"shear_stiffness":104957508.81713733,"normal_strength":526.8730185005872,"shear_strength":850.5337901981918,"normal_toughness":0.00928332247084585,"shear_toughness":0.009386100289006593,"exponent":2.0,"softening":"linear","integration":"nodal","region":"all","insertion":"extrinsic","inserted_law":"shifted"},"weibull":{"modulus":6.219800817856084,"scale":526.8730185005872,"ref_area":0.013,"area_modulus":6.219800817856084},"loading":{"velocity":3466.772316946191,"ramp_time":0.0,"fast_velocity":0.0,"slow_down_time":0.0,"stop_fraction":0.05,"end_strain":0.10011331786618292,"end_time":1.4972184693420806e-6,"initial":"linear"},"time":{"rule":"critical","safety":0.9,"alpha":0.1,"mass_scaling":1.0,"young_fraction":0.25},"output":{"dir":"out","rows_per_onset_strain":200,"snapshots":4,"vtu":false,"plot":false,"energy_every":1}}"#;
const FLAW_BAR: &str = r#"{"seed":240820977531939,"threads":1,"precision":"f32","strength_model":"flaws","specimen":{"lx":0.2,"ly":0.2,"lz":0.8652194948164422},"mesh":{"case":1,"h":0.19782167382185856,"file":null,"structured":false,"seed":null},"material":{"youngs_modulus":335000.0,"poisson_ratio":0.23,"density":3.8e-9},"cohesive":{"normal_stiffness":4009849.7470335905,"shear_stiffness":4029278.569364445,"normal_strength":282.227232167178,"shear_strength":223.39347379608122,"normal_toughness":0.02859351660626564,"shear_toughness":0.010898245250522019,"exponent":2.0,"softening":"linear","integration":"nodal","region":"all","insertion":"extrinsic","inserted_law":"shifted"},"weibull":{"modulus":21.512684720957594,"scale":282.227232167178,"ref_area":0.013,"area_modulus":21.512684720957594},"loading":{"velocity":653.2168938230143,"ramp_time":0.0,"fast_velocity":0.0,"slow_down_time":0.0,"stop_fraction":0.05,"end_strain":0.03129128444568353,"end_time":4.6052134999142e-6,"ends":"both"},"time":{"rule":"critical","safety":0.9,"alpha":0.1,"mass_scaling":1.0,"young_fraction":0.25},"output":{"dir":"out","rows_per_onset_strain":200,"snapshots":4,"vtu":false,"plot":false,"energy_every":1}}"#;

fn check(name: &str, json: &str) {
    let scene: Scene = serde_json::from_str(json).expect("the scene parses");
    let r = run(&scene, &mut Quiet, false).unwrap_or_else(|e| panic!("{name}: {e}"));
    let s = &r.summary;
    let x = s
        .insertion
        .as_ref()
        .expect("an extrinsic run reports its insertion");
    println!(
        "{name}: balance {:.3e}, failed {}, bounded from step {} for {} steps, {} step changes",
        s.max_balance_error, s.failed, x.bounded_step_from, x.bounded_steps, x.step_changes
    );
    assert!(s.failed > 0, "{name}: facets fail");
    assert!(
        s.max_balance_error < 0.01,
        "{name}: balance error {}",
        s.max_balance_error
    );
    // The step changes to the bounded one once, and never back.
    assert!(x.bounded_step_from > 0, "{name}: facets were inserted");
    assert_eq!(
        x.bounded_steps,
        s.steps - x.bounded_step_from + 1,
        "{name}: every step from the first insertion bounded"
    );
}

#[test]
fn extrinsic_step_stays_bounded_after_failure() {
    check("fast box", FAST_BOX);
    check("flaw bar", FLAW_BAR);
}
