//! The flaw model's runs against the law it was derived from
//! (docs/theory.md#flaw-model): a specimen breaks at its weakest flaw
//! under tension along z, `min(sigma_i, min_k sigma_c(a_k)/(n_k.z)^2)`,
//! which the flaws of each seed give without any mesh, and its strength
//! follows Weibull(m, sigma_0 (V0/V)^(1/m)) truncated at sigma_i. Every
//! sentence is computed from the runs and those two predictions.

use std::fmt::Write as _;

use super::plan::{ConvergenceStudy, Mesh, Model, Pair, Planned};
use crate::flaws::{FlawParams, generate, specimen_strength};
use crate::study::record::Record;

/// The mean strength (MPa) of the specimen law of `params` for a volume
/// `volume` (mm^3): the integral of `1 - F` from 0 to sigma_i (F jumps
/// to 1 there), by Simpson's rule on 4000 intervals.
pub fn law_mean(params: &FlawParams, volume: f64) -> f64 {
    let top = params.intrinsic_strength;
    let n = 4000;
    let h = top / n as f64;
    let survive = |k: usize| 1.0 - params.specimen_cdf(volume, k as f64 * h);
    let mut sum = survive(0) + survive(n);
    for k in 1..n {
        sum += if k % 2 == 1 { 4.0 } else { 2.0 } * survive(k);
    }
    sum * h / 3.0
}

/// One mesh and flaw series: the measured strengths and the weakest-flaw
/// strengths of the same seeds (MPa).
struct Compared {
    mesh: Mesh,
    series: Pair,
    measured: Vec<f64>,
    predicted: Vec<f64>,
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// The squared standard error of the mean of `xs` (infinite below two).
fn se2(xs: &[f64]) -> f64 {
    let n = xs.len() as f64;
    if xs.len() < 2 {
        return f64::INFINITY;
    }
    let m = mean(xs);
    xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0) / n
}

