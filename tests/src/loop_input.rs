//! The invariants of the whole explicit loop on tiny random models,
//! checked by the `explicit_loop` fuzz target and by the replay of its
//! corpus.
//!
//! An input decodes to a box of 0.2-1 mm sides meshed into about 6-50
//! tets, a random cohesive law (strength, toughness, penalty, softening,
//! mixed-mode criterion), strength model (Eq. 8 with either sign of m_a,
//! or the flaw model), insertion (intrinsic, extrinsic with the shifted
//! law), precision, loading (top, both ends, uniform expansion; from rest
//! or the linear field) and a velocity that takes the specimen to 1-8
//! times its onset strain in at most [`MAX_STEPS`] steps (within the
//! scene's accepted limits). Scenes the validation refuses are skipped:
//! the decoding makes them rare. Then:
//!
//! - stepping the model directly, no cohesive point's damage ever
//!   decreases and every displacement stays finite;
//! - the run through [`hfdem::run::run`] (no instability error: the step
//!   is 0.9 of the critical one), its curve finite, its damaged and
//!   failed counts never falling, its energy balance up to the peak
//!   stress (the largest residual of any step with energies, every row
//!   here, relative to the largest energy so far, as explicit codes
//!   report it; a row's own error is relative to the energy so far, noise
//!   in the first steps) within [`BALANCE_TOLERANCE`] up to the peak
//!   stress, the first failed facet or the first damaged point in
//!   contact ([`balance_before_contact`]), whichever comes first. After
//!   them, failed and damaged facets in contact have an energy error of
//!   their own, open in
//!   docs/theory.md#why-the-rate-study-stops-at-the-post-peak-drop and
//!   issue 20: impacts integrated over fewer than two steps. The fuzzer
//!   found it on tiny models under uniform expansion, which keeps loading
//!   the specimen after its first cracks: 5.1 % over a run but 1.3e-6
//!   before its first failure; 7.7 % over a run with the printed Eq. (2)
//!   (0.13 % at half the step), 0.53 % before its first failure; a run
//!   with the printed Eq. (2) that the loop's stability monitor stopped
//!   (energy 2.2 times the work) after its first failures, 0.033 % before
//!   them at half the step, and the same model with linear softening at
//!   17.9 % over the run (0.48 % at half the step). With extrinsic
//!   insertion (f32, uniform expansion) a
//!   run whose first facet failed after the peak reached 10.4 %
//!   before that failure (damaged facets ringing) but 1.1e-6 up to the
//!   peak. A damaged facet closing again before any failed gives the
//!   same error (`damaged-ringing-contact-expansion`: 7.9 % over the run,
//!   no facet failed, 0.34 % before the first damaged point in contact;
//!   the energy rows count those points). So past the earliest of the
//!   three only stability is checked, and a monitor's stop is accepted
//!   once some facet has failed.
//!
//! The tolerance: the balance error of a run (work against stored +
//! kinetic + dissipated energy, relative to the largest energy of the run)
//! is the central-difference integration error, second order in the step;
//! on the paper's meshes it stays below 0.3 % (`summary.json`), and the
//! few-tet models here, whose energy sits in few elements that soften in
//! a few steps, reach about 1 % on the corpus; 5 % leaves room for the
//! rarest inputs while any bookkeeping error (a term left out, work
//! counted twice) shows as tens of percent.

use hfdem::insertion::insert;
use hfdem::run::{Quiet, build_model, run, scene_mesh, time_step};
use hfdem::scene::{
    Ends, InitialVelocity, InsertedLaw, Insertion, MixedModeScene, Precision, Scene, SofteningScene,
    StrengthModel,
};

use crate::invariants::Bytes;

/// Steps at most, in the direct loop and the run.
pub const MAX_STEPS: f64 = 1500.0;
/// Largest energy balance error of a run accepted (see the module docs).
pub const BALANCE_TOLERANCE: f64 = 0.05;

