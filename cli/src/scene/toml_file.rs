//! Scenes as TOML: parsing (unknown fields are errors naming the field and
//! line) and reading a scene file, each followed by the value checks.

use std::path::Path;

use super::Scene;
use crate::Error;

impl Scene {
    /// Parses a TOML scene; unknown fields are errors naming the field and line.
    pub fn from_toml(text: &str, path: &Path) -> Result<Self, Error> {
        let scene: Scene = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1)
                .unwrap_or(0);
            Error::SceneFile {
                path: path.to_path_buf(),
                line,
                reason: e.message().to_string(),
            }
        })?;
        scene.validate()?;
        Ok(scene)
    }

    /// Reads a TOML scene file.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_toml(&text, path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::precision::Precision;

    #[test]
    fn default_scene_round_trips_works() {
        let s = Scene::default();
        s.validate().unwrap();
        let text = toml::to_string(&s).unwrap();
        assert_eq!(Scene::from_toml(&text, Path::new("x.toml")).unwrap(), s);
    }

    #[test]
    fn strength_model_round_trips_works() {
        let default = toml::to_string(&Scene::default()).unwrap();
        assert!(
            !default.contains("strength_model") && !default.contains("flaws"),
            "{default}"
        );
        let text = "strength_model = \"flaws\"\n[flaws]\nintrinsic_ratio = 1.5\n";
        let s = Scene::from_toml(text, Path::new("f.toml")).unwrap();
        assert_eq!(s.strength_model, crate::scene::StrengthModel::Flaws);
        let back = toml::to_string(&s).unwrap();
        assert!(
            back.contains("strength_model = \"flaws\"") && back.contains("[flaws]"),
            "{back}"
        );
        assert_eq!(Scene::from_toml(&back, Path::new("f.toml")).unwrap(), s);
    }

    #[test]
    fn scaled_penalty_round_trips_works() {
        let default = toml::to_string(&Scene::default()).unwrap();
        assert!(!default.contains("penalty"), "{default}");
        let text = "[cohesive]\npenalty = \"scaled\"\npenalty_alpha = 80.0\n";
        let s = Scene::from_toml(text, Path::new("p.toml")).unwrap();
        assert_eq!(s.cohesive.penalty, crate::scene::PenaltyModel::Scaled);
        assert_eq!(s.cohesive.penalty_alpha, 80.0);
        let back = toml::to_string(&s).unwrap();
        assert!(
            back.contains("penalty = \"scaled\"") && back.contains("penalty_alpha = 80.0"),
            "{back}"
        );
        assert_eq!(Scene::from_toml(&back, Path::new("p.toml")).unwrap(), s);
        let e = Scene::from_toml("[cohesive]\npenalty = \"size\"\n", Path::new("p.toml")).unwrap_err();
        assert!(e.to_string().contains("p.toml"), "{e}");
    }

    #[test]
    fn shear_friction_round_trips_works() {
        let default = toml::to_string(&Scene::default()).unwrap();
        assert!(!default.contains("shear_friction"), "{default}");
        let s = Scene::from_toml("[cohesive]\nshear_friction = 0.75\n", Path::new("f.toml")).unwrap();
        assert_eq!(s.cohesive.law().unwrap().shear_friction(), 0.75);
        let back = toml::to_string(&s).unwrap();
        assert!(back.contains("shear_friction = 0.75"), "{back}");
        assert_eq!(Scene::from_toml(&back, Path::new("f.toml")).unwrap(), s);
    }

    #[test]
    fn precision_round_trips_works() {
        let s = Scene::from_toml("precision = \"f32\"\n", Path::new("p.toml")).unwrap();
        assert_eq!(s.precision, Precision::F32);
        let text = toml::to_string(&s).unwrap();
        assert!(text.contains("precision = \"f32\""), "{text}");
        assert_eq!(Scene::from_toml(&text, Path::new("p.toml")).unwrap(), s);
        assert_eq!(Scene::default().precision, Precision::F64);
        let e = Scene::from_toml("precision = \"f16\"\n", Path::new("p.toml")).unwrap_err();
        assert!(e.to_string().contains("p.toml:1"), "{e}");
    }

    #[test]
    fn unknown_field_fails_with_line() {
        let e = Scene::from_toml("seed = 2\n[material]\nyoungs = 3\n", Path::new("s.toml")).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("s.toml:3") && msg.contains("youngs"), "{msg}");
    }

    #[test]
    fn impossible_values_fail_naming_field() {
        let cases = [
            ("[material]\npoisson_ratio = 0.5\n", "material.poisson_ratio"),
            ("[material]\nyoungs_modulus = -1.0\n", "material.youngs_modulus"),
            ("[mesh]\nh = 3.0\n", "mesh.h"),
            ("[loading]\nvelocity = nan\n", "loading.velocity"),
            ("[loading]\nvelocity = 1e30\n", "loading.velocity"),
            ("[material]\ndensity = 1e-300\n", "material.density"),
            ("[material]\nyoungs_modulus = 1e300\n", "material.youngs_modulus"),
            ("[specimen]\nlx = 1e-12\n", "specimen.lx"),
            ("[cohesive]\nnormal_stiffness = 1e300\n", "cohesive"),
            ("[mesh]\nh = 1e-5\n", "mesh.h"),
            ("[loading]\nvelocity = -1e6\n", "loading.velocity"),
            ("[time]\nsafety = 1.5\n", "time.safety"),
            ("[time]\nmass_scaling = 0.0\n", "time.mass_scaling"),
            ("[loading]\nfast_velocity = -5.0\n", "loading.fast_velocity"),
            ("[cohesive]\nnormal_strength = 5000.0\n", "cohesive"),
            ("[cohesive]\nshear_toughness = 0.0\n", "cohesive.shear_toughness"),
            (
                "[cohesive]\nmixed_mode = \"benzeggagh_kenane\"\nexponent = 0.0\n",
                "cohesive.exponent",
            ),
            ("[cohesive]\nshear_friction = -0.5\n", "cohesive.shear_friction"),
            ("[cohesive]\nshear_friction = nan\n", "cohesive.shear_friction"),
            (
                "[cohesive]\nshear_friction = 0.5\ninsertion = \"extrinsic\"\n",
                "cohesive.shear_friction",
            ),
        ];
        for (text, field) in cases {
            let msg = Scene::from_toml(text, Path::new("s.toml"))
                .unwrap_err()
                .to_string();
            assert!(msg.contains(field), "{text}: {msg}");
        }
    }
}
