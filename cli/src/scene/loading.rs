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
    /// With the post-peak stop: run on at least to this multiple of the
    /// strain at the peak (0 = off), so that the fragments a fast run
    /// makes after its peak have formed when it stops.
    #[serde(skip_serializing_if = "is_zero")]
    pub post_peak_strain: f64,
    /// Stop at this time at the latest (s); 0 = no limit.
    pub end_time: f64,
    /// The velocity the specimen starts with: at rest (the paper's), or
    /// `linear` in z between the driven ends, the field of the uniform
    /// strain rate the drive imposes, so that no stress wave starts at
    /// the loaded face.
    #[serde(skip_serializing_if = "InitialVelocity::is_rest")]
    pub initial: InitialVelocity,
    /// Which ends are driven: the `top` at v0 on the fixed bottom (the
    /// paper's), `both`, the top at +v0/2 and the bottom at -v0/2 (the
    /// same strain rate v0 / Lz, the specimen's centre at rest), or
    /// `expansion`, every face (see [`Ends::Expansion`]).
    #[serde(skip_serializing_if = "Ends::is_top")]
    pub ends: Ends,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// The initial velocity of the specimen (`loading.initial`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InitialVelocity {
    /// At rest; only the driven faces move (default).
    #[default]
    Rest,
    /// Every node at `v_bottom + (v_top - v_bottom) (z - z_bottom) / Lz`
    /// along z, the driven faces' starting velocities.
    Linear,
}

impl InitialVelocity {
    fn is_rest(&self) -> bool {
        *self == InitialVelocity::Rest
    }

    /// How a report describes it.
    pub fn describe(self) -> &'static str {
        match self {
            InitialVelocity::Rest => "at rest",
            InitialVelocity::Linear => "linear in z, no start-up wave",
        }
    }

    /// The name in a scene file (`rest`, `linear`).
    pub fn name(self) -> &'static str {
        match self {
            InitialVelocity::Rest => "rest",
            InitialVelocity::Linear => "linear",
        }
    }
}

impl std::str::FromStr for InitialVelocity {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "rest" => Ok(InitialVelocity::Rest),
            "linear" => Ok(InitialVelocity::Linear),
            _ => Err(format!("unknown initial velocity `{s}` (rest, linear)")),
        }
    }
}

/// The driven ends of the specimen (`loading.ends`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Ends {
    /// The top face at v0, the bottom face fixed in z (default).
    #[default]
    Top,
    /// The top face at +v0/2, the bottom face at -v0/2.
    Both,
    /// Uniform expansion: every face of the box moves out along its
    /// normal, the normal component of its nodes driven at `(v0 / Lz)
    /// (x0_d - centre_d)` (the z faces at +-v0/2), the tangential ones
    /// free, so that the box strains at v0 / Lz alike in x, y and z and a
    /// crack crossing a face can open there; no other support.
    Expansion,
}

impl Ends {
    fn is_top(&self) -> bool {
        *self == Ends::Top
    }

    /// The share of the drive's velocity the top face moves at (the
    /// bottom moves at the rest, reversed).
    pub fn top_share(self) -> f64 {
        match self {
            Ends::Top => 1.0,
            Ends::Both | Ends::Expansion => 0.5,
        }
    }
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
            post_peak_strain: 0.0,
            end_time: 0.0,
            initial: InitialVelocity::Rest,
            ends: Ends::Top,
        }
    }
}
