//! What a study keeps of a run: its measures and curve, `runs/<id>/result.json`.

use serde::{Deserialize, Serialize};

use super::figures;
use crate::run::Summary;

/// What a study keeps of one run's [`Summary`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// Tets.
    pub tets: usize,
    /// Cohesive elements.
    pub cohesive: usize,
    /// Mean cohesive facet area (mm^2).
    pub mean_facet_area: f64,
    /// Tensile strength: peak engineering stress (MPa).
    pub strength: f64,
    /// Strain at the peak.
    pub strain_at_peak: f64,
    /// Elastic modulus (MPa), fitted between 10 % and 50 % of the peak.
    pub modulus: Option<f64>,
    /// Fragments at the end.
    pub fragments: usize,
    /// Failed cohesive elements at the end.
    pub failed: usize,
    /// Failed facets whose normal lies within 30 degrees of z (crack perpendicular to the load).
    pub failed_within_30deg_of_z: usize,
    /// Dissipated energy at the end (N mm).
    pub dissipated: f64,
    /// External work at the end (N mm).
    pub external_work: f64,
    /// Largest relative energy balance error.
    pub max_balance_error: f64,
    /// Facet strengths capped to the law's limit.
    pub capped_strengths: usize,
    /// Time step (s).
    pub dt: f64,
    /// Steps taken.
    pub steps: u64,
    /// Why the run stopped.
    pub stop: String,
    /// Wall time of the explicit loop (s).
    pub loop_seconds: f64,
    /// Wall time of the setup (s).
    pub setup_seconds: f64,
    /// Loop wall time per tet per step (ns).
    pub ns_per_tet_step: f64,
    /// With extrinsic insertion: what it did (absent in records of
    /// intrinsic runs and in those written before it was kept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub insertion: Option<InsertionMeasures>,
    /// Where the failed facets are (absent in records written before it
    /// was kept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crack: Option<CrackMeasures>,
    /// Every fragment's equivalent size (6 V / pi)^(1/3) (mm), in the
    /// order of `fragments.csv`, for the studies that keep them
    /// ([`crate::study::RunSpec::keep_fragments`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fragment_sizes: Option<Vec<f64>>,
}

/// What a study keeps of a run's crack statistics ([`crate::run::Crack`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrackMeasures {
    /// Area-weighted mean z of the failed facets' centroids (mm).
    pub mean_z: f64,
    /// Area-weighted standard deviation of those z (mm): 0 for a flat crack.
    pub std_z: f64,
    /// Sum over failed facets of area x |n_z|, over the cross-section Lx Ly
    /// (about 1 for one flat crack through the section).
    pub projected_area_ratio: f64,
    /// Area-weighted mean |n_z| of the failed facets.
    pub mean_abs_nz: f64,
    /// The projected crack area, sum over failed facets of area x |n_z| (mm^2):
    /// `projected_area_ratio` times the mesh's Lx Ly.
    pub projected_area: f64,
}

/// What a study keeps of an extrinsic run's insertion report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct InsertionMeasures {
    /// Candidate facets (interior facets of the region).
    pub candidates: usize,
    /// Facets inserted.
    pub inserted: usize,
    /// Steps in which some facet was inserted.
    pub events: usize,
    /// Step of the first insertion (0: none).
    pub first_step: u64,
    /// Nodes of the conforming mesh the run started on.
    pub nodes_at_start: usize,
    /// Nodes at the end, after splitting.
    pub nodes: usize,
}

impl Measures {
    /// The measures of a run's summary.
    pub fn of(s: &Summary) -> Self {
        Measures {
            tets: s.tets,
            cohesive: s.cohesive,
            mean_facet_area: s.mean_facet_area,
            strength: s.peak_stress,
            strain_at_peak: s.strain_at_peak,
            modulus: s.modulus,
            fragments: s.fragments,
            failed: s.failed,
            failed_within_30deg_of_z: s.failed_within_30deg_of_z,
            dissipated: s.energy.dissipated,
            external_work: s.external_work,
            max_balance_error: s.max_balance_error,
            capped_strengths: s.capped_strengths,
            dt: s.time_step.dt,
            steps: s.steps,
            stop: serde_json::to_value(s.stop)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default(),
            loop_seconds: s.loop_seconds,
            setup_seconds: s.setup_seconds,
            ns_per_tet_step: s.ns_per_tet_step,
            insertion: s.insertion.as_ref().map(|i| InsertionMeasures {
                candidates: i.candidates,
                inserted: i.inserted,
                events: i.events,
                first_step: i.first_step,
                nodes_at_start: i.nodes_at_start,
                nodes: s.nodes,
            }),
            crack: Some(CrackMeasures {
                mean_z: s.crack.mean_z,
                std_z: s.crack.std_z,
                projected_area_ratio: s.crack.projected_area_ratio,
                mean_abs_nz: s.crack.mean_abs_nz,
                projected_area: s.crack.projected_area_ratio * s.size[0] * s.size[1],
            }),
            fragment_sizes: None,
        }
    }

    /// Dissipated energy per projected crack area (N/mm): `dissipated`
    /// over [`CrackMeasures::projected_area`]; `None` without crack
    /// measures or without a failed facet. One flat crack through the
    /// section that dissipates only in its own facets gives G1c.
    pub fn dissipated_per_crack_area(&self) -> Option<f64> {
        let c = self.crack?;
        (c.projected_area > 0.0).then(|| self.dissipated / c.projected_area)
    }

    /// Wall time of the run: setup and loop (s).
    pub fn wall_seconds(&self) -> f64 {
        self.loop_seconds + self.setup_seconds
    }

