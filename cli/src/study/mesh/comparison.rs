//! The mesh study against the paper: the strengths' trend and spread
//! across meshes, and the failure pattern.

use std::fmt::Write as _;

use super::points::SeriesPoints;
use crate::study::report::signed_percent;
use crate::study::statistics::Change;

/// The paper's claim for Figure 3: strengths of the four meshes within 7 %.
pub const PAPER_SPREAD: f64 = 0.07;

/// Direction of a sequence of means.
fn trend(values: &[f64]) -> &'static str {
    if values.windows(2).all(|w| w[1] > w[0]) {
        "rises at every refinement"
    } else if values.windows(2).all(|w| w[1] < w[0]) {
        "falls at every refinement"
    } else {
        "does not change monotonically with refinement"
    }
}

/// Per series: the strength from the coarsest to the finest mesh and the
/// spread across meshes against the paper's 7 %.
pub(super) fn comparison(series: &[SeriesPoints]) -> String {
    let mut out = String::new();
    for s in series {
        let Some((first, last)) = s.ends() else {
            let _ = writeln!(
                out,
                "- {} (m_a = {}): fewer than two meshes have results; no spread.",
                s.name, s.area_modulus
            );
            continue;
        };
        let means: Vec<f64> = s.meshes.iter().map(|m| m.strength.mean).collect();
        let lo = means.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = means.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let spread = (hi - lo) / (means.iter().sum::<f64>() / means.len() as f64);
        let c = Change::between(&first.strength, &last.strength);
        let _ = writeln!(
            out,
            "- {} (m_a = {}): the mean tensile strength {}, from {:.1} MPa (case {}) to {:.1} MPa (case {}), {} ({}); spread across meshes (max - min) / mean = {:.1} %, {} the paper's claimed {:.0} %.",
            s.name,
            s.area_modulus,
            trend(&means),
            c.from,
            first.case,
            c.to,
            last.case,
            signed_percent(c.relative()),
            c.resolution("MPa"),
            100.0 * spread,
            if spread <= PAPER_SPREAD {
                "within"
            } else {
                "outside"
            },
            100.0 * PAPER_SPREAD,
        );
    }
    out
}

/// The share of failed facets within 30 degrees of z against a random
/// orientation's, `1 - cos 30°`.
pub(super) fn failure_pattern(share: f64) -> String {
    let random = 1.0 - 30f64.to_radians().cos();
    let verdict = if share > 1.5 * random {
        "more than a random orientation gives, as a main crack perpendicular to z implies"
    } else {
        "no more than a random orientation gives: the failed facets do not show a main crack perpendicular to z"
    };
    format!(
        "- Failure pattern (Figure 4: one main crack perpendicular to z): on average {:.0} % of the failed facets have normals within 30 degrees of z against {:.0} % for a random orientation, {verdict}. Look at `runs/<id>/snapshots.pvd` in ParaView coloured by `U3` to see the cracks; fragments per run are in the table.\n",
        100.0 * share,
        100.0 * random
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failure_pattern_works() {
        assert!(failure_pattern(0.23).contains("23 % of the failed facets"));
        assert!(failure_pattern(0.23).contains("as a main crack perpendicular to z implies"));
        assert!(failure_pattern(0.14).contains("do not show a main crack"));
    }
}
