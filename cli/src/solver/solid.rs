//! Linear elastic, small-strain, constant-strain tetrahedra with lumped
//! mass: the finite-element half of HFDEM.
//!
//! Each tet stores its shape-function gradients and volume, computed once
//! from the reference configuration (in f64), so the explicit loop only
//! multiplies. The loop's arithmetic is generic over the scalar
//! [`Real`] (f64, or f32 with `precision = "f32"`).

use hfdem_kernel::Real;

use crate::mesh::{cross, dot};
use crate::solver::lanes::Arith;

use crate::Error;

/// Isotropic linear elastic material (Table 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastic {
    /// Young's modulus E (MPa).
    pub youngs: f64,
    /// Poisson's ratio nu.
    pub poisson: f64,
    /// Density rho (tonne/mm^3).
    pub density: f64,
}

impl Elastic {
    /// Table 1: E = 335 GPa, nu = 0.23, rho = 3.8 g/cm^3.
    pub const ALUMINA: Self = Elastic {
        youngs: 335_000.0,
        poisson: 0.23,
        density: 3.8e-9,
    };

    /// Lamé constants (lambda, mu) in MPa.
    pub fn lame(&self) -> (f64, f64) {
        let (e, nu) = (self.youngs, self.poisson);
        (e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)))
    }

    /// Dilatational wave speed `c = sqrt(E(1-nu)/((1+nu)(1-2nu) rho))` (mm/s),
    /// the `c` of Eq. (9).
    pub fn wave_speed(&self) -> f64 {
        let (lambda, mu) = self.lame();
        ((lambda + 2.0 * mu) / self.density).sqrt()
    }
}

/// Precomputed geometry of one tet: `grad[a]` = gradient of shape function
/// `a` (1/mm) and the volume (mm^3), in the scalar type `T` of the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TetGeometry<T = f64> {
    /// Shape-function gradients.
    pub grad: [[T; 3]; 4],
    /// Volume.
    pub volume: T,
}

impl<T: Real> TetGeometry<T> {
    /// The same geometry in another scalar type (rounding to nearest).
    pub fn cast<U: Real>(&self) -> TetGeometry<U> {
        TetGeometry {
            grad: self.grad.map(|g| g.map(|v| U::from_f64(v.to_f64()))),
            volume: U::from_f64(self.volume.to_f64()),
        }
    }
}

impl TetGeometry<f64> {
    /// Gradients and volume of the tet with corners `x` (positively
    /// oriented). Fails on a flat or inverted tet, naming it.
    pub fn new(index: usize, x: [[f64; 3]; 4]) -> Result<Self, Error> {
        let d = |k: usize| [x[k][0] - x[0][0], x[k][1] - x[0][1], x[k][2] - x[0][2]];
        let (a, b, c) = (d(1), d(2), d(3));
        // Rows of J^{-1} for J = [a b c] (columns): (b x c, c x a, a x b)/det.
        let bc = cross(b, c);
        let ca = cross(c, a);
        let ab = cross(a, b);
        let det = dot(a, bc);
        let scale = dot(a, a).max(dot(b, b)).max(dot(c, c)).powf(1.5);
        if !(det > 1e-12 * scale) {
            return Err(Error::Mesh {
                element: format!("tet {index}"),
                reason: format!("inverted or flat (6 V = {det:.3e} mm^3)"),
            });
        }
        let g1 = bc.map(|v| v / det);
        let g2 = ca.map(|v| v / det);
        let g3 = ab.map(|v| v / det);
        let g0 = [0, 1, 2].map(|i| -(g1[i] + g2[i] + g3[i]));
        Ok(TetGeometry {
            grad: [g0, g1, g2, g3],
            volume: det / 6.0,
        })
    }

    /// Smallest altitude (mm): the element size `l_e` of Eq. (9).
    pub fn min_altitude(&self) -> f64 {
        // Altitude over face opposite node a is 1/|grad N_a|.
        self.grad
            .iter()
            .map(|g| 1.0 / dot(*g, *g).sqrt())
            .fold(f64::INFINITY, f64::min)
    }
}

