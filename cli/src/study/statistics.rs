//! The statistics of a sample of runs: its moments, and the change of a
//! mean from one group to another against its scatter.

use serde::{Deserialize, Serialize};

/// Mean, sample standard deviation, min and max of a sample.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Moments {
    /// Sample size.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (0 for n < 2).
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Moments {
    /// The moments of `xs` (all NaN when empty).
    pub fn of(xs: &[f64]) -> Self {
        let n = xs.len();
        if n == 0 {
            return Moments {
                n,
                mean: f64::NAN,
                std: f64::NAN,
                min: f64::NAN,
                max: f64::NAN,
            };
        }
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = if n > 1 {
            xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        Moments {
            n,
            mean,
            std: var.sqrt(),
            min: xs.iter().copied().fold(f64::INFINITY, f64::min),
            max: xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

/// The change of a mean from one group to another, with the scatter that
/// says whether the realizations resolve it: what a report's sentence about
/// a trend is computed from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    /// Mean of the first group.
    pub from: f64,
    /// Mean of the second group.
    pub to: f64,
    /// Twice the standard error of `to - from`, `2 sqrt(s_a^2/n_a +
    /// s_b^2/n_b)`; `None` if a group has fewer than two values (its
    /// scatter is unknown).
    pub two_se: Option<f64>,
}

impl Change {
    /// From group `a` to group `b`.
    pub fn between(a: &Moments, b: &Moments) -> Self {
        let two_se = (a.n >= 2 && b.n >= 2)
            .then(|| 2.0 * (a.std * a.std / a.n as f64 + b.std * b.std / b.n as f64).sqrt());
        Change {
            from: a.mean,
            to: b.mean,
            two_se,
        }
    }

    /// `to - from`.
    pub fn diff(&self) -> f64 {
        self.to - self.from
    }

    /// `(to - from) / from`.
    pub fn relative(&self) -> f64 {
        self.diff() / self.from
    }

    /// True if the change exceeds twice its standard error; `None` if the
    /// scatter is unknown.
    pub fn resolved(&self) -> Option<bool> {
        self.two_se.map(|e| self.diff().abs() > e)
    }

    /// How the change compares with its scatter, in words (`unit`: of the
    /// means, e.g. "MPa").
    pub fn resolution(&self, unit: &str) -> String {
        // One decimal, or three significant digits below 0.05 (a scatter
        // of 0.004 GPa is not "0.0").
        let short = |x: f64| {
            if x == 0.0 || x.abs() >= 0.05 {
                format!("{x:.1}")
            } else {
                format!("{x:.2e}")
            }
        };
        match self.two_se {
            Some(e) if self.diff().abs() > e => {
                format!("beyond twice its standard error, {} {unit}", short(e))
            }
            Some(e) => format!(
                "within twice its standard error, {} {unit}: not resolved",
                short(e)
            ),
            None => "a single realization: its scatter is unknown".into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn change_resolution_works() {
        let a = Moments::of(&[100.0, 102.0, 98.0]);
        let b = Moments::of(&[120.0, 122.0, 118.0]);
        let c = Change::between(&a, &b);
        assert_eq!((c.diff(), c.relative()), (20.0, 0.2));
        assert_eq!(c.resolved(), Some(true));
        assert!(c.resolution("MPa").starts_with("beyond"));
        let near = Moments::of(&[101.0, 103.0, 99.0]);
        assert_eq!(Change::between(&a, &near).resolved(), Some(false));
        assert_eq!(Change::between(&Moments::of(&[1.0]), &b).resolved(), None);
    }

    #[test]
    fn moments_works() {
        let m = Moments::of(&[1.0, 2.0, 3.0]);
        assert_eq!((m.n, m.mean, m.std, m.min, m.max), (3, 2.0, 1.0, 1.0, 3.0));
        assert!(Moments::of(&[]).mean.is_nan());
    }
}
