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

/// The cube of the default study: from 4e4 /s, where Grady's size
/// (0.55 mm) falls below three Case 1 elements (0.86 mm) and Zhou et
/// al.'s (0.117 mm) is far below; a 0.5 mm cube at h = 0.05 mm has
/// elements of about 0.04 mm, three of them 0.12 mm.
pub const CUBE: Cube = Cube {
    from: 4e4,
    size: 0.5,
    h: 0.05,
};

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
    /// The cube under uniform expansion beside the bar at the high rates.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cube: Option<Cube>,
}

/// The small cube of the high rates: side, mesh size and the rate from
/// which it runs beside the bar (docs/theory.md#fragmentation-and-rate-laws).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cube {
    /// Lowest rate it runs at (1/s).
    pub from: f64,
    /// Side (mm).
    pub size: f64,
    /// Box mesher size (mm).
    pub h: f64,
}

/// Which specimen a run loads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Geometry {
    /// The paper's bar, both ends driven.
    Bar,
    /// The cube under uniform expansion.
    Cube,
}

impl Geometry {
    /// The group of a run at `rate`: `40 /s`, `40000 /s cube`.
    pub fn group(self, rate: f64) -> String {
        match self {
            Geometry::Bar => format!("{rate} /s"),
            Geometry::Cube => format!("{rate} /s cube"),
        }
    }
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
    /// driven, no ramp and no adaptive phase.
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
        // Not past the post-peak drop: the paper's scene creates energy
        // there (docs/theory.md#fragmentation-and-rate-laws), so the
        // runs stop at the drop as the other studies' do.
        l.post_peak_strain = 0.0;
        s
    }

    /// The run id: `rate0.4-s1`, `cube-rate40000-s1`.
    pub fn id(geometry: Geometry, rate: f64, seed: u64) -> String {
        match geometry {
            Geometry::Bar => format!("rate{}-s{seed}", tag(rate)),
            Geometry::Cube => format!("cube-rate{}-s{seed}", tag(rate)),
        }
    }

    /// The cube's scene at `rate`: [`RateStudy::scene`] on the cube of
    /// side `size` meshed at `h`, under uniform expansion at the same
    /// strain rate.
    pub fn cube_scene(&self, cube: &Cube, rate: f64, seed: u64) -> Scene {
        let mut s = self.scene(rate, seed);
        s.specimen.lx = cube.size;
        s.specimen.ly = cube.size;
        s.specimen.lz = cube.size;
        s.mesh.h = Some(cube.h);
        s.loading.velocity = rate * cube.size;
        s.loading.ends = Ends::Expansion;
        s
    }

    /// The geometries run at `rate`.
    pub fn geometries(&self, rate: f64) -> Vec<Geometry> {
        match self.cube {
            Some(c) if rate >= c.from => vec![Geometry::Bar, Geometry::Cube],
            _ => vec![Geometry::Bar],
        }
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
        if let Some(c) = &self.cube
            && !(c.from.is_finite() && c.from > 0.0 && c.size > 0.0 && c.h > 0.0 && c.h < c.size)
        {
            return bad(
                "--cube-from",
                format!("{c:?}: give a positive rate, a side and a mesh size below it"),
            );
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
            for geometry in self.geometries(rate) {
                for seed in self.ensemble.seeds() {
                    let id = Self::id(geometry, rate, seed);
                    let mut scene = match (geometry, &self.cube) {
                        (Geometry::Cube, Some(c)) => self.cube_scene(c, rate, seed),
                        _ => self.scene(rate, seed),
                    };
                    scene.output.dir = dir.join("runs").join(&id);
                    out.push(RunSpec {
                        id,
                        group: geometry.group(rate),
                        series: match geometry {
                            Geometry::Bar => self.pair.name(),
                            Geometry::Cube => format!("{}-cube", self.pair.name()),
                        },
                        seed,
                        scene,
                        write: true,
                        keep_fragments: true,
                    });
                }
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
        let rows = rate_rows(self, specs, records, Geometry::Bar);
        let cube = rate_rows(self, specs, records, Geometry::Cube);
        let mut csv = rate_csv(&rows, "bar");
        csv.push_str(
            rate_csv(&cube, "cube")
                .split_once('\n')
                .map_or("", |(_, rest)| rest),
        );
        crate::output::write_text(dir, "rate.csv", &csv)?;
        figures::figures(dir, self, (&rows, &cube), specs, records)?;
        crate::output::write_text(
            dir,
            "report.md",
            &report::report(self, specs, records, (&rows, &cube)),
        )?;
        Ok(())
    }
}
