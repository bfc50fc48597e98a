//! The elastic stress of a Brazilian disk under two diametral line loads
//! (Hertz 1883, in the form of Hondros 1959) and the Weibull effective
//! volume it gives: what weakest-link scaling predicts for the ratio of
//! the disk's indirect tensile strength to a bar's direct tensile
//! strength (docs/theory.md#brazilian-disk).
//!
//! Coordinates as the disk mesher's: the loads act at the poles
//! `(x, z) = (0, +-R)` along z, the disk's face is the x-z plane (plane
//! stress, uniform through the thickness), stresses in units of the
//! nominal `s = 2 P / (pi D t)`.

use std::f64::consts::PI;

/// In-plane stress `(sigma_xx, sigma_zz, tau_xz)` over `s = 2 P / (pi D
/// t)` at `(x, z)` of a disk of radius `r` (tension positive):
/// `sigma_xx / s = D (1/D - x^2 (R - z) / r1^4 - x^2 (R + z) / r2^4)`,
/// `sigma_zz / s = D (1/D - (R - z)^3 / r1^4 - (R + z)^3 / r2^4)`,
/// `tau_xz / s = D (x (R - z)^2 / r1^4 - x (R + z)^2 / r2^4)`, with `r1`,
/// `r2` the distances to the two load points. `(1, -3, 0)` at the centre,
/// `sigma_xx = s` all along the loaded diameter `x = 0`.
pub fn stress(r: f64, x: f64, z: f64) -> [f64; 3] {
    let d = 2.0 * r;
    let (a, b) = (r - z, r + z);
    let r1 = (x * x + a * a).powi(2);
    let r2 = (x * x + b * b).powi(2);
    [
        d * (1.0 / d - x * x * a / r1 - x * x * b / r2),
        d * (1.0 / d - a * a * a / r1 - b * b * b / r2),
        d * (x * a * a / r1 - x * b * b / r2),
    ]
}

/// The largest principal stress of `[sxx, szz, txz]`.
pub fn max_principal([sxx, szz, txz]: [f64; 3]) -> f64 {
    let mean = 0.5 * (sxx + szz);
    let radius = (0.25 * (sxx - szz) * (sxx - szz) + txz * txz).sqrt();
    mean + radius
}

/// The disk's Weibull effective volume over its volume, `V_eff / V =
/// (1/A) integral of <sigma_1 / s>^m dA` (the largest principal stress,
/// tension only), by the midpoint rule on `rings` x `4 rings` polar
/// cells (the load points are integrable singularities of compression:
/// no tension there). A uniformly stressed bar at `s` has 1.
pub fn effective_volume_ratio(m: f64, rings: usize) -> f64 {
    let (r, sectors) = (1.0, 4 * rings);
    let (dr, dphi) = (r / rings as f64, 2.0 * PI / sectors as f64);
    let mut sum = 0.0;
    for i in 0..rings {
        let rho = (i as f64 + 0.5) * dr;
        let mut ring = 0.0;
        for j in 0..sectors {
            let phi = (j as f64 + 0.5) * dphi;
            let s1 = max_principal(stress(r, rho * phi.cos(), rho * phi.sin()));
            if s1 > 0.0 {
                ring += s1.powf(m);
            }
        }
        sum += ring * rho * dr * dphi;
    }
    sum / (PI * r * r)
}

/// Weakest-link (Weibull, modulus `m`) prediction of the disk's indirect
/// tensile strength over a bar's direct tensile strength, `(V_bar /
/// V_eff,disk)^(1/m)`, for a disk of volume `disk_volume` and a bar
/// stressed uniformly over `bar_volume` (mm^3).
pub fn strength_ratio(m: f64, disk_volume: f64, bar_volume: f64, rings: usize) -> f64 {
    (bar_volume / (effective_volume_ratio(m, rings) * disk_volume)).powf(1.0 / m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_and_loaded_diameter_work() {
        let [sxx, szz, txz] = stress(2.0, 0.0, 0.0);
        assert!((sxx - 1.0).abs() < 1e-15 && (szz + 3.0).abs() < 1e-14 && txz == 0.0);
        for z in [-1.9, -1.0, 0.3, 1.5] {
            let [sxx, _, txz] = stress(2.0, 0.0, z);
            assert!((sxx - 1.0).abs() < 1e-14 && txz == 0.0, "{z}: {sxx}");
        }
    }

    #[test]
    fn the_horizontal_diameter_carries_the_load_works() {
        // integral of sigma_zz dx over z = 0 is -P/t = -s pi D / 2.
        let (r, n) = (2.0, 200_000);
        let dx = 2.0 * r / n as f64;
        let total: f64 = (0..n)
            .map(|i| stress(r, -r + (i as f64 + 0.5) * dx, 0.0)[1] * dx)
            .sum();
        let expected = -PI * 2.0 * r / 2.0;
        assert!(
            (total - expected).abs() < 1e-6 * expected.abs(),
            "{total} against {expected}"
        );
    }

    #[test]
    fn the_rim_is_traction_free_away_from_the_loads_works() {
        let r = 2.0;
        for phi in [0.1f64, 0.7, 1.2, 2.5, 4.0] {
            let (c, s) = (phi.cos(), phi.sin());
            let [sxx, szz, txz] = stress(r, r * c, r * s);
            // Traction on the rim's normal (c, s).
            let (tx, tz) = (sxx * c + txz * s, txz * c + szz * s);
            assert!(tx.abs() < 1e-12 && tz.abs() < 1e-12, "{phi}: {tx} {tz}");
        }
    }

    #[test]
    fn effective_volume_converges_and_falls_with_m_works() {
        let coarse = effective_volume_ratio(11.0, 200);
        let fine = effective_volume_ratio(11.0, 400);
        assert!((coarse - fine).abs() < 1e-3 * fine, "{coarse} {fine}");
        let v: Vec<f64> = [9.0, 11.0, 13.0]
            .iter()
            .map(|m| effective_volume_ratio(*m, 400))
            .collect();
        assert!(v[0] > v[1] && v[1] > v[2] && v[2] > 0.0 && v[0] < 1.0, "{v:?}");
        // The default disk (D 4, t 2) against the paper's bar (1.5 x 0.5 x 2.5).
        let ratio = strength_ratio(11.0, PI * 4.0 * 2.0, 1.5 * 0.5 * 2.5, 400);
        assert!(ratio > 0.9 && ratio < 1.0, "{ratio}");
    }
}
