//! The rate study's table: one row per strain rate with the means of its
//! realizations and the rate laws' values, `rate.csv`.

use std::fmt::Write as _;

use super::{Geometry, RateStudy};
use crate::fragmentation::Brittle;
use crate::study::convergence::standard_error;
use crate::study::record::{Measures, Record};
use crate::study::spec::RunSpec;
use crate::study::statistics::Moments;

/// Fragments smaller than this many elements across are the mesh's, not
/// the physics' (issue 17's flag).
pub const MESH_LIMIT: f64 = 3.0;

/// One strain rate of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct RateRow {
    /// Strain rate (1/s).
    pub rate: f64,
    /// Top velocity v0 = rate Lz (mm/s): the ends at +-v0/2.
    pub v0: f64,
    /// Peak stress (MPa) of the realizations.
    pub strength: Moments,
    /// Mean peak stress over that of the lowest rate (the dynamic
    /// increase factor), if both have results.
    pub dif: Option<f64>,
    /// Strain at the peak.
    pub strain_at_peak: Moments,
    /// Dissipated energy (N mm).
    pub dissipated: Moments,
    /// Fragments per run.
    pub fragments: Moments,
    /// Each run's mean fragment size (mm): the volume-weighted mean of
    /// its fragments' equivalent sizes ([`mean_size`]).
    pub size: Moments,
    /// Each run's major fragments: those holding at least
    /// [`MAJOR_SHARE`] of the specimen's volume.
    pub major: Moments,
    /// Element size (mm): the edge of the regular tet of the mesh's mean
    /// tet volume, (6 sqrt 2 V / tets)^(1/3).
    pub element: f64,
    /// Runs whose mean fragment is smaller than [`MESH_LIMIT`] elements.
    pub mesh_limited: usize,
    /// Grady's size (mm).
    pub grady: f64,
    /// Glenn & Chudnovsky's size (mm).
    pub glenn_chudnovsky: f64,
    /// Zhou, Molinari & Ramesh's size (mm).
    pub zhou: f64,
    /// Wall time of its runs, setup and loop (s).
    pub wall: f64,
    /// Steps per run.
    pub steps: Moments,
}

/// A fragment holding at least this share of the specimen's volume is a
/// major one: the pieces a crack pattern makes, not the debris of single
/// tets that break off along a crack.
pub const MAJOR_SHARE: f64 = 0.05;

/// A run's mean fragment size (mm): the volume-weighted mean of its
/// fragments' equivalent sizes, `sum V s / sum V = sum s^4 / sum s^3`,
/// which the few large pieces set and the debris barely moves (a number
/// mean of two halves and three single tets would be half a half's size);
/// `None` without sizes.
pub fn mean_size(m: &Measures) -> Option<f64> {
    let s = m.fragment_sizes.as_ref().filter(|s| !s.is_empty())?;
    let v: f64 = s.iter().map(|x| x.powi(3)).sum();
    (v > 0.0).then(|| s.iter().map(|x| x.powi(4)).sum::<f64>() / v)
}

/// A run's major fragments ([`MAJOR_SHARE`]); `None` without sizes.
pub fn major_fragments(m: &Measures) -> Option<usize> {
    let s = m.fragment_sizes.as_ref().filter(|s| !s.is_empty())?;
    let v: f64 = s.iter().map(|x| x.powi(3)).sum();
    Some(s.iter().filter(|x| x.powi(3) >= MAJOR_SHARE * v).count())
}

/// Elements across a fragment of mean size `size` in a mesh of element
/// size `element`.
pub fn elements_per_fragment(size: f64, element: f64) -> f64 {
    size / element
}

