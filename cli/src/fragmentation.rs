//! The field's rate laws of dynamic fragmentation and strength, computed
//! from Table 1 (docs/theory.md#fragmentation-and-rate-laws): the
//! fragment sizes of Grady (1988), Glenn & Chudnovsky (1986) and Zhou,
//! Molinari & Ramesh (2006), and the strength scaling of Kimberley,
//! Ramesh & Daphalapurkar (2013).
//!
//! All are one-dimensional theories of a bar under a uniform strain rate
//! eps_dot: `c` is the bar wave speed sqrt(E / rho).

use crate::scene::Scene;

/// The material constants the laws take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Brittle {
    /// Young's modulus E (MPa).
    pub youngs: f64,
    /// Poisson's ratio nu.
    pub poisson: f64,
    /// Density rho (tonne/mm^3).
    pub density: f64,
    /// Cohesive strength sigma_c (MPa).
    pub strength: f64,
    /// Fracture energy Gc (N/mm).
    pub toughness: f64,
}

impl Brittle {
    /// The scene's material with its mode I cohesive strength and
    /// toughness (Table 1: sigma_0, G1c).
    pub fn of(scene: &Scene) -> Self {
        Brittle {
            youngs: scene.material.youngs_modulus,
            poisson: scene.material.poisson_ratio,
            density: scene.material.density,
            strength: scene.cohesive.normal_strength,
            toughness: scene.cohesive.normal_toughness,
        }
    }

    /// Bar wave speed c = sqrt(E / rho) (mm/s).
    pub fn bar_speed(&self) -> f64 {
        (self.youngs / self.density).sqrt()
    }

    /// K_IC = sqrt(E' Gc), E' = E / (1 - nu^2) (plane strain) (MPa sqrt(mm)).
    pub fn fracture_toughness(&self) -> f64 {
        (self.youngs / (1.0 - self.poisson * self.poisson) * self.toughness).sqrt()
    }

    /// The cohesive length L0 = E Gc / sigma_c^2 (mm) of Zhou et al.
    pub fn cohesive_length(&self) -> f64 {
        self.youngs * self.toughness / (self.strength * self.strength)
    }

    /// The characteristic strain rate eps0 = c sigma_c^3 / (E^2 Gc) (1/s)
    /// of Zhou et al.
    pub fn characteristic_rate(&self) -> f64 {
        self.bar_speed() * self.strength.powi(3) / (self.youngs * self.youngs * self.toughness)
    }

    /// Grady (1988): s = (sqrt(24) K_IC / (rho c eps_dot))^(2/3) (mm), the
    /// fragment size at which the kinetic energy of a fragment's motion
    /// about its centre pays for its fracture surface.
    pub fn grady(&self, rate: f64) -> f64 {
        (24f64.sqrt() * self.fracture_toughness() / (self.density * self.bar_speed() * rate)).powf(2.0 / 3.0)
    }

    /// Glenn & Chudnovsky (1986): Grady's balance with the strain energy
    /// at failure added, per unit area `Gc = rho eps_dot^2 s^3 / 24 +
    /// sigma_c^2 s / (2 E)`, whose positive root is
    /// `s = (4 sigma_c / (rho c eps_dot)) sinh(phi / 3)`, `phi =
    /// asinh((3 q / (2 p)) sqrt(3 / p))`, `p = 12 sigma_c^2 / (rho E
    /// eps_dot^2)`, `q = 24 Gc / (rho eps_dot^2)` (mm). It tends to 2 L0 at
    /// low rates and to Grady's size (with E for E') at high ones.
    pub fn glenn_chudnovsky(&self, rate: f64) -> f64 {
        let (rho, e, s) = (self.density, self.youngs, self.strength);
        let p = 12.0 * s * s / (rho * e * rate * rate);
        let q = 24.0 * self.toughness / (rho * rate * rate);
        let phi = (1.5 * q / p * (3.0 / p).sqrt()).asinh();
        4.0 * s / (rho * self.bar_speed() * rate) * (phi / 3.0).sinh()
    }

