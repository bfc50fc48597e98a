//! Monte Carlo statistics of the Eq. (8) facet strengths at one facet area
//! (the paper's Figures 2 and 5): fraction below a threshold, moments, and
//! the histogram against the density, as data, text and CSV.
//!
//! `hfdem strengths` (`crate::strengths_command`) and the Weibull study
//! (`crate::study::weibull`) both describe a sample with a
//! [`StrengthSample`] and call [`statistics`]; the figure of the histogram
//! is `crate::study::figures::strength_histogram`.

use std::fmt::Write as _;

use hfdem_kernel::{Weibull, WeibullParams};

use crate::Error;

/// A Monte Carlo sample of Eq. (8) strengths: every sample is a facet of
/// the same area, drawn from the ChaCha12 stream of `seed`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrengthSample {
    /// Eq. (8): m0, sigma_0 (the Weibull scale, MPa), A0 and m_a.
    pub weibull: WeibullParams<f64>,
    /// Facet area A of every sample (mm^2).
    pub area: f64,
    /// Threshold of the fraction of weak facets (MPa; the paper: 350).
    pub threshold: f64,
    /// Number of samples.
    pub samples: usize,
    /// Histogram bins.
    pub bins: usize,
    /// Seed of the ChaCha12 stream.
    pub seed: u64,
}

/// The statistics of a [`StrengthSample`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct StrengthStats {
    /// Samples drawn.
    pub samples: usize,
    /// Threshold (MPa).
    pub threshold_mpa: f64,
    /// Fraction of samples below the threshold.
    pub fraction_below: f64,
    /// The same from the Eq. (8) CDF.
    pub cdf_below: f64,
    /// Sample mean (MPa).
    pub mean_mpa: f64,
    /// Sample standard deviation (MPa).
    pub std_mpa: f64,
    /// Smallest sample (MPa).
    pub min_mpa: f64,
    /// Largest sample (MPa).
    pub max_mpa: f64,
    /// Histogram: (bin low edge, bin high edge, sample density, Eq. (8) density at the centre), per MPa.
    pub histogram: Vec<[f64; 4]>,
}

fn check(field: &str, ok: bool, reason: &str) -> Result<(), Error> {
    if ok {
        Ok(())
    } else {
        Err(Error::InvalidValue {
            field: field.into(),
            reason: reason.into(),
        })
    }
}

/// Draws the samples and computes the statistics.
pub fn statistics(sample: &StrengthSample) -> Result<StrengthStats, Error> {
    check("samples", sample.samples > 0, "must be at least 1")?;
    check(
        "bins",
        sample.bins > 0 && sample.bins <= 10_000,
        "must be in 1..=10000",
    )?;
    check("threshold", sample.threshold.is_finite(), "must be finite")?;
    let w = Weibull::new(sample.weibull)?;
    let areas = vec![sample.area; sample.samples];
    let mut s = vec![0.0; sample.samples];
    w.facet_strengths(sample.seed, 0, &areas, &mut s)?;
    let n = s.len() as f64;
    let below = s.iter().filter(|x| **x < sample.threshold).count() as f64 / n;
    let mean = s.iter().sum::<f64>() / n;
    let var = s.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0).max(1.0);
    let min = s.iter().copied().fold(f64::INFINITY, f64::min);
    let max = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let width = ((max - min) / sample.bins as f64).max(f64::MIN_POSITIVE);
    let mut counts = vec![0usize; sample.bins];
    for x in &s {
        let k = (((x - min) / width) as usize).min(sample.bins - 1);
        counts[k] += 1;
    }
    let histogram = counts
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let lo = min + k as f64 * width;
            let pdf = w.strength_pdf(lo + 0.5 * width, sample.area)?;
            Ok([lo, lo + width, *c as f64 / (n * width), pdf])
        })
        .collect::<Result<Vec<_>, Error>>()?;
    Ok(StrengthStats {
        samples: sample.samples,
        threshold_mpa: sample.threshold,
        fraction_below: below,
        cdf_below: w.strength_cdf(sample.threshold, sample.area)?,
        mean_mpa: mean,
        std_mpa: var.sqrt(),
        min_mpa: min,
        max_mpa: max,
        histogram,
    })
}

/// The histogram as CSV with a header line.
pub fn histogram_csv(stats: &StrengthStats) -> String {
    let mut out = String::from("bin_low_mpa,bin_high_mpa,sample_density_per_mpa,eq8_density_per_mpa\n");
    for [lo, hi, d, pdf] in &stats.histogram {
        let _ = writeln!(out, "{lo:.6},{hi:.6},{d:.9e},{pdf:.9e}");
    }
    out
}

/// The statistics as a text report with a bar histogram.
pub fn text_report(sample: &StrengthSample, stats: &StrengthStats) -> String {
    let w = &sample.weibull;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Eq. (8) facet strengths: m0 = {}, m_a = {}, A = {} mm^2, A0 = {} mm^2, sigma_0 = {} MPa, {} samples (seed {})",
        w.modulus, w.area_modulus, sample.area, w.ref_area, w.scale, stats.samples, sample.seed
    );
    let _ = writeln!(
        out,
        "below {} MPa: {:.3} % (CDF {:.3} %)",
        stats.threshold_mpa,
        100.0 * stats.fraction_below,
        100.0 * stats.cdf_below
    );
    let _ = writeln!(
        out,
        "mean {:.2} MPa, std {:.2} MPa, min {:.2} MPa, max {:.2} MPa",
        stats.mean_mpa, stats.std_mpa, stats.min_mpa, stats.max_mpa
    );
    let peak = stats.histogram.iter().map(|h| h[2].max(h[3])).fold(0.0, f64::max);
    let _ = writeln!(
        out,
        "{:>9} {:>9}  sample (#) vs Eq. (8) density (|)",
        "from MPa", "to MPa"
    );
    for [lo, hi, d, pdf] in &stats.histogram {
        let bar = |v: f64| (50.0 * v / peak).round() as usize;
        let mut line: Vec<char> = "#".repeat(bar(*d)).chars().collect();
        line.resize(51, ' ');
        line[bar(*pdf).min(50)] = '|';
        let _ = writeln!(
            out,
            "{lo:>9.1} {hi:>9.1}  {}",
            line.iter().collect::<String>().trim_end()
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(samples: usize) -> StrengthSample {
        StrengthSample {
            weibull: WeibullParams::PAPER,
            area: 0.01268,
            threshold: 350.0,
            samples,
            bins: 30,
            seed: 1,
        }
    }

    #[test]
    fn statistics_matches_cdf_works() {
        let s = statistics(&paper(200_000)).unwrap();
        assert_eq!(s.histogram.len(), 30);
        // Figure 2: about 7.9 % below 350 MPa.
        assert!((s.cdf_below - 0.079).abs() < 0.001, "{}", s.cdf_below);
        assert!(
            (s.fraction_below - s.cdf_below).abs() < 0.003,
            "{}",
            s.fraction_below
        );
        let mass: f64 = s.histogram.iter().map(|h| h[2] * (h[1] - h[0])).sum();
        assert!((mass - 1.0).abs() < 1e-9, "{mass}");
        assert_eq!(histogram_csv(&s).lines().count(), 31);
        assert!(text_report(&paper(200_000), &s).contains("sigma_0 = 440 MPa"));
    }

    #[test]
    fn statistics_bad_sample_fails() {
        assert!(statistics(&paper(0)).is_err());
        assert!(statistics(&StrengthSample { bins: 0, ..paper(10) }).is_err());
        assert!(
            statistics(&StrengthSample {
                threshold: f64::NAN,
                ..paper(10)
            })
            .is_err()
        );
    }
}