/// Small-strain tensor (Voigt order xx, yy, zz, yz, xz, xy; engineering
/// shears halved, i.e. tensor components) of a tet from its corner
/// displacements (one tet, or four in [`crate::solver::lanes::Lanes`]).
#[inline(always)]
pub fn strain<T: Arith>(geo: &TetGeometry<T>, u: &[[T; 3]; 4]) -> [T; 6] {
    // Displacement gradient h_ij = sum_a u_a,i g_a,j, written out.
    let g = &geo.grad;
    let h =
        |i: usize, j: usize| u[0][i] * g[0][j] + u[1][i] * g[1][j] + u[2][i] * g[2][j] + u[3][i] * g[3][j];
    [
        h(0, 0),
        h(1, 1),
        h(2, 2),
        T::HALF * (h(1, 2) + h(2, 1)),
        T::HALF * (h(0, 2) + h(2, 0)),
        T::HALF * (h(0, 1) + h(1, 0)),
    ]
}

/// Hooke's law: stress (MPa) from strain, same Voigt order.
#[inline(always)]
pub fn stress<T: Arith>(lambda: T, mu: T, e: &[T; 6]) -> [T; 6] {
    let tr = lambda * (e[0] + e[1] + e[2]);
    let m2 = mu + mu;
    [
        tr + m2 * e[0],
        tr + m2 * e[1],
        tr + m2 * e[2],
        m2 * e[3],
        m2 * e[4],
        m2 * e[5],
    ]
}

/// Internal (resisting) nodal forces `f_a = V sigma grad N_a` (N) and the
/// strain energy `V sigma:eps / 2` (N mm) of a tet, in the scalar type of
/// its geometry ([`Arith`]: a scalar, or four tets side by side in
/// [`crate::solver::lanes::Lanes`]).
#[inline(always)]
pub fn internal_force<T: Arith>(geo: &TetGeometry<T>, lambda: T, mu: T, u: &[[T; 3]; 4]) -> ([[T; 3]; 4], T) {
    let e = strain(geo, u);
    let s = stress(lambda, mu, &e);
    let v = geo.volume;
    let mut f = [[T::ZERO; 3]; 4];
    for (fa, g) in f.iter_mut().zip(&geo.grad) {
        fa[0] = v * (s[0] * g[0] + s[5] * g[1] + s[4] * g[2]);
        fa[1] = v * (s[5] * g[0] + s[1] * g[1] + s[3] * g[2]);
        fa[2] = v * (s[4] * g[0] + s[3] * g[1] + s[2] * g[2]);
    }
    let shear = s[3] * e[3] + s[4] * e[4] + s[5] * e[5];
    let energy = T::HALF * v * (s[0] * e[0] + s[1] * e[1] + s[2] * e[2] + (shear + shear));
    (f, energy)
}

