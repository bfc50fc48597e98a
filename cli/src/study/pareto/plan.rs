//! The Pareto study's plan: its options, the settings (knobs turned away
//! from the reference) and one run per setting and seed.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::Error;
use crate::scene::{Integration, Precision, Scene, StepRule};
use crate::study::spec::{Ensemble, RunSpec, tag};

/// The knobs a setting sets.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Knobs {
    /// Top velocity v0 (mm/s).
    pub velocity: f64,
    /// Cosine ramp of the velocity over `ramp_fraction` of the time to the onset strain.
    pub ramp: bool,
    /// Time step rule.
    pub rule: StepRule,
    /// Fraction of the critical step.
    pub safety: f64,
    /// Table 2 case.
    pub case: u8,
    /// Cohesive integration.
    pub integration: Integration,
    /// Adaptive loading: fast velocity until the first damage (mm/s); 0 = off.
    #[serde(default)]
    pub fast_velocity: f64,
    /// Mass scaling factor (1 = none).
    #[serde(default = "unit")]
    pub mass_scaling: f64,
    /// Floating-point precision of the elements.
    #[serde(default)]
    pub precision: Precision,
}

fn unit() -> f64 {
    1.0
}

/// One setting of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Setting {
    /// File-name-safe name.
    pub name: String,
    /// Which knob it turns ("reference", "v0", "v0+ramp", "time step", "mesh", "integration", "adaptive loading", "precision", "mass scaling").
    pub knob: String,
    /// Its knobs.
    pub knobs: Knobs,
}

/// Options of the Pareto study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoStudy {
    /// Base scene and the shared seeds.
    pub ensemble: Ensemble,
    /// Reference v0 (mm/s).
    pub reference_velocity: f64,
    /// Reference fraction of the critical step.
    pub reference_safety: f64,
    /// v0 sweep (mm/s), each without and (if `ramps`) with a ramp, at the
    /// reference safety and at each of `velocity_safeties`.
    pub velocities: Vec<f64>,
    /// Also run each v0 with a ramp.
    pub ramps: bool,
    /// Ramp time as a fraction of the time to reach the onset strain
    /// sigma_0/E ([`Scene::onset_strain`]) at v0.
    pub ramp_fraction: f64,
    /// Further safeties the v0 sweep is combined with.
    pub velocity_safeties: Vec<f64>,
    /// Time step safeties at `knob_velocity`.
    pub safeties: Vec<f64>,
    /// The paper's Eq. (9) rule (alpha of the base scene, capped at the critical step) at `knob_velocity`.
    pub paper_rule: bool,
    /// Gauss integration at `knob_velocity` (or nodal, if the base is Gauss).
    pub other_integration: bool,
    /// Other Table 2 cases at `knob_velocity` (a finer mesh is also a different realization of the flaws).
    pub cases: Vec<u8>,
    /// v0 of the time step, integration and mesh knobs (default: the reference v0).
    pub knob_velocity: Option<f64>,
    /// Adaptive loading: fast velocities (mm/s), each tried at every v0 of
    /// `adaptive_velocities`.
    #[serde(default)]
    pub fast_velocities: Vec<f64>,
    /// The v0 (mm/s) adaptive loading is tried at (empty: the knob v0),
    /// at the reference safety and each of `velocity_safeties`.
    #[serde(default)]
    pub adaptive_velocities: Vec<f64>,
    /// Mass scaling factors tried at `knob_velocity`.
    #[serde(default)]
    pub mass_scalings: Vec<f64>,
    /// The v0 (mm/s) the other precision (f32, or f64 if the base is f32)
    /// is tried at, at the reference safety and each of `velocity_safeties`.
    #[serde(default)]
    pub precision_velocities: Vec<f64>,
}

impl ParetoStudy {
    /// True if a folder planned as `old` can be resumed with this plan:
    /// same base scene, first seed, reference and ramp fraction (the run
    /// names encode every other knob, so settings and seeds may be added).
    pub fn resumes(&self, old: &ParetoStudy) -> bool {
        self.ensemble.base == old.ensemble.base
            && self.ensemble.first_seed == old.ensemble.first_seed
            && self.reference_velocity == old.reference_velocity
            && self.reference_safety == old.reference_safety
            && self.ramp_fraction == old.ramp_fraction
    }

