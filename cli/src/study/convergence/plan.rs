//! The convergence study's plan: the series (a strength model with a
//! cohesive law), the meshes (Table 2 cases and finer ones), the rate
//! check and the runs, cheap ones first.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::Error;
use crate::mesh::PAPER_CASES;
use crate::scene::{FlawScene, InitialVelocity, InsertedLaw, Insertion, PenaltyModel, Scene, StrengthModel};
use crate::study::spec::{Ensemble, RunSpec, tag};

/// The study's top velocity v0 (mm/s) when neither `--v0` nor `--scene`
/// sets one. The speed-against-error study recommended 100 mm/s, but at
/// 100 mm/s the rate check missed its 1 % bar on Case 3 paper-intrinsic
/// (+1.2 % against 1 mm/s, studies/README.md); 50 mm/s is the setting
/// the study moved to (studies/convergence-v100/ keeps the 100 mm/s runs).
pub const STUDY_VELOCITY: f64 = 50.0;

/// The study's initial velocity when neither `--initial` nor `--scene`
/// sets one: the field of the uniform strain rate, so that no start-up
/// wave runs through the specimen. From rest, v0 = 100 mm/s missed the
/// 1 % bar of the rate check on two meshes (+1.5 % and +1.1 %, docs in
/// studies/README.md).
pub const STUDY_INITIAL: InitialVelocity = InitialVelocity::Linear;

/// Where the facet strengths come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// Eq. (8) with the base scene's m_a (the paper's -11).
    Paper,
    /// Eq. (8) with m_a = +m0 (weakest-link area scaling).
    WeakestLink,
    /// The flaw model: the flaws live in the specimen (docs/theory.md#flaw-model).
    Flaws,
}

impl Model {
    /// The models in the study's order.
    pub const ALL: [Model; 3] = [Model::Paper, Model::WeakestLink, Model::Flaws];

    /// The model's name (series names, `--models`).
    pub fn name(self) -> &'static str {
        match self {
            Model::Paper => "paper",
            Model::WeakestLink => "weakest-link",
            Model::Flaws => "flaws",
        }
    }
}

/// How the cohesive elements enter and stiffen the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Law {
    /// Pre-inserted elements with the base scene's penalty (the paper's model).
    Intrinsic,
    /// Pre-inserted elements with a penalty scaled with the facet's size,
    /// K1 = alpha E / h_facet ([`scaled_penalty`]).
    Scaled,
    /// Elements inserted when the facet traction reaches its strength, with
    /// the shifted intrinsic law (docs/theory.md#shifted-insertion).
    Extrinsic,
}

impl Law {
    /// The laws in the study's order.
    pub const ALL: [Law; 3] = [Law::Intrinsic, Law::Scaled, Law::Extrinsic];

    /// The law's name (series names, `--laws`).
    pub fn name(self) -> &'static str {
        match self {
            Law::Intrinsic => "intrinsic",
            Law::Scaled => "scaled",
            Law::Extrinsic => "extrinsic",
        }
    }
}

/// A series: a strength model with a cohesive law, named `model-law`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Pair {
    /// The strength model.
    pub model: Model,
    /// The cohesive law.
    pub law: Law,
}

impl Pair {
    /// The paper's series: Eq. (8) with m_a = -11 and pre-inserted elements.
    pub const PAPER: Pair = Pair {
        model: Model::Paper,
        law: Law::Intrinsic,
    };

    /// The series' name (`paper-intrinsic`, run ids, tables).
    pub fn name(self) -> String {
        format!("{}-{}", self.model.name(), self.law.name())
    }

