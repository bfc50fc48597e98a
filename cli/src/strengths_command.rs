//! `hfdem strengths`: Monte Carlo statistics of the Eq. (8) facet strengths
//! (the paper's Figures 2 and 5): fraction below a threshold, moments, and
//! the histogram against the density, as text and CSV.

use crate::Error;
use hfdem_kernel::{Weibull, WeibullParams};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of `hfdem strengths`. Defaults: Table 1 and the Case 2 facet area.
#[derive(Debug, Clone, clap::Args)]
pub struct StrengthsArgs {
    /// Weibull modulus of the strength distribution, m0.
    #[arg(long, default_value_t = 11.0)]
    pub m0: f64,
    /// Weibull modulus of the effective-area modification, m_a (paper: -11;
    /// weakest-link scaling: +m0).
    #[arg(long, default_value_t = -11.0, allow_hyphen_values = true)]
    pub ma: f64,
    /// Facet area A (mm^2).
    #[arg(long, default_value_t = 0.01268)]
    pub area: f64,
    /// Characteristic area A0 (mm^2).
    #[arg(long, default_value_t = 0.013)]
    pub a0: f64,
    /// Weibull characteristic strength sigma_0 (MPa).
    #[arg(long, default_value_t = 440.0)]
    pub sigma0: f64,
    /// Threshold for the fraction of weak facets (MPa).
    #[arg(long, default_value_t = 350.0)]
    pub threshold: f64,
    /// Number of Monte Carlo samples.
    #[arg(long, default_value_t = 1_000_000)]
    pub samples: usize,
    /// Histogram bins.
    #[arg(long, default_value_t = 30)]
    pub bins: usize,
    /// Seed of the ChaCha12 stream.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the histogram and density as CSV to this file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Print the statistics as JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Draw Figure 2 (the histogram against the Eq. (8) density) as
    /// `strength_histogram.png` and `.svg` in this folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

/// The statistics `hfdem strengths` reports.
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
pub fn statistics(args: &StrengthsArgs) -> Result<StrengthStats, Error> {
    check("--samples", args.samples > 0, "must be at least 1")?;
    check(
        "--bins",
        args.bins > 0 && args.bins <= 10_000,
        "must be in 1..=10000",
    )?;
    check("--threshold", args.threshold.is_finite(), "must be finite")?;
    let w = Weibull::new(WeibullParams {
        modulus: args.m0,
        scale: args.sigma0,
        ref_area: args.a0,
        area_modulus: args.ma,
    })?;
    let areas = vec![args.area; args.samples];
    let mut s = vec![0.0; args.samples];
    w.facet_strengths(args.seed, 0, &areas, &mut s)?;
    let n = s.len() as f64;
    let below = s.iter().filter(|x| **x < args.threshold).count() as f64 / n;
    let mean = s.iter().sum::<f64>() / n;
    let var = s.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0).max(1.0);
    let min = s.iter().copied().fold(f64::INFINITY, f64::min);
    let max = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let width = ((max - min) / args.bins as f64).max(f64::MIN_POSITIVE);
    let mut counts = vec![0usize; args.bins];
    for x in &s {
        let k = (((x - min) / width) as usize).min(args.bins - 1);
        counts[k] += 1;
    }
    let histogram = counts
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let lo = min + k as f64 * width;
            let pdf = w.strength_pdf(lo + 0.5 * width, args.area)?;
            Ok([lo, lo + width, *c as f64 / (n * width), pdf])
        })
        .collect::<Result<Vec<_>, Error>>()?;
    Ok(StrengthStats {
        samples: args.samples,
        threshold_mpa: args.threshold,
        fraction_below: below,
        cdf_below: w.strength_cdf(args.threshold, args.area)?,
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
pub fn text_report(args: &StrengthsArgs, stats: &StrengthStats) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Eq. (8) facet strengths: m0 = {}, m_a = {}, A = {} mm^2, A0 = {} mm^2, sigma_0 = {} MPa, {} samples (seed {})",
        args.m0, args.ma, args.area, args.a0, args.sigma0, stats.samples, args.seed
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

/// Runs `hfdem strengths`.
pub fn run(args: &StrengthsArgs) -> Result<(), Error> {
    let stats = statistics(args)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&stats).unwrap_or_default());
    } else {
        print!("{}", text_report(args, &stats));
    }
    if let Some(path) = &args.csv {
        std::fs::write(path, histogram_csv(&stats)).map_err(|e| Error::io(path, e))?;
        if !args.json {
            println!("histogram written to {}", path.display());
        }
    }
    if let Some(dir) = &args.plot {
        let title = format!(
            "Eq. (8) facet strengths: m0 = {}, m_a = {}, A = {} mm^2",
            args.m0, args.ma, args.area
        );
        crate::study::weibull::histogram_figure(dir, "strength_histogram", &title, &stats)?;
        if !args.json {
            println!(
                "figure written to {}",
                dir.join("strength_histogram.png").display()
            );
        }
    }
    Ok(())
}
