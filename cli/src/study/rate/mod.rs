//! `hfdem study rate` (issue 17): dynamic tension of the specimen across
//! strain rates, from the paper's quasi-static 0.4 /s up, with fragment
//! statistics against the field's rate laws ([`crate::fragmentation`]).
//!
//! Every run starts from the linear velocity field of its strain rate with
//! both ends driven (docs/theory.md#high-rate-loading), so that the rate,
//! not a wave from the loaded face, sets where the specimen breaks. The
//! plan (here), the per-rate table (`table.rs`, `rate.csv`), the figures
//! (`figures.rs`) and the report (`report.rs`).

mod figures;
mod report;
mod table;

use std::path::Path;

use serde::{Deserialize, Serialize};

pub use self::table::{
    MAJOR_SHARE, RateRow, elements_per_fragment, major_fragments, mean_size, rate_csv, rate_rows,
};
use super::convergence::Pair;
use super::record::Record;
use super::spec::{Ensemble, RunSpec, tag};
use crate::Error;
use crate::scene::{Ends, InitialVelocity, Scene};

/// The strain rates (1/s) of the study unless told: the paper's 0.4 /s
/// (v0 = 1 mm/s on Lz = 2.5 mm), then decades to 4e5 /s.
pub const RATES: [f64; 7] = [0.4, 4.0, 40.0, 400.0, 4e3, 4e4, 4e5];

/// Each run goes on after its post-peak drop to this multiple of its
/// strain at the peak, so that a fast run's fragments, which form after
/// its peak, are there when it stops.
pub const POST_PEAK_STRAIN: f64 = 3.0;

/// The strain-rate study: the base scene on one mesh with one strength
/// model and cohesive law, at each rate, with `realizations` seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RateStudy {
    /// Base scene, realizations and first seed.
    pub ensemble: Ensemble,
    /// Strain rates eps_dot = v0 / Lz (1/s), ascending.
    pub rates: Vec<f64>,
    /// Table 2 mesh case.
    pub case: u8,
    /// Strength model and cohesive law.
    pub pair: Pair,
}

impl RateStudy {
    /// The rates ascending, without repeats.
    pub fn sorted_rates(&self) -> Vec<f64> {
        let mut r = self.rates.clone();
        r.sort_by(f64::total_cmp);
        r.dedup();
        r
    }

    /// The scene of one run: the base scene on the case with the pair's
    /// model and law, at v0 = rate Lz from the linear field, both ends
    /// driven, no ramp and no adaptive phase, on to [`POST_PEAK_STRAIN`]
    /// times the strain at the peak.
    pub fn scene(&self, rate: f64, seed: u64) -> Scene {
        let mut s = self.ensemble.base.clone();
        s.mesh.case = self.case;
        s.mesh.h = None;
        s.mesh.file = None;
        s.seed = seed;
        self.pair.apply(&mut s);
        let l = &mut s.loading;
        l.velocity = rate * s.specimen.lz;
        l.initial = InitialVelocity::Linear;
        l.ends = Ends::Both;
        l.ramp_time = 0.0;
        l.fast_velocity = 0.0;
        l.end_time = 0.0;
        l.post_peak_strain = POST_PEAK_STRAIN;
        s
    }

    /// The run id: `rate0.4-s1`.
    pub fn id(rate: f64, seed: u64) -> String {
        format!("rate{}-s{seed}", tag(rate))
    }

    fn check(&self) -> Result<(), Error> {
        let bad = |field: &str, reason: String| {
            Err(Error::InvalidValue {
                field: field.into(),
                reason,
            })
        };
        if self.rates.is_empty() || self.rates.iter().any(|r| !(r.is_finite() && *r > 0.0)) {
            return bad(
                "--rates",
                format!("{:?}: give positive, finite strain rates (1/s)", self.rates),
            );
        }
        if self.ensemble.realizations == 0 {
            return bad("--realizations", "needs at least one".into());
        }
        if !crate::mesh::PAPER_CASES.iter().any(|c| c.case == self.case) {
            return bad("--case", format!("{} is not a Table 2 case (1-4)", self.case));
        }
        Ok(())
    }

    /// The runs, rate by rate (ascending), seed by seed.
    pub fn specs(&self, dir: &Path) -> Result<Vec<RunSpec>, Error> {
        self.check()?;
        let mut out = Vec::new();
        for rate in self.sorted_rates() {
            for seed in self.ensemble.seeds() {
                let id = Self::id(rate, seed);
                let mut scene = self.scene(rate, seed);
                scene.output.dir = dir.join("runs").join(&id);
                out.push(RunSpec {
                    id,
                    group: format!("{rate} /s"),
                    series: self.pair.name(),
                    seed,
                    scene,
                    write: true,
                    keep_fragments: true,
                });
            }
        }
        Ok(out)
    }

    /// `rate.csv`, the figures and the report (the data:
    /// [`crate::study::Plan::write_outputs`]).
    pub fn write_outputs(
        &self,
        dir: &Path,
        specs: &[RunSpec],
        records: &[Option<Record>],
    ) -> Result<(), Error> {
        let rows = rate_rows(self, specs, records);
        crate::output::write_text(dir, "rate.csv", &rate_csv(&rows))?;
        figures::figures(dir, self, &rows, specs, records)?;
        crate::output::write_text(dir, "report.md", &report::report(self, specs, records, &rows))?;
        Ok(())
    }
}