    /// Sets the strength model and the cohesive law of `s` to this
    /// series' (the rest of the scene is left as it is).
    pub fn apply(self, s: &mut Scene) {
        let weibull = |s: &mut Scene| {
            s.strength_model = StrengthModel::Weibull;
            // The `[flaws]` section applies to the flaw model only.
            s.flaws = FlawScene::default();
        };
        match self.model {
            Model::Paper => weibull(s),
            Model::WeakestLink => {
                weibull(s);
                s.weibull.area_modulus = s.weibull.modulus;
            }
            Model::Flaws => s.strength_model = StrengthModel::Flaws,
        }
        // The table's penalty unless the law is the scaled one.
        s.cohesive.penalty = PenaltyModel::Table;
        let intrinsic = |s: &mut Scene| {
            s.cohesive.insertion = Insertion::Intrinsic;
            s.cohesive.inserted_law = InsertedLaw::Rigid;
        };
        match self.law {
            Law::Intrinsic => intrinsic(s),
            Law::Scaled => {
                intrinsic(s);
                scaled_penalty(s);
            }
            Law::Extrinsic => {
                s.cohesive.insertion = Insertion::Extrinsic;
                s.cohesive.inserted_law = InsertedLaw::Shifted;
            }
        }
    }
}

fn unknown(what: &str, text: &str, names: &[&str]) -> String {
    format!("`{text}` is not a {what} (one of {})", names.join(", "))
}

impl FromStr for Model {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Model::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| unknown("model", s, &Model::ALL.map(Model::name)))
    }
}

impl FromStr for Law {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Law::ALL
            .into_iter()
            .find(|l| l.name() == s)
            .ok_or_else(|| unknown("law", s, &Law::ALL.map(Law::name)))
    }
}

impl FromStr for Pair {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Model::ALL
            .into_iter()
            .find_map(|model| {
                let law = s.strip_prefix(model.name())?.strip_prefix('-')?.parse().ok()?;
                Some(Pair { model, law })
            })
            .ok_or_else(|| format!("`{s}` is not a series `model-law` (e.g. flaws-extrinsic)"))
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Law {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Pair {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// A mesh of the study: a Table 2 case or a target size past them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mesh {
    /// Table 2 case 1..4 (`mesh.case`).
    Case(u8),
    /// The box mesher at this target size (mm, `mesh.h`).
    Fine(f64),
}

impl Mesh {
    /// The group of its runs: `case 2`, `h 0.05`.
    pub fn group(self) -> String {
        match self {
            Mesh::Case(c) => format!("case {c}"),
            Mesh::Fine(h) => format!("h {h}"),
        }
    }

    /// Its part of a run id: `case2`, `h0.05`.
    fn id(self) -> String {
        match self {
            Mesh::Case(c) => format!("case{c}"),
            Mesh::Fine(h) => format!("h{}", tag(h)),
        }
    }

    /// The box mesher's target size (mm): a case's calibrated `h`
    /// ([`PAPER_CASES`]; NaN for a case that is not in Table 2) or the
    /// given one.
    pub fn mesher_h(self) -> f64 {
        match self {
            Mesh::Case(c) => PAPER_CASES.iter().find(|p| p.case == c).map_or(f64::NAN, |p| p.h),
            Mesh::Fine(h) => h,
        }
    }
}

impl fmt::Display for Mesh {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.group())
    }
}

/// One run of the plan, before its scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planned {
    /// The mesh.
    pub mesh: Mesh,
    /// The series.
    pub pair: Pair,
    /// The seed (mesh and facet strengths or flaws).
    pub seed: u64,
    /// The rate check's velocity (mm/s); `None` at the study's own.
    pub rate: Option<f64>,
}

impl Planned {
    /// The run id: `paper-intrinsic-case1-s1`, `flaws-extrinsic-h0.035-s2`,
    /// `paper-intrinsic-case2-s1-v1` (a rate run).
    pub fn id(&self) -> String {
        let mut id = format!("{}-{}-s{}", self.pair, self.mesh.id(), self.seed);
        if let Some(v) = self.rate {
            id.push_str(&format!("-v{}", tag(v)));
        }
        id
    }

    /// The group: the mesh, and for a rate run its velocity too
    /// (`case 2 at 1 mm/s`), so that the rate runs are not pooled with
    /// the study's.
    pub fn group(&self) -> String {
        match self.rate {
            Some(v) => format!("{} at {v} mm/s", self.mesh.group()),
            None => self.mesh.group(),
        }
    }
}

