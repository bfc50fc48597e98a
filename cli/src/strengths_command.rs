//! `hfdem strengths`: Monte Carlo statistics of the Eq. (8) facet strengths
//! (the paper's Figures 2 and 5). The command parses its options into a
//! [`StrengthSample`] and prints or writes what [`crate::strength_stats`]
//! and [`crate::study::figures::strength_histogram`] compute.

use std::path::PathBuf;

use hfdem_kernel::WeibullParams;

use crate::Error;
use crate::strength_stats::{StrengthSample, histogram_csv, statistics, text_report};
use crate::study::figures::strength_histogram;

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
    /// Weibull characteristic strength sigma_0 of Eq. (8), the scale of the
    /// facet strengths (MPa; a scene's `weibull.scale`).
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

impl StrengthsArgs {
    /// The Monte Carlo sample the options describe.
    pub fn sample(&self) -> StrengthSample {
        StrengthSample {
            weibull: WeibullParams {
                modulus: self.m0,
                scale: self.sigma0,
                ref_area: self.a0,
                area_modulus: self.ma,
            },
            area: self.area,
            threshold: self.threshold,
            samples: self.samples,
            bins: self.bins,
            seed: self.seed,
        }
    }
}

/// Runs `hfdem strengths`.
pub fn run(args: &StrengthsArgs) -> Result<(), Error> {
    let sample = args.sample();
    let stats = statistics(&sample)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&stats).unwrap_or_default());
    } else {
        print!("{}", text_report(&sample, &stats));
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
        strength_histogram(dir, "strength_histogram", &title, &stats)?;
        if !args.json {
            println!(
                "figure written to {}",
                dir.join("strength_histogram.png").display()
            );
        }
    }
    Ok(())
}