    /// The same with the wall-time fields zeroed: what must not depend on
    /// the machine, the shard or the number of parallel runs.
    pub fn without_timing(&self) -> Self {
        Measures {
            loop_seconds: 0.0,
            setup_seconds: 0.0,
            ns_per_tet_step: 0.0,
            ..self.clone()
        }
    }
}

/// One finished run: `runs/<id>/result.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The spec's id.
    pub id: String,
    /// The spec's group.
    pub group: String,
    /// The spec's series.
    pub series: String,
    /// The seed.
    pub seed: u64,
    /// The measures, or `None` if the run failed.
    pub measures: Option<Measures>,
    /// Why the run failed (e.g. unstable), if it did.
    pub error: Option<String>,
    /// The stress-strain curve: (strain, stress in MPa) per row.
    pub curve: Vec<[f64; 2]>,
    /// The key of the scene the run ran ([`super::store::scene_key`]),
    /// so that a resumed study reruns a record made for another scene;
    /// absent in records written before keys were kept.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene_key: Option<String>,
}

impl Record {
    /// The stress-strain curve as a plot line (strain in 10^-3, MPa).
    pub fn curve_series(&self, label: String, color: usize) -> figures::Series {
        figures::Series {
            label,
            color,
            kind: figures::Kind::Line,
            points: self.curve.iter().map(|p| (p[0] * 1e3, p[1])).collect(),
        }
    }
}

impl Record {
    /// The record with wall times zeroed (see [`Measures::without_timing`]).
    pub fn without_timing(&self) -> Self {
        Record {
            measures: self.measures.as_ref().map(Measures::without_timing),
            ..self.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::summary_example;

    /// `runs/paper-case1-s1/result.json` of a one-run mesh study written
    /// before the rename of `Summary::strength` (curve cut to 3 rows).
    const OLD_RESULT: &str = r#"{"id": "paper-case1-s1", "group": "case 1", "series": "paper", "seed": 1,
        "measures": {"tets": 681, "cohesive": 1262, "mean_facet_area": 0.03856648717030981,
        "strength": 433.6948479722655, "strain_at_peak": 0.00133836832064873, "modulus": 317872.11830916343,
        "fragments": 2, "failed": 26, "failed_within_30deg_of_z": 10, "dissipated": 0.061690432837358325,
        "external_work": 0.550791168352811, "max_balance_error": 0.0007272149139267925, "capped_strengths": 0,
        "dt": 1.2275004775193309e-09, "steps": 9450, "stop": "post_peak_drop", "loop_seconds": 0.490833503,
        "setup_seconds": 0.03424149, "ns_per_tet_step": 76.27026905655393}, "error": null,
        "curve": [[1.4730005730231971e-07, 0.7580326165712837], [3.535201375255672e-06, 10.577968741981467],
        [6.923102693209022e-06, 9.15837612211155]]}"#;

    #[test]
    fn old_result_json_still_reads() {
        let r: Record = serde_json::from_str(OLD_RESULT).unwrap();
        let m = r.measures.unwrap();
        assert_eq!(
            (r.id.as_str(), m.strength, m.steps),
            ("paper-case1-s1", 433.6948479722655, 9450)
        );
        assert_eq!(r.curve.len(), 3);
        // What a study keeps of a summary is still written under the old name.
        let now = serde_json::to_value(Measures::of(&summary_example())).unwrap();
        assert_eq!(now["strength"], 421.5);
        let old: serde_json::Value = serde_json::from_str(OLD_RESULT).unwrap();
        let keys = |v: &serde_json::Value| v.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
        // Every old key is still written; the crack measures are the only new one.
        let (now_keys, old_keys) = (keys(&now), keys(&old["measures"]));
        let new: Vec<&String> = now_keys.iter().filter(|k| !old_keys.contains(k)).collect();
        assert_eq!(new, ["crack"]);
        assert!(old_keys.iter().all(|k| now_keys.contains(k)));
        assert_eq!((m.insertion, m.crack), (None, None));
    }

    #[test]
    fn crack_measures_and_energy_per_area_works() {
        let mut s = summary_example();
        s.size = [1.5, 0.5, 2.5];
        s.energy.dissipated = 0.06;
        s.crack = crate::run::Crack {
            mean_z: 1.2,
            std_z: 0.1,
            projected_area_ratio: 1.2,
            mean_abs_nz: 0.8,
        };
        let m = Measures::of(&s);
        let c = m.crack.unwrap();
        assert!((c.projected_area - 0.9).abs() < 1e-12, "{c:?}");
        assert!((m.dissipated_per_crack_area().unwrap() - 0.06 / 0.9).abs() < 1e-12);
        let back: Measures = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(back, m);
        // No failed facet: no crack area, no energy per area.
        assert_eq!(Measures::of(&summary_example()).dissipated_per_crack_area(), None);
    }

    #[test]
    fn insertion_measures_round_trip_works() {
        let mut s = summary_example();
        s.nodes = 90;
        s.insertion = Some(crate::solver::extrinsic::InsertionReport {
            candidates: 100,
            inserted: 7,
            events: 3,
            first_step: 1200,
            nodes_at_start: 80,
            ..Default::default()
        });
        let m = Measures::of(&s);
        let i = m.insertion.unwrap();
        assert_eq!(
            (
                i.candidates,
                i.inserted,
                i.events,
                i.first_step,
                i.nodes_at_start,
                i.nodes
            ),
            (100, 7, 3, 1200, 80, 90)
        );
        let back: Measures = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(back, m);
    }
}