/// Options of the convergence study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceStudy {
    /// Base scene (its `loading.velocity` is the study's v0), realizations
    /// on the Table 2 cases and the first seed.
    pub ensemble: Ensemble,
    /// Table 2 cases, every series on each.
    pub cases: Vec<u8>,
    /// Target sizes past the cases (mm), the paper's series and the best pair only.
    pub fine_h: Vec<f64>,
    /// Realizations on the fine meshes.
    pub fine_realizations: usize,
    /// Strength models of the series on the cases.
    pub models: Vec<Model>,
    /// Cohesive laws of the series on the cases.
    pub laws: Vec<Law>,
    /// The series run besides the paper's on the fine meshes and in the rate check.
    pub best: Pair,
    /// Table 2 cases of the rate check (the first seed).
    pub rate_cases: Vec<u8>,
    /// The rate check's velocity (mm/s; the paper's v0 = 1).
    pub rate_velocity: f64,
}

fn push_new<T: PartialEq>(list: &mut Vec<T>, x: T) {
    if !list.contains(&x) {
        list.push(x);
    }
}

fn ascending(cases: &[u8]) -> Vec<u8> {
    let mut c = cases.to_vec();
    c.sort_unstable();
    c.dedup();
    c
}

/// Turns the scaled-penalty law on: K1 = alpha E / h_facet, alpha the
/// base scene's `cohesive.penalty_alpha` (docs/theory.md#size-scaled-penalty).
fn scaled_penalty(scene: &mut Scene) {
    scene.cohesive.penalty = PenaltyModel::Scaled;
}

impl ConvergenceStudy {
    /// The series on the cases: every model with every law, model by model.
    pub fn case_series(&self) -> Vec<Pair> {
        let mut out = Vec::new();
        for &model in &self.models {
            for &law in &self.laws {
                push_new(&mut out, Pair { model, law });
            }
        }
        out
    }

    /// The series on the fine meshes and in the rate check: the paper's and the best pair.
    pub fn fine_series(&self) -> Vec<Pair> {
        let mut out = vec![Pair::PAPER];
        push_new(&mut out, self.best);
        out
    }

    /// Every series of the study: those of the cases, then the others of the fine meshes.
    pub fn series(&self) -> Vec<Pair> {
        let mut out = if self.cases.is_empty() {
            Vec::new()
        } else {
            self.case_series()
        };
        for p in self.fine_series() {
            if !self.fine_h.is_empty() || !self.rate_cases.is_empty() {
                push_new(&mut out, p);
            }
        }
        out
    }

    /// The fine meshes, coarsest first.
    fn fine(&self) -> Vec<Mesh> {
        let mut h = self.fine_h.clone();
        h.sort_by(|a, b| b.total_cmp(a));
        h.dedup();
        h.into_iter().map(Mesh::Fine).collect()
    }

    /// The meshes with runs at the study's velocity, coarsest (largest
    /// mesher size) first.
    pub fn meshes(&self) -> Vec<Mesh> {
        let mut m: Vec<Mesh> = ascending(&self.cases).into_iter().map(Mesh::Case).collect();
        for r in ascending(&self.rate_cases) {
            push_new(&mut m, Mesh::Case(r));
        }
        m.extend(self.fine());
        m.sort_by(|a, b| b.mesher_h().total_cmp(&a.mesher_h()));
        m
    }

