//! Loading (Section 3.1) and when to stop.

use serde::{Deserialize, Serialize};

/// Loading (Section 3.1) and when to stop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Loading {
    /// Top-face velocity v0 along z (mm/s).
    pub velocity: f64,
    /// Smooth (cosine) ramp of the velocity from 0 over this time (s); 0 = none.
    pub ramp_time: f64,
    /// Adaptive loading: the top moves at this velocity (mm/s) while no
    /// cohesive element is damaged, then slows down to `velocity` along a
    /// cosine over `slow_down_time`; 0 = off (v0 throughout).
    pub fast_velocity: f64,
    /// Duration of the slow-down (s); 0 = two dilatational wave transits
    /// of the specimen height (see `drive::SLOW_DOWN_TRANSITS`).
    pub slow_down_time: f64,
    /// Stop when the stress after the peak falls below this fraction of
    /// the peak (at both faces); 0 = never (run to `end_strain`/`end_time`).
    pub stop_fraction: f64,
    /// Stop at this engineering strain at the latest.
    pub end_strain: f64,
    /// Stop at this time at the latest (s); 0 = no limit.
    pub end_time: f64,
}

impl Default for Loading {
    fn default() -> Self {
        Loading {
            velocity: 1.0,
            ramp_time: 0.0,
            fast_velocity: 0.0,
            slow_down_time: 0.0,
            stop_fraction: 0.05,
            end_strain: 0.01,
            end_time: 0.0,
        }
    }
}