    /// The reference knobs.
    pub fn reference(&self) -> Knobs {
        let b = &self.ensemble.base;
        Knobs {
            velocity: self.reference_velocity,
            ramp: false,
            rule: StepRule::Critical,
            safety: self.reference_safety,
            case: b.mesh.case,
            integration: b.cohesive.integration,
            fast_velocity: 0.0,
            mass_scaling: b.time.mass_scaling,
            precision: b.precision,
        }
    }

    /// The settings, reference first, duplicates dropped.
    pub fn settings(&self) -> Vec<Setting> {
        let r = self.reference();
        let mut out = vec![Setting {
            name: "reference".into(),
            knob: "reference".into(),
            knobs: r,
        }];
        let mut push = |name: String, knob: &str, knobs: Knobs| {
            if !out.iter().any(|s| s.knobs == knobs) {
                out.push(Setting {
                    name,
                    knob: knob.into(),
                    knobs,
                });
            }
        };
        // Names of settings away from the reference safety say so.
        let at_safety = |mut name: String, safety: f64| {
            if safety != r.safety {
                let _ = write!(name, "-safety-{}", tag(safety));
            }
            name
        };
        let mut safeties = vec![r.safety];
        for s in &self.velocity_safeties {
            if !safeties.contains(s) {
                safeties.push(*s);
            }
        }
        for &safety in &safeties {
            for &v in &self.velocities {
                for ramp in [false, true] {
                    if ramp && !self.ramps {
                        continue;
                    }
                    let name = format!("v0-{}{}", tag(v), if ramp { "-ramp" } else { "" });
                    let knob = if ramp { "v0+ramp" } else { "v0" };
                    push(
                        at_safety(name, safety),
                        knob,
                        Knobs {
                            velocity: v,
                            ramp,
                            safety,
                            ..r
                        },
                    );
                }
            }
        }
        let kv = self.knob_velocity.unwrap_or(r.velocity);
        let at = Knobs { velocity: kv, ..r };
        let suffix = if kv != r.velocity {
            format!("-at-v0-{}", tag(kv))
        } else {
            String::new()
        };
        for &s in &self.safeties {
            push(
                format!("safety-{}{suffix}", tag(s)),
                "time step",
                Knobs { safety: s, ..at },
            );
        }
        if self.paper_rule {
            push(
                format!("paper-eq9{suffix}"),
                "time step",
                // Safety 1: Eq. (9) itself sets the step, capped at the critical step.
                Knobs {
                    rule: StepRule::Paper,
                    safety: 1.0,
                    ..at
                },
            );
        }
        if self.other_integration {
            let other = match r.integration {
                Integration::Nodal => Integration::Gauss,
                Integration::Gauss => Integration::Nodal,
            };
            let name = format!(
                "{}{suffix}",
                if other == Integration::Gauss {
                    "gauss"
                } else {
                    "nodal"
                }
            );
            push(
                name,
                "integration",
                Knobs {
                    integration: other,
                    ..at
                },
            );
        }
        for &c in &self.cases {
            push(format!("case-{c}{suffix}"), "mesh", Knobs { case: c, ..at });
        }
        let adaptive_at = if self.adaptive_velocities.is_empty() {
            vec![kv]
        } else {
            self.adaptive_velocities.clone()
        };
        // Like the v0 sweep: at the reference step and each velocity safety;
        // a fast velocity no faster than v0 is no adaptive loading.
        for &safety in &safeties {
            for &v in &adaptive_at {
                for &fast in self.fast_velocities.iter().filter(|f| f.abs() > v.abs()) {
                    push(
                        at_safety(format!("v0-{}-fast-{}", tag(v), tag(fast)), safety),
                        "adaptive loading",
                        Knobs {
                            velocity: v,
                            fast_velocity: fast,
                            safety,
                            ..r
                        },
                    );
                }
            }
        }
        let other = match r.precision {
            Precision::F64 => Precision::F32,
            Precision::F32 => Precision::F64,
        };
        for &safety in &safeties {
            for &v in &self.precision_velocities {
                push(
                    at_safety(format!("v0-{}-{}", tag(v), other.name()), safety),
                    "precision",
                    Knobs {
                        velocity: v,
                        precision: other,
                        safety,
                        ..r
                    },
                );
            }
        }
        for &m in &self.mass_scalings {
            push(
                format!("mass-{}{suffix}", tag(m)),
                "mass scaling",
                Knobs {
                    mass_scaling: m,
                    ..at
                },
            );
        }
        out
    }

