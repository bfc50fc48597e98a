//! The two facet rules, written once: where a facet's integration points
//! take their jumps from its three node pairs, and how their tractions go
//! back to the pairs (docs/theory.md#facet-integration-nodal-versus-gauss).

use crate::real::Real;

/// Integration rule over a cohesive facet (three points with weight
/// area/3 each in both rules).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Rule {
    /// Newton-Cotes: one point at each node pair (decouples the pairs).
    #[default]
    Nodal,
    /// 3-point Gauss rule inside the facet.
    Gauss,
}

/// Shape functions of the 3-point Gauss rule at its points: point `g` has
/// weight 2/3 at node pair `g` and 1/6 at the other two.
pub const GAUSS: [[f64; 3]; 3] = [
    [2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0],
    [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
    [1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0],
];

/// [`GAUSS`] in `T`.
#[inline(always)]
pub fn gauss<T: Real>() -> [[T; 3]; 3] {
    GAUSS.map(|r| r.map(T::from_f64))
}

impl Rule {
    /// The jumps at the three points from the jumps of the three node
    /// pairs: the pairs' own (nodal), or `d_g = sum_k N_k(g) d_k` (Gauss;
    /// `gauss` is [`gauss`]`::<T>()`, hoisted by the caller).
    #[inline(always)]
    pub fn points<T: Real>(self, gauss: &[[T; 3]; 3], pairs: [[T; 3]; 3]) -> [[T; 3]; 3] {
        match self {
            Rule::Nodal => pairs,
            Rule::Gauss => [0, 1, 2].map(|g| {
                let w = gauss[g];
                [0, 1, 2].map(|i| w[0] * pairs[0][i] + w[1] * pairs[1][i] + w[2] * pairs[2][i])
            }),
        }
    }

    /// The six node forces of point tractions `t` (global, per unit area)
    /// with point weight `w`: pair `k` takes `t_k` (nodal) or
    /// `sum_g N_k(g) t_g` (Gauss), `-w` of it on side A and `+w` on side B
    /// (internal, resisting forces: the traction pulls B back towards A).
    #[inline(always)]
    pub fn spread<T: Real>(self, gauss: &[[T; 3]; 3], w: T, t: &[[T; 3]; 3]) -> [[T; 3]; 6] {
        let mut f = [[T::ZERO; 3]; 6];
        for j in 0..3 {
            let tj = match self {
                Rule::Nodal => t[j],
                Rule::Gauss => {
                    [0, 1, 2].map(|i| gauss[0][j] * t[0][i] + gauss[1][j] * t[1][i] + gauss[2][j] * t[2][i])
                }
            };
            f[j] = tj.map(|v| -w * v);
            f[3 + j] = tj.map(|v| w * v);
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_rule_is_a_partition_of_unity_works() {
        for row in GAUSS {
            assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
        // A uniform jump is the same at every point; the spread forces of a
        // uniform traction sum to w t per side in both rules.
        let g = gauss::<f64>();
        for rule in [Rule::Nodal, Rule::Gauss] {
            let d = rule.points(&g, [[1.0, 2.0, 3.0]; 3]);
            assert!(
                d.iter()
                    .flatten()
                    .zip([1.0, 2.0, 3.0].iter().cycle())
                    .all(|(a, b)| (a - b).abs() < 1e-15)
            );
            let f = rule.spread(&g, 0.5, &[[0.0, 0.0, 2.0]; 3]);
            let b: f64 = f[3..].iter().map(|v| v[2]).sum();
            let a: f64 = f[..3].iter().map(|v| v[2]).sum();
            assert!(
                (b - 3.0).abs() < 1e-15 && (a + 3.0).abs() < 1e-15,
                "{rule:?}: {a} {b}"
            );
        }
    }
}
