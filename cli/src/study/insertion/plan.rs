//! The insertion study's plan: the three series, Table 2's cases and the runs.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::Error;
use crate::insertion::Region;
use crate::scene::{InsertedLaw, Insertion, Scene};
use crate::study::spec::{Ensemble, RunSpec};

/// End strain of the conforming runs (they never fail, so nothing else
/// stops them), unless the base scene's is smaller.
pub const CONFORMING_END_STRAIN: f64 = 1.6e-3;

/// A series of the insertion study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Series {
    /// Cohesive elements on every facet of the region before the run (the paper).
    Intrinsic,
    /// Elements inserted when the facet traction reaches the strength.
    Extrinsic,
    /// No cohesive element: the modulus reference.
    Conforming,
}

impl Series {
    /// The series in the study's order.
    pub const ALL: [Series; 3] = [Series::Intrinsic, Series::Extrinsic, Series::Conforming];

    /// The series' name (run ids, tables, CSV).
    pub fn name(self) -> &'static str {
        match self {
            Series::Intrinsic => "intrinsic",
            Series::Extrinsic => "extrinsic",
            Series::Conforming => "conforming",
        }
    }
}

/// Options of the insertion study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InsertionStudy {
    /// Base scene and realizations.
    pub ensemble: Ensemble,
    /// Table 2 cases.
    pub cases: Vec<u8>,
}

impl InsertionStudy {
    /// The scene of one run: the base scene on Table 2 case `case` with
    /// seed `seed` (so the series share the mesh and the Eq. (8) facet
    /// strengths), changed only in how cohesive elements enter.
    pub fn scene(&self, series: Series, case: u8, seed: u64) -> Scene {
        let mut scene = self.ensemble.base.clone();
        scene.mesh.case = case;
        scene.mesh.h = None;
        scene.mesh.file = None;
        scene.seed = seed;
        // The base scene's `cohesive.inserted_law` is the extrinsic
        // series' (the others insert nothing during the run).
        match series {
            Series::Intrinsic => {
                scene.cohesive.insertion = Insertion::Intrinsic;
                scene.cohesive.inserted_law = InsertedLaw::Rigid;
            }
            Series::Extrinsic => scene.cohesive.insertion = Insertion::Extrinsic,
            Series::Conforming => {
                scene.cohesive.insertion = Insertion::Intrinsic;
                scene.cohesive.inserted_law = InsertedLaw::Rigid;
                scene.cohesive.region = Region::None;
                scene.loading.end_strain = scene.loading.end_strain.min(CONFORMING_END_STRAIN);
            }
        }
        scene
    }

    /// One run per series, case and realization, in that order.
    pub fn specs(&self, dir: &Path) -> Result<Vec<RunSpec>, Error> {
        if self.cases.is_empty() || self.ensemble.realizations == 0 {
            return Err(Error::InvalidValue {
                field: "study insertion".into(),
                reason: "needs at least one case and one realization".into(),
            });
        }
        if self.ensemble.base.cohesive.region == Region::None {
            return Err(Error::InvalidValue {
                field: "cohesive.region".into(),
                reason: "the insertion study needs facets that can crack (the base scene's region is none)"
                    .into(),
            });
        }
        let mut specs = Vec::new();
        for series in Series::ALL {
            for &case in &self.cases {
                for seed in self.ensemble.seeds() {
                    let id = format!("{}-case{case}-s{seed}", series.name());
                    let mut scene = self.scene(series, case, seed);
                    scene.output.dir = dir.join("runs").join(&id);
                    specs.push(RunSpec {
                        id,
                        group: group(case),
                        series: series.name().to_string(),
                        seed,
                        scene,
                        write: true,
                        keep_fragments: false,
                    });
                }
            }
        }
        Ok(specs)
    }
}

/// The group of a case's runs.
pub(super) fn group(case: u8) -> String {
    format!("case {case}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(realizations: usize, cases: Vec<u8>) -> InsertionStudy {
        InsertionStudy {
            ensemble: Ensemble {
                base: Scene::default(),
                realizations,
                first_seed: 5,
            },
            cases,
        }
    }

    #[test]
    fn specs_series_then_cases_then_seeds_works() {
        let specs = study(2, vec![1, 3]).specs(Path::new("/tmp/x")).unwrap();
        let ids: Vec<&str> = specs.iter().map(|s| s.id.as_str()).collect();
        let mut expected = Vec::new();
        for series in ["intrinsic", "extrinsic", "conforming"] {
            for case in [1, 3] {
                for seed in [5, 6] {
                    expected.push(format!("{series}-case{case}-s{seed}"));
                }
            }
        }
        assert_eq!(ids, expected);
        for s in &specs {
            assert_eq!(s.group, format!("case {}", s.scene.mesh.case));
            assert!(s.id.starts_with(&s.series));
            assert_eq!((s.scene.seed, s.seed), (s.seed, s.seed));
            assert_eq!(s.scene.output.dir, Path::new("/tmp/x/runs").join(&s.id));
        }
    }

    #[test]
    fn scenes_differ_only_in_the_insertion_works() {
        let st = study(1, vec![2]);
        let base = &st.ensemble.base;
        let i = st.scene(Series::Intrinsic, 2, 7);
        let x = st.scene(Series::Extrinsic, 2, 7);
        let c = st.scene(Series::Conforming, 2, 7);
        assert_eq!(i.cohesive.insertion, Insertion::Intrinsic);
        assert_eq!(x.cohesive.insertion, Insertion::Extrinsic);
        assert_eq!(c.cohesive.insertion, Insertion::Intrinsic);
        assert_eq!((i.cohesive.region, x.cohesive.region), (Region::All, Region::All));
        assert_eq!(c.cohesive.region, Region::None);
        assert_eq!(c.loading.end_strain, CONFORMING_END_STRAIN);
        assert_eq!(i.loading.end_strain, base.loading.end_strain);
        // Apart from the insertion, the intrinsic and extrinsic scenes are the same.
        let mut x_as_i = x.clone();
        x_as_i.cohesive.insertion = Insertion::Intrinsic;
        assert_eq!(x_as_i, i);
        assert_eq!((i.seed, i.mesh.case), (7, 2));
        for s in [&i, &x, &c] {
            s.validate().unwrap();
        }
        // A base with the shifted law: the extrinsic series takes it, the
        // others (which refuse it) do not.
        let mut st = st;
        st.ensemble.base.cohesive.inserted_law = InsertedLaw::Shifted;
        let (i, x, c) = (
            st.scene(Series::Intrinsic, 2, 7),
            st.scene(Series::Extrinsic, 2, 7),
            st.scene(Series::Conforming, 2, 7),
        );
        assert_eq!(x.cohesive.inserted_law, InsertedLaw::Shifted);
        assert_eq!(i.cohesive.inserted_law, InsertedLaw::Rigid);
        for s in [&i, &x, &c] {
            s.validate().unwrap();
        }
    }

    #[test]
    fn smaller_end_strain_kept_empty_plans_refused_works() {
        let mut st = study(1, vec![1]);
        st.ensemble.base.loading.end_strain = 1e-3;
        assert_eq!(st.scene(Series::Conforming, 1, 1).loading.end_strain, 1e-3);
        assert!(study(0, vec![1]).specs(Path::new("x")).is_err());
        assert!(study(1, vec![]).specs(Path::new("x")).is_err());
        let mut none = study(1, vec![1]);
        none.ensemble.base.cohesive.region = Region::None;
        assert!(none.specs(Path::new("x")).is_err());
    }
}