    fn scene(&self, k: &Knobs, seed: u64) -> Scene {
        let mut s = self.ensemble.base.clone();
        s.seed = seed;
        s.loading.velocity = k.velocity;
        s.loading.ramp_time = if k.ramp {
            self.ramp_fraction * s.onset_strain() * s.specimen.lz / k.velocity.abs()
        } else {
            0.0
        };
        s.time.rule = k.rule;
        s.time.safety = k.safety;
        s.mesh.case = k.case;
        s.mesh.h = None;
        s.mesh.file = None;
        s.cohesive.integration = k.integration;
        s.loading.fast_velocity = k.fast_velocity;
        s.time.mass_scaling = k.mass_scaling;
        s.precision = k.precision;
        s
    }

    /// One run per setting and seed.
    pub fn specs(&self, dir: &Path) -> Result<Vec<RunSpec>, Error> {
        if self.ensemble.realizations == 0 {
            return Err(Error::InvalidValue {
                field: "--realizations".into(),
                reason: "needs at least one".into(),
            });
        }
        if !(self.ramp_fraction > 0.0 && self.ramp_fraction.is_finite()) {
            return Err(Error::InvalidValue {
                field: "--ramp-fraction".into(),
                reason: "must be finite and positive".into(),
            });
        }
        let mut specs = Vec::new();
        for setting in self.settings() {
            for seed in self.ensemble.seeds() {
                let id = format!("{}-s{seed}", setting.name);
                let mut scene = self.scene(&setting.knobs, seed);
                scene.output.dir = dir.join("runs").join(&id);
                specs.push(RunSpec {
                    id,
                    group: setting.name.clone(),
                    series: setting.knob.clone(),
                    seed,
                    scene,
                    write: false,
                    keep_fragments: false,
                });
            }
        }
        Ok(specs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_reference_first_no_duplicates_works() {
        let p = ParetoStudy {
            ensemble: Ensemble {
                base: Scene::default(),
                realizations: 1,
                first_seed: 1,
            },
            reference_velocity: 1.0,
            reference_safety: 0.5,
            velocities: vec![1.0, 10.0],
            ramps: true,
            ramp_fraction: 0.1,
            velocity_safeties: vec![0.5, 0.9],
            safeties: vec![0.5, 0.9],
            paper_rule: true,
            other_integration: true,
            cases: vec![1, 2],
            knob_velocity: None,
            fast_velocities: vec![1.0, 100.0],
            adaptive_velocities: vec![],
            mass_scalings: vec![4.0],
            precision_velocities: vec![10.0],
        };
        let s = p.settings();
        assert_eq!(s[0].name, "reference");
        for (i, a) in s.iter().enumerate() {
            assert!(
                s[i + 1..].iter().all(|b| b.knobs != a.knobs && b.name != a.name),
                "{}",
                a.name
            );
        }
        // v0 {1, 10} x ramp {no, yes} x safety {0.5, 0.9} minus the reference, then
        // safety 0.9 at v0 = 1 is a duplicate, paper rule, gauss, case 2,
        // adaptive loading at v0 = 1 (v_fast = 1 is none) x safety {0.5, 0.9},
        // f32 at v0 = 10 x safety {0.5, 0.9}, mass scaling.
        assert_eq!(s.len(), 8 + 3 + 2 + 2 + 1);
        assert_eq!(s[11].name, "v0-1-fast-100");
        assert_eq!(s[12].name, "v0-1-fast-100-safety-0.9");
        assert_eq!(s[13].name, "v0-10-f32");
        assert_eq!(s[14].name, "v0-10-f32-safety-0.9");
        assert_eq!(s[15].name, "mass-4");
    }
}
