//! The prescribed velocity of the loaded top face over time (Section
//! 3.1's v0), with the two knobs that make a quasi-static run cheaper:
//!
//! - a cosine *ramp* from rest, so the specimen is not struck;
//! - *adaptive loading*: the face moves at a fast velocity while no
//!   cohesive element is damaged (the specimen is linear elastic, so the
//!   rate changes nothing but the small inertial stress), and slows down
//!   to v0 along a cosine once damage begins, before any softening can
//!   feel the rate.
//!
//! The velocity at time t is `v(t) = r(t) [v_fast + (v0 - v_fast) s(t)]`
//! with `r` the ramp (0 to 1) and `s` the slow-down (0 to 1, starting when
//! the loop reports the first damage). Without a fast phase `v_fast = v0`.

use std::f64::consts::PI;

use crate::scene::Loading;

/// Wave transits of the specimen height that a slow-down lasts unless
/// the scene says otherwise. The slow-down trades two errors whose
/// product is fixed by v_fast: the top travels `v_fast T / 2` more while
/// it slows (strain the fast rate still applies), and the deceleration
/// adds an inertial stress of about `rho (pi/2) (v_fast / T) Lz / 2`. On
/// the paper's specimen (transit 0.27 us) at v_fast = 100 mm/s, two
/// transits give 1.1e-5 strain (0.8 % of the onset strain sigma_0/E) and
/// about 1.4 MPa; both grow with v_fast, which is why v_fast is a knob
/// of the speed-against-error study rather than a constant.
pub const SLOW_DOWN_TRANSITS: f64 = 2.0;

/// The top-face velocity history of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    v0: f64,
    fast: f64,
    ramp_time: f64,
    slow_time: f64,
    slow_start: Option<f64>,
}

/// Cosine step from 0 (x <= 0) to 1 (x >= 1).
fn cosine_step(x: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else if x >= 1.0 {
        1.0
    } else {
        0.5 * (1.0 - (PI * x).cos())
    }
}

impl Drive {
    /// The drive of `loading`; `transit` is the time a dilatational wave
    /// takes through the specimen's height (s), which sets the default
    /// slow-down time.
    pub fn new(loading: &Loading, transit: f64) -> Self {
        let adaptive = loading.fast_velocity != 0.0;
        Drive {
            v0: loading.velocity,
            fast: if adaptive {
                loading.fast_velocity
            } else {
                loading.velocity
            },
            ramp_time: loading.ramp_time,
            slow_time: if loading.slow_down_time > 0.0 {
                loading.slow_down_time
            } else {
                SLOW_DOWN_TRANSITS * transit
            },
            slow_start: None,
        }
    }

    /// True while the face may still have to slow down (a fast phase that
    /// has not ended).
    pub fn awaits_damage(&self) -> bool {
        self.fast != self.v0 && self.slow_start.is_none()
    }

    /// Damage began at time `t`: slow down to v0 from there (once; later
    /// calls change nothing).
    pub fn damage_began(&mut self, t: f64) {
        if self.awaits_damage() {
            self.slow_start = Some(t);
        }
    }

    /// When the slow-down began (s), if it did.
    pub fn slow_start(&self) -> Option<f64> {
        self.slow_start
    }

    /// Velocity of the top face at time `t` (mm/s).
    pub fn velocity(&self, t: f64) -> f64 {
        let ramp = if self.ramp_time > 0.0 {
            cosine_step(t / self.ramp_time)
        } else {
            1.0
        };
        let slow = self
            .slow_start
            .map_or(0.0, |t0| cosine_step((t - t0) / self.slow_time));
        ramp * (self.fast + (self.v0 - self.fast) * slow)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loading(fast: f64) -> Loading {
        Loading {
            velocity: 1.0,
            fast_velocity: fast,
            ramp_time: 2.0,
            slow_down_time: 4.0,
            ..Loading::default()
        }
    }

    #[test]
    fn ramp_reaches_v0_smoothly() {
        let d = Drive::new(&loading(0.0), 1.0);
        assert_eq!(d.velocity(0.0), 0.0);
        assert!((d.velocity(1.0) - 0.5).abs() < 1e-15);
        assert_eq!(d.velocity(2.0), 1.0);
        assert_eq!(d.velocity(7.0), 1.0);
        assert!(!d.awaits_damage());
    }

    #[test]
    fn fast_phase_slows_down_after_damage() {
        let mut d = Drive::new(&loading(100.0), 1.0);
        assert!(d.awaits_damage());
        assert_eq!(d.velocity(3.0), 100.0);
        d.damage_began(10.0);
        d.damage_began(11.0);
        assert_eq!(d.slow_start(), Some(10.0));
        assert_eq!(d.velocity(10.0), 100.0);
        assert!((d.velocity(12.0) - 50.5).abs() < 1e-12);
        assert_eq!(d.velocity(14.0), 1.0);
        assert_eq!(d.velocity(100.0), 1.0);
        assert!(!d.awaits_damage());
    }

    #[test]
    fn default_slow_down_lasts_two_transits() {
        let mut d = Drive::new(
            &Loading {
                slow_down_time: 0.0,
                ..loading(10.0)
            },
            2.5,
        );
        d.damage_began(0.0);
        assert!(d.velocity(4.9) > 1.0);
        assert_eq!(d.velocity(5.0), 1.0);
    }
}
