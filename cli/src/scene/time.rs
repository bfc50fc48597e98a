//! The time step: its rule, safety factor and mass scaling.

use serde::{Deserialize, Serialize};

/// How the time step is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StepRule {
    /// `safety x` the critical step 2/omega_max of M^-1 K (penalty included).
    #[default]
    Critical,
    /// The paper's Eq. (9), `alpha l_e / c`, capped at `safety x` the critical step.
    Paper,
}

/// Time step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeScene {
    /// Rule.
    pub rule: StepRule,
    /// Fraction of the critical step (0 < safety <= 1).
    pub safety: f64,
    /// alpha of Eq. (9).
    pub alpha: f64,
    /// Mass scaling: every lumped mass (and so the density the model and
    /// Eq. (9) see) times this factor, which lengthens the critical step
    /// by its square root; 1 = none. Quasi-statically it acts like loading
    /// sqrt(factor) times faster at the same number of steps.
    pub mass_scaling: f64,
    /// Extrinsic insertion only: the fraction of the step bounded by the
    /// inserted facets taken while a facet is young (its largest opening
    /// below s/K1, where its unloading secant exceeds the penalty K1;
    /// docs/theory.md#extrinsic-insertion). 0 < young_fraction <= 1.
    pub young_fraction: f64,
}

impl Default for TimeScene {
    fn default() -> Self {
        TimeScene {
            rule: StepRule::Critical,
            safety: 0.9,
            alpha: 0.1,
            mass_scaling: 1.0,
            young_fraction: 0.25,
        }
    }
}
