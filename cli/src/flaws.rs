//! The flaw model of facet strengths (docs/theory.md#flaw-model): the
//! flaws live in the specimen, not in the mesh.
//!
//! Penny-shaped cracks are drawn from a seeded Poisson process in the
//! specimen box (`process`): centre uniform in the box, unit normal uniform
//! on the sphere, Pareto radii `P(radius >= a) = (a_min/a)^(m/2)`, density
//! `lambda = (2m+1)/V0 (sigma_i/sigma_0)^m`. A flaw of radius `a` opens
//! when the stress normal to its plane reaches its Griffith strength
//! `sigma_c(a) = sqrt(pi) K_IC / (2 sqrt(a))`, `K_IC = sqrt(E' G1c)`,
//! `E' = E/(1 - nu^2)`; so under uniaxial tension `sigma` along a unit
//! direction `d` it fails when `sigma (n.d)^2 >= sigma_c(a)`
//! ([`Flaw::failure_stress`]). With these laws the specimen obeys Weibull
//! volume scaling with modulus m and scale `sigma_0` at volume `V0`,
//! truncated at the intrinsic strength `sigma_i` of flawless material.
//!
//! Each flaw weakens the facets it touches (`facets`): a facet's normal
//! strength is the failure stress of its flaws under tension along the
//! facet's normal, capped at `sigma_i`; the other facets get `sigma_i`.
//! The flaws depend on `(seed, box)` only, so one seed is one physical
//! specimen on every mesh.

mod facets;
mod process;

pub use facets::{Contact, FlawStrengths, Touch, facet_strengths};
pub use process::generate;

use crate::Error;

/// The parameters of the flaw model, named (docs/theory.md#flaw-model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlawParams {
    /// Weibull modulus m of the specimen (the scene's `weibull.modulus`).
    pub modulus: f64,
    /// sigma_0 (MPa): the specimen's Weibull scale at volume `ref_volume`
    /// (the scene's `weibull.scale`).
    pub scale: f64,
    /// V0 (mm^3), the reference volume of `scale`.
    pub ref_volume: f64,
    /// sigma_i (MPa): the strength of flawless facets, and the Griffith
    /// strength of the smallest flaw.
    pub intrinsic_strength: f64,
    /// K_IC = sqrt(E' G1c) (MPa mm^0.5).
    pub toughness: f64,
}

/// A penny-shaped crack in the specimen (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flaw {
    /// Centre (mm), in the specimen box `[0,lx] x [0,ly] x [0,lz]`.
    pub centre: [f64; 3],
    /// Unit normal of its plane.
    pub normal: [f64; 3],
    /// Radius a (mm), at least `a_min`.
    pub radius: f64,
}

fn invalid(field: &str, reason: String) -> Error {
    Error::InvalidValue {
        field: field.into(),
        reason,
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl FlawParams {
    /// The plane-strain toughness `K_IC = sqrt(E G1c / (1 - nu^2))`
    /// (MPa mm^0.5) of a material of Young's modulus `youngs` (MPa),
    /// Poisson's ratio `poisson` and mode I toughness `g1c` (N/mm).
    pub fn toughness_of(youngs: f64, poisson: f64, g1c: f64) -> f64 {
        (youngs * g1c / (1.0 - poisson * poisson)).sqrt()
    }

    /// Checks the parameters, naming the scene field of the bad one.
    pub fn validated(self) -> Result<Self, Error> {
        let positive = |field: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(invalid(field, format!("{x} must be finite and positive")))
            }
        };
        positive("weibull.modulus", self.modulus)?;
        positive("weibull.scale", self.scale)?;
        positive("flaws.ref_volume", self.ref_volume)?;
        positive("flaws.intrinsic_ratio", self.intrinsic_strength)?;
        positive("cohesive.normal_toughness", self.toughness)?;
        let lambda = self.density();
        if !(lambda.is_finite() && self.min_radius().is_finite() && self.min_radius() > 0.0) {
            return Err(invalid(
                "flaws.intrinsic_ratio",
                format!("gives a flaw density {lambda} /mm^3 that is not finite"),
            ));
        }
        Ok(self)
    }

    /// Griffith strength of a penny crack of radius `a` (mm) under stress
    /// normal to its plane: `sigma_c(a) = sqrt(pi) K_IC / (2 sqrt(a))`
    /// (MPa), from `K_I = 2 sigma sqrt(a/pi)`.
    pub fn griffith_strength(&self, a: f64) -> f64 {
        core::f64::consts::PI.sqrt() * self.toughness / (2.0 * a.sqrt())
    }

    /// `a_min = pi K_IC^2 / (4 sigma_i^2)` (mm): the radius whose Griffith
    /// strength is the intrinsic strength.
    pub fn min_radius(&self) -> f64 {
        core::f64::consts::PI * self.toughness * self.toughness
            / (4.0 * self.intrinsic_strength * self.intrinsic_strength)
    }

    /// Flaws per mm^3: `lambda = (2m+1)/V0 (sigma_i/sigma_0)^m`.
    pub fn density(&self) -> f64 {
        (2.0 * self.modulus + 1.0) / self.ref_volume
            * (self.intrinsic_strength / self.scale).powf(self.modulus)
    }

    /// Expected number of flaws in a box of sides `size` (mm): `lambda V`.
    pub fn expected_count(&self, size: [f64; 3]) -> f64 {
        self.density() * size[0] * size[1] * size[2]
    }

    /// The specimen's strength CDF it was derived for, under uniform
    /// uniaxial tension `sigma` (MPa) of a volume `volume` (mm^3):
    /// `1 - exp(-(V/V0)(sigma/sigma_0)^m)` below `sigma_i`, 1 from `sigma_i` on.
    pub fn specimen_cdf(&self, volume: f64, sigma: f64) -> f64 {
        if sigma >= self.intrinsic_strength {
            1.0
        } else if sigma <= 0.0 {
            0.0
        } else {
            -(-(volume / self.ref_volume) * (sigma / self.scale).powf(self.modulus)).exp_m1()
        }
    }
}