    /// Zhou, Molinari & Ramesh (2006): s = L0 4.5 / (1 + 4.5 (eps_dot /
    /// eps0)^(2/3)) (mm), their fit of cohesive-element simulations of a
    /// bar with random strengths.
    pub fn zhou_molinari_ramesh(&self, rate: f64) -> f64 {
        let x = (rate / self.characteristic_rate()).powf(2.0 / 3.0);
        self.cohesive_length() * 4.5 / (1.0 + 4.5 * x)
    }
}

/// Kimberley, Ramesh & Daphalapurkar (2013): the dynamic strength over the
/// quasi-static one, `sigma / sigma_0 = 1 + (eps_dot / eps_dot_0)^(2/3)`.
pub fn kimberley(rate: f64, reference_rate: f64) -> f64 {
    1.0 + (rate / reference_rate).powf(2.0 / 3.0)
}

/// The reference rate eps_dot_0 of [`kimberley`] that fits dynamic
/// increase factors `(rate, dif)` best, by least squares of
/// `ln(dif - 1) = (2/3) (ln rate - ln eps_dot_0)` over the points with
/// `dif > 1 + floor` (the others carry no rate effect to fit); `None`
/// if no point qualifies.
pub fn fit_kimberley(points: &[(f64, f64)], floor: f64) -> Option<f64> {
    let logs: Vec<f64> = points
        .iter()
        .filter(|(r, d)| *r > 0.0 && *d > 1.0 + floor)
        .map(|(r, d)| r.ln() - 1.5 * (d - 1.0).ln())
        .collect();
    (!logs.is_empty()).then(|| (logs.iter().sum::<f64>() / logs.len() as f64).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn alumina() -> Brittle {
        Brittle::of(&Scene::default())
    }

    #[test]
    fn table_1_constants_work() {
        let m = alumina();
        // c = sqrt(335000 / 3.8e-9) mm/s; K_IC = sqrt(353 711 x 0.04).
        assert!((m.bar_speed() / 9.3892e6 - 1.0).abs() < 1e-4);
        assert!((m.fracture_toughness() / 118.95 - 1.0).abs() < 1e-3);
        assert!((m.cohesive_length() / 0.069215 - 1.0).abs() < 1e-4);
        assert!((m.characteristic_rate() / 1.7818e5 - 1.0).abs() < 1e-3);
    }

    #[test]
    fn glenn_chudnovsky_solves_its_balance_and_has_its_limits() {
        let m = alumina();
        for rate in [1e-2, 1.0, 1e2, 1e4, 1e6, 1e8] {
            let s = m.glenn_chudnovsky(rate);
            let kinetic = m.density * rate * rate * s.powi(3) / 24.0;
            let strain = m.strength * m.strength * s / (2.0 * m.youngs);
            assert!(
                ((kinetic + strain) / m.toughness - 1.0).abs() < 1e-9,
                "rate {rate}: s {s}"
            );
        }
        assert!((m.glenn_chudnovsky(1e-3) / (2.0 * m.cohesive_length()) - 1.0).abs() < 1e-6);
        // Grady's with E' for E: the ratio (E / E')^(1/3).
        let ratio = m.glenn_chudnovsky(1e16) / m.grady(1e16);
        assert!(
            (ratio - (1.0 - m.poisson * m.poisson).powf(1.0 / 3.0)).abs() < 1e-4,
            "{ratio}"
        );
    }

    #[test]
    fn zhou_and_grady_fall_with_rate() {
        let m = alumina();
        assert!((m.zhou_molinari_ramesh(1e-6) / (4.5 * m.cohesive_length()) - 1.0).abs() < 1e-6);
        // Grady falls as rate^(-2/3).
        assert!((m.grady(1e3) / m.grady(8e3) - 4.0).abs() < 1e-9);
        assert!(m.zhou_molinari_ramesh(1e5) < m.zhou_molinari_ramesh(1e4));
    }

    #[test]
    fn kimberley_fit_recovers_its_rate() {
        let points: Vec<(f64, f64)> = [1.0, 1e2, 1e4, 1e6]
            .iter()
            .map(|r| (*r, kimberley(*r, 3e4)))
            .collect();
        let fit = fit_kimberley(&points, 0.02).unwrap();
        assert!((fit / 3e4 - 1.0).abs() < 1e-9, "{fit}");
        assert_eq!(fit_kimberley(&[(1.0, 1.0)], 0.02), None);
    }
}