    /// The runs in their order, cheap first so that shards and partial
    /// runs give results early: the cases ascending (seed by seed, every
    /// series), the fine meshes from coarse to fine, then the rate check
    /// (the study-velocity twins the cases lack, then the slow runs).
    pub fn runs(&self) -> Vec<Planned> {
        let mut out = Vec::new();
        let at = |mesh, pair, seed| Planned {
            mesh,
            pair,
            seed,
            rate: None,
        };
        for c in ascending(&self.cases) {
            for seed in self.ensemble.seeds() {
                for pair in self.case_series() {
                    out.push(at(Mesh::Case(c), pair, seed));
                }
            }
        }
        let first = self.ensemble.first_seed;
        for mesh in self.fine() {
            for seed in (0..self.fine_realizations as u64).map(|r| first + r) {
                for pair in self.fine_series() {
                    out.push(at(mesh, pair, seed));
                }
            }
        }
        let rate_cases = ascending(&self.rate_cases);
        for &c in &rate_cases {
            for pair in self.fine_series() {
                push_new(&mut out, at(Mesh::Case(c), pair, first));
            }
        }
        for &c in &rate_cases {
            for pair in self.fine_series() {
                out.push(Planned {
                    rate: Some(self.rate_velocity),
                    ..at(Mesh::Case(c), pair, first)
                });
            }
        }
        out
    }

    /// The scene of a run: the base scene on its mesh and seed with its
    /// model and law, and for a rate run the rate check's loading.
    pub fn scene(&self, run: &Planned) -> Scene {
        let mut s = self.ensemble.base.clone();
        match run.mesh {
            Mesh::Case(c) => {
                s.mesh.case = c;
                s.mesh.h = None;
            }
            Mesh::Fine(h) => s.mesh.h = Some(h),
        }
        s.mesh.file = None;
        s.seed = run.seed;
        run.pair.apply(&mut s);
        if let Some(v) = run.rate {
            at_velocity(&mut s, v);
        }
        s
    }

    fn check(&self) -> Result<(), Error> {
        let bad = |field: &str, reason: &str| {
            Err(Error::InvalidValue {
                field: field.into(),
                reason: reason.into(),
            })
        };
        if self.cases.is_empty() && self.fine_h.is_empty() {
            return bad(
                "study convergence",
                "needs a Table 2 case or a fine mesh (--cases, --h)",
            );
        }
        if !self.cases.is_empty() && (self.ensemble.realizations == 0 || self.case_series().is_empty()) {
            return bad(
                "study convergence",
                "the cases need a realization, a model and a law (--realizations, --models, --laws)",
            );
        }
        if !self.fine_h.is_empty() && self.fine_realizations == 0 {
            return bad("--fine-realizations", "the fine meshes need at least one");
        }
        let v = self.rate_velocity;
        if !self.rate_cases.is_empty()
            && (!v.is_finite() || v == 0.0 || v == self.ensemble.base.loading.velocity)
        {
            return bad(
                "--rate-velocity",
                "must be finite, non-zero and differ from the study's v0 (or give no --rate-cases)",
            );
        }
        Ok(())
    }

    /// The runs as specs, in the order of [`ConvergenceStudy::runs`].
    pub fn specs(&self, dir: &Path) -> Result<Vec<RunSpec>, Error> {
        self.check()?;
        Ok(self
            .runs()
            .iter()
            .map(|run| {
                let id = run.id();
                let mut scene = self.scene(run);
                scene.output.dir = dir.join("runs").join(&id);
                RunSpec {
                    id,
                    group: run.group(),
                    series: run.pair.name(),
                    seed: run.seed,
                    scene,
                    write: true,
                    keep_fragments: false,
                }
            })
            .collect())
    }
}