/// The scene an input decodes to, with the step of its intrinsic model;
/// `None` if the validation refuses it.
pub fn decode(data: &[u8]) -> Option<(Scene, f64)> {
    let mut b = Bytes::new(data);
    let mut s = Scene {
        threads: 1,
        seed: b.u64(),
        ..Default::default()
    };
    s.specimen.lx = b.log_range(0.2, 1.0);
    s.specimen.ly = b.log_range(0.2, 1.0);
    s.specimen.lz = b.log_range(0.2, 1.0);
    let (lx, ly, lz) = (s.specimen.lx, s.specimen.ly, s.specimen.lz);
    let tets = 6.0 + f64::from(b.u8() % 45);
    let h = (8.5 * lx * ly * lz / tets).cbrt().min(lx.min(ly).min(lz));
    s.mesh.h = Some(h);
    s.mesh.structured = b.u8() & 1 == 1;
    let flags = b.u8();
    s.precision = if flags & 1 != 0 {
        Precision::F32
    } else {
        Precision::F64
    };
    let c = &mut s.cohesive;
    c.normal_strength = b.log_range(100.0, 1000.0);
    c.shear_strength = c.normal_strength * b.log_range(0.5, 2.0);
    c.normal_toughness = b.log_range(0.005, 0.2);
    c.shear_toughness = c.normal_toughness * b.log_range(0.5, 4.0);
    c.normal_stiffness = b.log_range(1e6, 1e8);
    c.shear_stiffness = c.normal_stiffness * b.log_range(0.5, 2.0);
    c.softening = if flags & 2 != 0 {
        SofteningScene::PrintedEq2
    } else {
        SofteningScene::Linear
    };
    if flags & 4 != 0 {
        c.insertion = Insertion::Extrinsic;
        c.inserted_law = InsertedLaw::Shifted;
        c.softening = SofteningScene::Linear;
    } else if flags & 8 != 0 {
        c.mixed_mode = MixedModeScene::BenzeggaghKenane;
    }
    s.weibull.scale = c.normal_strength;
    s.weibull.modulus = b.log_range(3.0, 30.0);
    s.weibull.area_modulus = if flags & 16 != 0 {
        s.weibull.modulus
    } else {
        -s.weibull.modulus
    };
    if flags & 32 != 0 {
        s.strength_model = StrengthModel::Flaws;
    }
    let l = &mut s.loading;
    l.ends = match b.u8() % 3 {
        0 => Ends::Top,
        1 => Ends::Both,
        _ => Ends::Expansion,
    };
    l.initial = if flags & 64 != 0 || l.ends == Ends::Expansion {
        InitialVelocity::Linear
    } else {
        InitialVelocity::Rest
    };
    l.velocity = 1.0;
    s.output.rows_per_onset_strain = 200;
    s.output.energy_every = 1;
    s.output.vtu = false;
    s.output.plot = false;
    s.validate().ok()?;
    // The step, then a velocity that reaches `reach` onset strains in
    // MAX_STEPS steps or fewer.
    let cmesh = insert(&scene_mesh(&s).ok()?, &s.cohesive.region).ok()?;
    let dt = time_step(&s, &build_model(&s, &cmesh).ok()?.model).dt;
    let reach = b.log_range(1.0, 8.0);
    let onset = s.onset_strain();
    s.loading.velocity = reach * onset * lz / (0.9 * MAX_STEPS * dt);
    s.loading.end_time = MAX_STEPS * dt;
    s.loading.end_strain = 10.0 * reach * onset;
    s.validate().ok()?;
    Some((s, dt))
}

/// See the module documentation.
pub fn explicit_loop(data: &[u8]) {
    let Some((scene, dt)) = decode(data) else {
        return;
    };
    // Stepping the intrinsic model directly: damage per point never falls.
    if scene.cohesive.insertion == Insertion::Intrinsic {
        let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
        let mut model = build_model(&scene, &cmesh).unwrap().model;
        let v = scene.loading.velocity;
        let mut damage: Vec<f64> = model.cohesive.state.iter().map(|p| p.damage).collect();
        model.compute_forces(false);
        for step in 0..MAX_STEPS as usize {
            model.advance(dt, v);
            model.compute_forces(false);
            for (p, (d, now)) in damage.iter_mut().zip(&model.cohesive.state).enumerate() {
                assert!(
                    now.damage >= *d,
                    "step {step}: point {p} damage {} -> {}",
                    *d,
                    now.damage
                );
                assert!(
                    (0.0..=1.0).contains(&now.damage),
                    "step {step}: point {p} damage {}",
                    now.damage
                );
                *d = now.damage;
            }
            assert!(
                model.u.iter().flatten().all(|x| x.is_finite()),
                "step {step}: non-finite displacement"
            );
        }
    }
    // The run: finite, counts never falling, energy balanced.
    let r = match run(&scene, &mut Quiet, false) {
        Ok(r) => r,
        // The stability monitor may stop a run only once facets have
        // failed (the contact defect, see the module docs): the run up to
        // just before must hold the checks below and have a failed facet.
        Err(hfdem::Error::Unstable { time, .. }) => {
            let mut upto = scene.clone();
            upto.loading.end_time = 0.999 * time;
            let r = run(&upto, &mut Quiet, false)
                .unwrap_or_else(|e| panic!("accepted scene failed before its instability: {e}"));
            assert!(
                r.rows.iter().any(|row| row.failed > 0),
                "unstable at t = {time:e} s before any facet failed"
            );
            r
        }
        Err(e) => panic!("accepted scene failed: {e}"),
    };
    let mut last = (0usize, 0usize);
    for row in &r.rows {
        assert!(row.stress.is_finite() && row.strain.is_finite(), "row {row:?}");
        assert!(
            row.damaged >= last.0 && row.failed >= last.1,
            "counts fell: {last:?} -> {row:?}"
        );
        last = (row.damaged, row.failed);
    }
    let s = &r.summary;
    // Up to the peak or the first failed facet, whichever comes first
    // (each measure is a maximum over a prefix of the run).
    let before = balance_before_contact(&r.rows);
    assert!(
        before.min(s.max_balance_error_to_peak) <= BALANCE_TOLERANCE,
        "max balance error before the first failed facet {before}, up to the peak {} (whole run {})",
        s.max_balance_error_to_peak,
        s.max_balance_error
    );
    assert!(s.peak_stress.is_finite() && s.external_work.is_finite());
}

/// The largest balance residual over the energy rows before the first
/// row with a failed facet or a damaged point in contact, relative to the
/// largest energy up to there (the summary's measure on that stretch; the
/// energy brought in by extrinsic insertion, small, is left out of the
/// scale).
pub fn balance_before_contact(rows: &[hfdem::output::Row]) -> f64 {
    let (mut scale, mut worst) = (0.0f64, 0.0f64);
    let clear = |r: &&hfdem::output::Row| r.failed == 0 && r.energy.is_none_or(|e| e.damaged_closed == 0);
    for row in rows.iter().take_while(clear) {
        if let Some(e) = row.energy {
            let total = e.tets + e.cohesive + e.kinetic + e.dissipated;
            scale = scale.max(e.external.abs()).max(total);
            worst = worst.max(e.balance_error.abs() * scale);
        }
    }
    if scale > 0.0 { worst / scale } else { 0.0 }
}