/// Sum over rows of the absolute entries of the tet's 12x12 stiffness
/// `V B^T D B`, per corner and component: the tet's share of a Gershgorin
/// bound on the largest eigenvalue of `M^-1 K`.
pub fn stiffness_row_sums(geo: &TetGeometry, lambda: f64, mu: f64) -> [[f64; 3]; 4] {
    let mut rows = [[0.0; 3]; 4];
    for (a, row) in rows.iter_mut().enumerate() {
        for (i, r) in row.iter_mut().enumerate() {
            // Column (b, j) of row (a, i): V (lambda g_a,i g_b,j + mu g_a,j g_b,i + mu delta_ij g_a.g_b).
            let ga = geo.grad[a];
            for gb in &geo.grad {
                for j in 0..3 {
                    let delta = if i == j { dot(ga, *gb) } else { 0.0 };
                    let k = geo.volume * (lambda * ga[i] * gb[j] + mu * ga[j] * gb[i] + mu * delta);
                    *r += k.abs();
                }
            }
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNIT: [[f64; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

    #[test]
    fn geometry_works() {
        let g = TetGeometry::new(0, UNIT).unwrap();
        assert!((g.volume - 1.0 / 6.0).abs() < 1e-15);
        assert_eq!(g.grad[1], [1.0, 0.0, 0.0]);
        // Gradients sum to zero; the smallest altitude of the unit tet is 1/sqrt(3).
        let s = [0, 1, 2].map(|i| g.grad.iter().map(|v| v[i]).sum::<f64>());
        assert!(s.iter().all(|v| v.abs() < 1e-15));
        assert!((g.min_altitude() - 1.0 / 3f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn flat_tet_fails() {
        let mut x = UNIT;
        x[3] = [0.3, 0.3, 0.0];
        assert!(TetGeometry::new(7, x).unwrap_err().to_string().contains("tet 7"));
    }

    #[test]
    fn uniform_strain_force_and_energy_works() {
        let g = TetGeometry::new(0, UNIT).unwrap();
        let (lambda, mu) = Elastic::ALUMINA.lame();
        let eps = 1e-3;
        let u = UNIT.map(|x| [0.0, 0.0, eps * x[2]]);
        let (f, w) = internal_force(&g, lambda, mu, &u);
        // Energy of uniaxial strain: (lambda + 2 mu) eps^2 V / 2.
        assert!((w - 0.5 * (lambda + 2.0 * mu) * eps * eps / 6.0).abs() < 1e-9 * w);
        // Forces balance, and a rigid translation gives none.
        for i in 0..3 {
            assert!(f.iter().map(|v| v[i]).sum::<f64>().abs() < 1e-9);
        }
        let (f0, w0) = internal_force(&g, lambda, mu, &[[1.0, 2.0, 3.0]; 4]);
        assert!(w0.abs() < 1e-12 && f0.iter().flatten().all(|v| v.abs() < 1e-6));
    }

    #[test]
    fn lanes_are_the_scalar_reference_bitwise_works() {
        use crate::solver::lanes::{LANES, Lanes};
        // Four different tets and displacements, side by side in lanes.
        let tet = |l: usize| {
            let s = 1.0 + 0.37 * l as f64;
            let mut x = UNIT.map(|p| p.map(|c| c * s));
            x[3][0] += 0.11 * l as f64;
            TetGeometry::new(l, x).unwrap()
        };
        let disp = |l: usize| {
            [0, 1, 2, 3].map(|a| [0, 1, 2].map(|i| (((7 * l + 3 * a + i) as f64) * 0.618).fract() * 1e-3))
        };
        let (lambda, mu) = Elastic::ALUMINA.lame();
        let mut geo = TetGeometry {
            grad: [[Lanes([0.0; LANES]); 3]; 4],
            volume: Lanes([0.0; LANES]),
        };
        let mut u = [[Lanes([0.0; LANES]); 3]; 4];
        for l in 0..LANES {
            let (g, d) = (tet(l), disp(l));
            for ((ga, ua), (gs, ds)) in geo.grad.iter_mut().zip(&mut u).zip(g.grad.iter().zip(&d)) {
                for i in 0..3 {
                    ga[i].0[l] = gs[i];
                    ua[i].0[l] = ds[i];
                }
            }
            geo.volume.0[l] = g.volume;
        }
        let (fl, el) = internal_force(&geo, Lanes::splat(lambda), Lanes::splat(mu), &u);
        for l in 0..LANES {
            let (f, e) = internal_force(&tet(l), lambda, mu, &disp(l));
            assert_eq!(e.to_bits(), el.0[l].to_bits(), "lane {l}");
            for (fa, fla) in f.iter().zip(&fl) {
                for (x, y) in fa.iter().zip(fla) {
                    assert_eq!(x.to_bits(), y.0[l].to_bits(), "lane {l}");
                }
            }
        }
    }
}