/// The rate check's loading: `v` throughout (no adaptive fast phase),
/// from rest as in the paper (the reference is the paper's loading, not
/// the study's shortcut), the ramp and the end time stretched by the
/// velocity ratio so that they end at the same strain as the twin's; the
/// end strain and the post-peak stop are strains and fractions, so the
/// slow run too stops once broken (`run/stop.rs`).
fn at_velocity(s: &mut Scene, v: f64) {
    let stretch = (s.loading.velocity / v).abs();
    s.loading.velocity = v;
    s.loading.initial = InitialVelocity::Rest;
    s.loading.ramp_time *= stretch;
    s.loading.end_time *= stretch;
    s.loading.fast_velocity = 0.0;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study() -> ConvergenceStudy {
        let mut base = Scene::default();
        base.loading.velocity = STUDY_VELOCITY;
        ConvergenceStudy {
            ensemble: Ensemble {
                base,
                realizations: 2,
                first_seed: 3,
            },
            cases: vec![2, 1],
            fine_h: vec![0.035, 0.05],
            fine_realizations: 1,
            models: Model::ALL.to_vec(),
            laws: vec![Law::Intrinsic, Law::Extrinsic],
            best: "flaws-extrinsic".parse().unwrap(),
            rate_cases: vec![2, 3],
            rate_velocity: 1.0,
        }
    }

    #[test]
    fn names_parse_back_works() {
        for model in Model::ALL {
            for law in Law::ALL {
                let p = Pair { model, law };
                assert_eq!(p.name().parse::<Pair>(), Ok(p));
            }
        }
        assert_eq!(
            "weakest-link-scaled".parse::<Pair>().unwrap().model,
            Model::WeakestLink
        );
        assert!("paper".parse::<Pair>().is_err());
        assert!("paper-stiff".parse::<Pair>().is_err());
        assert!("weibull".parse::<Model>().unwrap_err().contains("weakest-link"));
    }

    #[test]
    fn runs_cheap_first_with_twins_works() {
        let st = study();
        let runs = st.runs();
        let ids: Vec<String> = runs.iter().map(Planned::id).collect();
        // Cases 1, 2 x seeds 3, 4 x 6 series; h 0.05, 0.035 x 1 seed x 2
        // series; the twins of case 3 (case 2 has them); the slow runs.
        assert_eq!(runs.len(), 2 * 2 * 6 + 2 * 2 + 2 + 2 * 2);
        assert_eq!(ids[0], "paper-intrinsic-case1-s3");
        assert_eq!(ids[5], "flaws-extrinsic-case1-s3");
        assert_eq!(ids[6], "paper-intrinsic-case1-s4");
        assert_eq!(ids[24], "paper-intrinsic-h0.05-s3");
        assert_eq!(ids[27], "flaws-extrinsic-h0.035-s3");
        assert_eq!(
            &ids[28..],
            [
                "paper-intrinsic-case3-s3",
                "flaws-extrinsic-case3-s3",
                "paper-intrinsic-case2-s3-v1",
                "flaws-extrinsic-case2-s3-v1",
                "paper-intrinsic-case3-s3-v1",
                "flaws-extrinsic-case3-s3-v1",
            ]
        );
        let mut unique = ids.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), ids.len());
        assert_eq!(runs[30].group(), "case 2 at 1 mm/s");
        let meshes: Vec<String> = st.meshes().iter().map(|m| m.group()).collect();
        assert_eq!(meshes, ["case 1", "case 2", "case 3", "h 0.05", "h 0.035"]);
    }

    #[test]
    fn scenes_change_only_their_knobs_works() {
        let st = study();
        let base = &st.ensemble.base;
        let run = |pair: &str, mesh, rate| Planned {
            mesh,
            pair: pair.parse().unwrap(),
            seed: 9,
            rate,
        };
        let p = st.scene(&run("paper-intrinsic", Mesh::Case(2), None));
        assert_eq!((p.mesh.case, p.mesh.h, p.seed), (2, None, 9));
        assert_eq!(p.weibull, base.weibull);
        assert_eq!(p.strength_model, StrengthModel::Weibull);
        let w = st.scene(&run("weakest-link-intrinsic", Mesh::Case(2), None));
        assert_eq!(w.weibull.area_modulus, base.weibull.modulus);
        let f = st.scene(&run("flaws-extrinsic", Mesh::Fine(0.05), None));
        assert_eq!((f.strength_model, f.mesh.h), (StrengthModel::Flaws, Some(0.05)));
        assert_eq!(
            (f.cohesive.insertion, f.cohesive.inserted_law),
            (Insertion::Extrinsic, InsertedLaw::Shifted)
        );
        // A base with the flaw model and the rigid extrinsic law: the
        // Weibull and intrinsic series drop what does not apply to them.
        let mut st2 = st.clone();
        st2.ensemble.base.strength_model = StrengthModel::Flaws;
        st2.ensemble.base.flaws.intrinsic_ratio = 1.5;
        st2.ensemble.base.cohesive.insertion = Insertion::Extrinsic;
        let p2 = st2.scene(&run("paper-scaled", Mesh::Case(1), None));
        assert_eq!(p2.strength_model, StrengthModel::Weibull);
        assert_eq!(p2.cohesive.insertion, Insertion::Intrinsic);
        let k = st.scene(&run("flaws-scaled", Mesh::Case(3), None));
        assert_eq!(k.cohesive.penalty, PenaltyModel::Scaled);
        assert_eq!(k.cohesive.insertion, Insertion::Intrinsic);
        // A scaled base: only the scaled series keeps it.
        let mut st4 = st.clone();
        st4.ensemble.base.cohesive.penalty = PenaltyModel::Scaled;
        for pair in ["paper-intrinsic", "flaws-extrinsic"] {
            assert_eq!(
                st4.scene(&run(pair, Mesh::Case(1), None)).cohesive.penalty,
                PenaltyModel::Table
            );
        }
        for s in [&p, &w, &f, &p2, &k] {
            s.validate().unwrap();
        }
        // The rate run: the paper's v0, the ramp and end time stretched.
        let mut st3 = st.clone();
        st3.ensemble.base.loading.ramp_time = 1e-6;
        st3.ensemble.base.loading.end_time = 2e-5;
        st3.ensemble.base.loading.fast_velocity = 300.0;
        let slow = st3.scene(&run("paper-intrinsic", Mesh::Case(2), Some(1.0)));
        let twin = st3.scene(&run("paper-intrinsic", Mesh::Case(2), None));
        assert_eq!(slow.loading.velocity, 1.0);
        // Stretched by the twin's v0 over the rate run's (1 mm/s).
        let stretch = st3.ensemble.base.loading.velocity;
        assert!(stretch > 1.0);
        assert!((slow.loading.ramp_time - 1e-6 * stretch).abs() < 1e-15);
        assert!((slow.loading.end_time - 2e-5 * stretch).abs() < 1e-15);
        assert_eq!(slow.loading.fast_velocity, 0.0);
        assert_eq!(slow.loading.end_strain, twin.loading.end_strain);
        assert_eq!(twin.loading, st3.ensemble.base.loading);
        // The study's linear start stays on the twins; the slow run is the
        // paper's loading, from rest.
        let mut st5 = st.clone();
        st5.ensemble.base.loading.initial = InitialVelocity::Linear;
        let slow = st5.scene(&run("flaws-extrinsic", Mesh::Case(3), Some(1.0)));
        let twin = st5.scene(&run("flaws-extrinsic", Mesh::Case(3), None));
        assert_eq!(
            (slow.loading.initial, twin.loading.initial),
            (InitialVelocity::Rest, InitialVelocity::Linear)
        );
        slow.validate().unwrap();
        twin.validate().unwrap();
    }

    #[test]
    fn bad_plans_refused_works() {
        let dir = Path::new("x");
        assert!(study().specs(dir).is_ok());
        let mut s = study();
        s.rate_velocity = STUDY_VELOCITY;
        assert!(s.specs(dir).is_err());
        s.rate_cases.clear();
        assert!(s.specs(dir).is_ok());
        let mut s = study();
        (s.cases, s.fine_h) = (vec![], vec![]);
        assert!(s.specs(dir).is_err());
        let mut s = study();
        s.laws.clear();
        assert!(s.specs(dir).is_err());
        s.cases.clear();
        // Fine meshes alone need no law list.
        assert!(s.specs(dir).is_ok());
        s.fine_realizations = 0;
        assert!(s.specs(dir).is_err());
    }
}
