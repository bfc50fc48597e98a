//! The two loading knobs that buy speed: adaptive loading and mass
//! scaling, on the paper's specimen (Case 1, seed 1) at v0 = 100 mm/s.
//!
//! Measured with the release build (`hfdem run` on the same scenes):
//! plain 425.26 MPa in 27 500 steps; adaptive with v_fast = 300 mm/s
//! 425.47 MPa (+0.05 %) in 15 350 steps, slowing down at strain 8.53e-4
//! (first damage) before the peak at 1.32e-3; mass scaling 4 and
//! v0 = 200 mm/s both 432.26 MPa in 13 950 steps.

use hfdem::run::{Quiet, RunResult, run};
use hfdem::scene::Scene;

fn scene() -> Scene {
    let mut s = Scene::default();
    s.loading.velocity = 100.0;
    s.threads = 1;
    s
}

fn go(scene: &Scene) -> RunResult {
    run(scene, &mut Quiet, false).expect("run")
}

/// Fast while nothing is damaged, v0 after the slow-down: fewer steps,
/// the same strength, and the strain rate of v0 after the slow-down.
#[test]
fn adaptive_loading_slows_down_at_first_damage() {
    let plain = go(&scene());
    let mut s = scene();
    s.loading.fast_velocity = 300.0;
    let fast = go(&s);
    let slow = fast.summary.slow_down.expect("damage began");
    assert!(plain.summary.slow_down.is_none());
    assert!(
        slow.strain < 0.9 * fast.summary.strain_at_peak,
        "slow-down at {} against the peak at {}",
        slow.strain,
        fast.summary.strain_at_peak
    );
    // Nothing is damaged before the slow-down began: the first damage is
    // looked for every DAMAGE_CHECK steps.
    let before: Vec<_> = fast
        .rows
        .iter()
        .filter(|r| r.step + hfdem::run::DAMAGE_CHECK <= slow.step)
        .collect();
    assert!(!before.is_empty() && before.iter().all(|r| r.damaged == 0));
    assert!(
        (fast.summary.steps as f64) < 0.7 * plain.summary.steps as f64,
        "{} steps against {}",
        fast.summary.steps,
        plain.summary.steps
    );
    let rel = (fast.summary.peak_stress - plain.summary.peak_stress).abs() / plain.summary.peak_stress;
    assert!(
        rel < 5e-3,
        "{} MPa against {}",
        fast.summary.peak_stress,
        plain.summary.peak_stress
    );
    // Strain rate v0 / Lz once the slow-down (two transits, well under
    // 1e-6 s here) is over.
    let lz = fast.summary.size[2];
    let late: Vec<_> = fast
        .rows
        .iter()
        .filter(|r| r.time > slow.time + 2e-6 && r.strain < fast.summary.strain_at_peak)
        .collect();
    assert!(late.len() > 10);
    let (a, b) = (late[0], late[late.len() - 1]);
    let rate = (b.strain - a.strain) / (b.time - a.time);
    assert!(
        (rate * lz / 100.0 - 1.0).abs() < 1e-9,
        "rate {rate} against {}",
        100.0 / lz
    );
    assert!(fast.summary.max_balance_error < 5e-3);
}

/// Mass scaling by f is loading sqrt(f) times faster: every lumped mass
/// x 4 doubles the critical step, and the run at v0 = 100 mm/s takes the
/// same steps and gives the same curve as the unscaled run at 200 mm/s
/// (4 is a power of two, so the scaling is exact in binary and the two
/// agree to round-off).
#[test]
fn mass_scaling_is_loading_faster() {
    let mut scaled = scene();
    scaled.time.mass_scaling = 4.0;
    let mut faster = scene();
    faster.loading.velocity = 200.0;
    let a = go(&scaled);
    let b = go(&faster);
    let ratio = a.summary.time_step.critical / b.summary.time_step.critical;
    assert!((ratio - 2.0).abs() < 1e-9, "critical step ratio {ratio}");
    assert_eq!(a.summary.steps, b.summary.steps);
    assert_eq!(a.rows.len(), b.rows.len());
    for (x, y) in a.rows.iter().zip(&b.rows) {
        assert!((x.strain - y.strain).abs() <= 1e-12 * y.strain.abs().max(1e-9));
        assert!(
            (x.stress - y.stress).abs() <= 1e-9 * b.summary.peak_stress,
            "{} against {} at step {}",
            x.stress,
            y.stress,
            x.step
        );
    }
}