impl Flaw {
    /// The uniaxial tension (MPa) along the unit direction `d` at which
    /// this flaw opens: the normal stress on its plane, `sigma (n.d)^2`,
    /// reaches `sigma_c(a)`; so `min(sigma_i, sigma_c(a) / (n.d)^2)`
    /// (flawless material breaks at `sigma_i` whatever the flaw).
    pub fn failure_stress(&self, params: &FlawParams, d: [f64; 3]) -> f64 {
        let c2 = dot(self.normal, d).powi(2);
        let s = params.griffith_strength(self.radius);
        if c2 * params.intrinsic_strength <= s {
            params.intrinsic_strength
        } else {
            s / c2
        }
    }
}

/// The strength (MPa) of a specimen holding `flaws` under uniform uniaxial
/// tension along `d`: its weakest flaw, or `sigma_i` if none is weaker.
pub fn specimen_strength(params: &FlawParams, flaws: &[Flaw], d: [f64; 3]) -> f64 {
    flaws
        .iter()
        .map(|f| f.failure_stress(params, d))
        .fold(params.intrinsic_strength, f64::min)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Table 1 with the flaw defaults (the modules' tests share it).
    pub(crate) fn paper() -> FlawParams {
        FlawParams {
            modulus: 11.0,
            scale: 440.0,
            ref_volume: 1.875,
            intrinsic_strength: 550.0,
            toughness: FlawParams::toughness_of(335000.0, 0.23, 0.04),
        }
    }

    #[test]
    fn min_radius_has_intrinsic_strength_works() {
        let p = paper();
        let s = p.griffith_strength(p.min_radius());
        assert!((s / p.intrinsic_strength - 1.0).abs() < 1e-12, "{s}");
        // K_IC of Table 1: about 119 MPa mm^0.5 = 3.76 MPa m^0.5.
        assert!((p.toughness - 118.9).abs() < 0.1, "{}", p.toughness);
        println!(
            "K_IC {:.2} MPa mm^0.5, a_min {:.4} mm, lambda {:.1} /mm^3, default specimen {:.1} flaws",
            p.toughness,
            p.min_radius(),
            p.density(),
            p.expected_count([1.5, 0.5, 2.5])
        );
    }

    #[test]
    fn failure_stress_follows_orientation_works() {
        let p = paper();
        let a = 2.0 * p.min_radius();
        let f = Flaw {
            centre: [0.0; 3],
            normal: [0.0, 0.0, 1.0],
            radius: a,
        };
        let sc = p.griffith_strength(a);
        assert_eq!(f.failure_stress(&p, [0.0, 0.0, 1.0]), sc);
        let c = 0.95f64;
        let d = [(1.0 - c * c).sqrt(), 0.0, c];
        assert!((f.failure_stress(&p, d) - sc / (c * c)).abs() < 1e-9);
        assert_eq!(f.failure_stress(&p, [1.0, 0.0, 0.0]), p.intrinsic_strength);
    }

    #[test]
    fn bad_params_fail_naming_field() {
        let mut p = paper();
        p.ref_volume = -1.0;
        assert!(
            p.validated()
                .unwrap_err()
                .to_string()
                .contains("flaws.ref_volume")
        );
        let mut p = paper();
        p.intrinsic_strength = f64::NAN;
        assert!(
            p.validated()
                .unwrap_err()
                .to_string()
                .contains("flaws.intrinsic_ratio")
        );
    }
}