/// The rows of `geometry`'s rates with at least one result, ascending;
/// the DIF is the bar's (the cube's hydrostatic peak has no quasi-static
/// twin in the study).
pub fn rate_rows(
    study: &RateStudy,
    specs: &[RunSpec],
    records: &[Option<Record>],
    geometry: Geometry,
) -> Vec<RateRow> {
    let base = &study.ensemble.base;
    let material = Brittle::of(base);
    let sp = &base.specimen;
    let (volume, height) = match (geometry, &study.cube) {
        (Geometry::Cube, Some(c)) => (c.size.powi(3), c.size),
        (Geometry::Cube, None) => return Vec::new(),
        (Geometry::Bar, _) => (sp.lx * sp.ly * sp.lz, sp.lz),
    };
    let measured = |rate: f64| -> Vec<&Measures> {
        let group = geometry.group(rate);
        specs
            .iter()
            .zip(records)
            .filter(|(s, _)| s.group == group)
            .filter_map(|(_, r)| r.as_ref()?.measures.as_ref())
            .collect()
    };
    let of =
        |ms: &[&Measures], f: fn(&Measures) -> f64| Moments::of(&ms.iter().map(|m| f(m)).collect::<Vec<_>>());
    let rates: Vec<f64> = study
        .sorted_rates()
        .into_iter()
        .filter(|r| study.geometries(*r).contains(&geometry))
        .collect();
    let reference = match geometry {
        Geometry::Bar => rates.first().map(|r| of(&measured(*r), |m| m.strength).mean),
        Geometry::Cube => None,
    };
    let mut rows = Vec::new();
    for rate in rates {
        let ms = measured(rate);
        if ms.is_empty() {
            continue;
        }
        let tets = of(&ms, |m| m.tets as f64).mean;
        let element = (6.0 * 2f64.sqrt() * volume / tets).cbrt();
        let sizes: Vec<f64> = ms.iter().filter_map(|m| mean_size(m)).collect();
        let strength = of(&ms, |m| m.strength);
        rows.push(RateRow {
            rate,
            v0: rate * height,
            dif: reference
                .filter(|r| r.is_finite() && *r > 0.0)
                .map(|r| strength.mean / r),
            strength,
            strain_at_peak: of(&ms, |m| m.strain_at_peak),
            dissipated: of(&ms, |m| m.dissipated),
            fragments: of(&ms, |m| m.fragments as f64),
            mesh_limited: sizes
                .iter()
                .filter(|s| elements_per_fragment(**s, element) < MESH_LIMIT)
                .count(),
            size: Moments::of(&sizes),
            major: Moments::of(
                &ms.iter()
                    .filter_map(|m| major_fragments(m).map(|n| n as f64))
                    .collect::<Vec<_>>(),
            ),
            element,
            grady: material.grady(rate),
            glenn_chudnovsky: material.glenn_chudnovsky(rate),
            zhou: material.zhou_molinari_ramesh(rate),
            wall: ms.iter().map(|m| m.wall_seconds()).sum(),
            steps: of(&ms, |m| m.steps as f64),
        });
    }
    rows
}

fn se(m: &Moments) -> String {
    standard_error(m).map_or(String::new(), |e| format!("{e:.6e}"))
}

/// `rate.csv`: one line per rate of the `specimen` (`bar`, `cube`).
pub fn rate_csv(rows: &[RateRow], specimen: &str) -> String {
    let mut out = String::from(
        "specimen,rate_per_s,v0_mm_s,runs,strength_mpa,strength_se,dif,strain_at_peak,dissipated_nmm,fragments,\
         major_fragments,mean_fragment_size_mm,size_se,element_mm,mesh_limited_runs,grady_mm,glenn_chudnovsky_mm,zhou_mm,wall_s,steps\n",
    );
    for r in rows {
        let _ = writeln!(
            out,
            "{specimen},{},{},{},{:.6e},{},{},{:.6e},{:.6e},{:.3},{:.3},{},{},{:.6e},{},{:.6e},{:.6e},{:.6e},{:.1},{:.0}",
            r.rate,
            r.v0,
            r.strength.n,
            r.strength.mean,
            se(&r.strength),
            r.dif.map_or(String::new(), |d| format!("{d:.6}")),
            r.strain_at_peak.mean,
            r.dissipated.mean,
            r.fragments.mean,
            r.major.mean,
            if r.size.n > 0 {
                format!("{:.6e}", r.size.mean)
            } else {
                String::new()
            },
            se(&r.size),
            r.element,
            r.mesh_limited,
            r.grady,
            r.glenn_chudnovsky,
            r.zhou,
            r.wall,
            r.steps.mean
        );
    }
    out
}
