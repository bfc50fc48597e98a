//! The mesh study's results as its report compares them: per series, its
//! meshes' facet areas, strengths and moduli; Eq. (8)'s area factor.

use super::plan::MeshStudy;
use crate::study::groups::GroupStats;
use crate::study::statistics::Moments;

impl MeshStudy {
    /// Each series' meshes with results, coarsest (lowest case) first.
    pub(super) fn series_points(&self, stats: &[GroupStats]) -> Vec<SeriesPoints> {
        self.series()
            .into_iter()
            .map(|(name, area_modulus)| {
                let mut meshes: Vec<MeshPoint> = stats
                    .iter()
                    .filter(|g| g.series == name && g.strength.n > 0)
                    .filter_map(|g| {
                        let case: u8 = g.group.strip_prefix("case ")?.parse().ok()?;
                        Some(MeshPoint {
                            case,
                            facet_area: g.mean_facet_area.mean,
                            strength: g.strength,
                            modulus_gpa: g.modulus_gpa,
                        })
                    })
                    .collect();
                meshes.sort_by_key(|m| m.case);
                SeriesPoints {
                    name: name.to_string(),
                    area_modulus,
                    meshes,
                }
            })
            .collect()
    }
}

/// One mesh of a series, as the report compares it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct MeshPoint {
    /// Table 2 case.
    pub(super) case: u8,
    /// Mean cohesive facet area of the runs (mm^2).
    pub(super) facet_area: f64,
    /// Strength (MPa).
    pub(super) strength: Moments,
    /// Modulus (GPa).
    pub(super) modulus_gpa: Moments,
}

/// A series' meshes with results, coarsest first.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SeriesPoints {
    /// Series name.
    pub(super) name: String,
    /// Its m_a.
    pub(super) area_modulus: f64,
    /// Meshes, by increasing case (decreasing mesh size).
    pub(super) meshes: Vec<MeshPoint>,
}

impl SeriesPoints {
    /// The coarsest and finest mesh, if there are two.
    pub(super) fn ends(&self) -> Option<(&MeshPoint, &MeshPoint)> {
        match self.meshes.as_slice() {
            [first, .., last] => Some((first, last)),
            _ => None,
        }
    }
}

/// The scene's values the explanation needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Context {
    /// m0, the Weibull modulus (not the elastic modulus).
    pub(super) weibull_modulus: f64,
    /// A0 (mm^2).
    pub(super) ref_area: f64,
    /// K1 / E (1/mm).
    pub(super) stiffness_over_youngs: f64,
}

/// Eq. (8)'s factor on the strength of a facet of area `area`:
/// `(A/A0)^(-1/m_a)`.
pub(super) fn area_factor(area: f64, ref_area: f64, area_modulus: f64) -> f64 {
    (area / ref_area).powf(-1.0 / area_modulus)
}