/// The section's text: the law's mean, a table per mesh and series of the
/// measured mean strength against the weakest flaw of the same seeds and
/// sigma_i, and per series what refinement did to the ratio.
pub(super) fn flaw_law(study: &ConvergenceStudy, runs: &[Planned], records: &[Option<Record>]) -> String {
    let base = &study.ensemble.base;
    let Ok(params) = base.flaw_params().validated() else {
        return "The base scene's flaw parameters are not valid: no prediction.\n".into();
    };
    let s = base.specimen;
    let size = [s.lx, s.ly, s.lz];
    let volume = s.lx * s.ly * s.lz;
    let sigma_i = params.intrinsic_strength;
    let mut weakest = std::collections::BTreeMap::new();
    let mut rows: Vec<Compared> = Vec::new();
    for (r, rec) in runs.iter().zip(records) {
        let Some(m) = rec.as_ref().and_then(|rec| rec.measures.as_ref()) else {
            continue;
        };
        if r.rate.is_some() || r.pair.model != Model::Flaws {
            continue;
        }
        let p = *weakest
            .entry(r.seed)
            .or_insert_with(|| specimen_strength(&params, &generate(&params, size, r.seed), [0.0, 0.0, 1.0]));
        match rows.iter_mut().find(|c| c.mesh == r.mesh && c.series == r.pair) {
            Some(c) => {
                c.measured.push(m.strength);
                c.predicted.push(p);
            }
            None => rows.push(Compared {
                mesh: r.mesh,
                series: r.pair,
                measured: vec![m.strength],
                predicted: vec![p],
            }),
        }
    }
    let law = law_mean(&params, volume);
    let mut out = format!(
        "The law the flaw model was derived for gives this specimen ({volume} mm^3) a mean strength of {law:.1} MPa \
         (Weibull m = {}, sigma_0 = {} MPa at V0 = {} mm^3, truncated at sigma_i = {sigma_i:.0} MPa); each seed's \
         flaws alone give its specimen strength, the weakest flaw under tension along z (no mesh involved).\n\n",
        params.modulus, params.scale, params.ref_volume
    );
    if rows.is_empty() {
        out.push_str("No flaw-model run has a result yet.\n");
        return out;
    }
    let meshes = study.meshes();
    rows.sort_by_key(|c| {
        (
            study.series().iter().position(|p| *p == c.series),
            meshes.iter().position(|m| *m == c.mesh),
        )
    });
    out.push_str(
        "| series | mesh | runs | measured mean (MPa) | weakest flaw, same seeds (MPa) | measured / weakest flaw | measured / sigma_i |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for c in &rows {
        let (m, p) = (mean(&c.measured), mean(&c.predicted));
        let _ = writeln!(
            out,
            "| {} | {} | {} | {m:.1} | {p:.1} | {:.3} | {:.3} |",
            c.series,
            c.mesh,
            c.measured.len(),
            m / p,
            m / sigma_i
        );
    }
    out.push('\n');
    let mut series: Vec<Pair> = rows.iter().map(|c| c.series).collect();
    series.dedup();
    for p in series {
        let mine: Vec<&Compared> = rows.iter().filter(|c| c.series == p).collect();
        let (first, last) = (mine[0], mine[mine.len() - 1]);
        let ratio = |c: &Compared| mean(&c.measured) / mean(&c.predicted);
        let nearer = if (mean(&last.measured) - sigma_i).abs()
            < (mean(&last.measured) - mean(&last.predicted)).abs()
        {
            "sigma_i"
        } else {
            "the weakest flaw"
        };
        let _ = write!(
            out,
            "- {p}: on {} the runs break at {:.1} % of their weakest flaw's strength and {:.1} % of sigma_i, nearer {nearer}",
            last.mesh,
            100.0 * ratio(last),
            100.0 * mean(&last.measured) / sigma_i
        );
        if mine.len() >= 2 {
            let toward = if (ratio(last) - 1.0).abs() < (ratio(first) - 1.0).abs() {
                "toward"
            } else {
                "away from"
            };
            // The same seeds give the same prediction: the change is the
            // measured means', judged against twice its standard error.
            let change = mean(&last.measured) - mean(&first.measured);
            let bar = 2.0 * (se2(&first.measured) + se2(&last.measured)).sqrt();
            let resolved = if !bar.is_finite() {
                "too few runs to judge".to_string()
            } else if change.abs() > bar {
                format!(
                    "the measured mean moved {change:+.1} MPa, beyond twice its standard error ({bar:.1} MPa)"
                )
            } else {
                format!(
                    "the measured mean moved {change:+.1} MPa, within twice its standard error ({bar:.1} MPa): not resolved"
                )
            };
            let _ = write!(
                out,
                "; from {} the ratio went {:.3} -> {:.3}, {toward} the flaw law ({resolved})",
                first.mesh,
                ratio(first),
                ratio(last)
            );
        }
        let _ = writeln!(
            out,
            "; the law's mean is {:.1} % of the measured mean there.",
            100.0 * law / mean(&last.measured)
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn law_mean_matches_the_untruncated_weibull_mean_works() {
        // sigma_i far above the scale: the truncation holds nothing, the
        // mean is sigma_0 (V0/V)^(1/m) Gamma(1 + 1/m); Gamma(1 + 1/11) =
        // 0.955_079_5 (Python math.gamma).
        let p = FlawParams {
            modulus: 11.0,
            scale: 440.0,
            ref_volume: 1.875,
            intrinsic_strength: 2.0 * 440.0,
            toughness: 118.9,
        };
        let m = law_mean(&p, 1.875);
        assert!((m / (440.0 * 0.955_079_5) - 1.0).abs() < 1e-6, "{m}");
        // Eight times the volume: 2^(-3/11) times the mean.
        let big = law_mean(&p, 15.0);
        assert!((big / m - 8f64.powf(-1.0 / 11.0)).abs() < 1e-6, "{big}");
        // Truncated at the scale: the mean is below it and above the
        // untruncated mean's lower part.
        let low = FlawParams {
            intrinsic_strength: 440.0,
            ..p
        };
        let t = law_mean(&low, 1.875);
        assert!(t < 440.0 && t < m && t > 0.9 * m, "{t}");
    }
}
