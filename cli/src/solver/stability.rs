//! The critical time step of the model: the largest eigenvalue of
//! `M^-1 K` with the undamaged cohesive penalty, by power iteration and
//! bounded by Gershgorin's theorem (see `docs/theory.md`).

use super::cohesive::penalty::Penalty;
use super::cohesive::{Frame, rule};
use super::model::Model;
use super::solid;

impl Model<f64> {
    /// Largest eigenvalue of `M^-1 K` (1/s^2) by power iteration, with the
    /// undamaged cohesive penalty in its reference frame and the tets;
    /// boundary conditions ignored (which can only raise it). Returns the
    /// Rayleigh-quotient estimate (a lower bound that converges to the
    /// eigenvalue) and the number of iterations.
    pub fn omega2_power(&self, max_iter: usize, tol: f64) -> (f64, usize) {
        let n = self.x0.len();
        // Deterministic start: a smooth, non-special field.
        let mut x: Vec<[f64; 3]> = (0..n)
            .map(|i| [0, 1, 2].map(|d| ((i * 3 + d) as f64 * 0.754_877_666).fract() - 0.5))
            .collect();
        let sqrt_inv_m: Vec<f64> = self.inv_mass.iter().map(|v| v.sqrt()).collect();
        // Each element's reference frame and scaled penalty, once.
        let penalty = Penalty::of(&self.law.params());
        let c = &self.cohesive;
        let elements: Vec<(Frame<f64>, Penalty<f64>)> = (0..c.nodes.len())
            .map(|e| {
                let scaled = penalty.scaled(c.scale.get(e).copied().unwrap_or(1.0));
                (Frame::of_triangle(&c.x0[e]), scaled)
            })
            .collect();
        let mut lambda = 0.0;
        for it in 1..=max_iter {
            let norm = x.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
            for v in x.iter_mut().flatten() {
                *v /= norm;
            }
            // y = M^-1/2 K M^-1/2 x.
            let z: Vec<[f64; 3]> = x.iter().zip(&sqrt_inv_m).map(|(v, s)| v.map(|c| c * s)).collect();
            let kz = self.linear_stiffness_apply(&z, &elements);
            let y: Vec<[f64; 3]> = kz
                .iter()
                .zip(&sqrt_inv_m)
                .map(|(v, s)| v.map(|c| c * s))
                .collect();
            let next: f64 = x
                .iter()
                .zip(&y)
                .map(|(a, b)| a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
                .sum();
            x = y;
            if it > 10 && (next - lambda).abs() <= tol * next {
                return (next, it);
            }
            lambda = next;
        }
        (lambda, max_iter)
    }

    /// Gershgorin upper bound on the largest eigenvalue of `M^-1 K`
    /// (1/s^2): `max_i sum_j |K_ij| / m_i`, with `|K_ij|` bounded by the
    /// sum over elements.
    pub fn omega2_bound(&self) -> f64 {
        let (lambda, mu) = self.elastic.lame();
        let mut rows = vec![[0.0; 3]; self.x0.len()];
        for (tet, g) in self.tets.iter().zip(&self.geo) {
            let r = solid::stiffness_row_sums(g, lambda, mu);
            for (k, v) in tet.iter().enumerate() {
                for d in 0..3 {
                    rows[*v as usize][d] += r[k][d];
                }
            }
        }
        let penalty = Penalty::of(&self.law.params());
        let c = &self.cohesive;
        for (e, nodes) in c.nodes.iter().enumerate() {
            // Point stiffness K1 n n^T + K2 (t1 t1^T + t2 t2^T), times w;
            // nodal rule: node pair k only; Gauss: spread over all pairs.
            let block = penalty
                .scaled(c.scale.get(e).copied().unwrap_or(1.0))
                .matrix(&Frame::of_triangle(&c.x0[e]));
            let abs_row = block.map(|r| r.iter().map(|v| v.abs()).sum::<f64>());
            let w = c.weight[e];
            // Each node couples to itself and its partner (nodal rule), or
            // to all six with non-negative weights of the same sum (Gauss).
            for v in nodes {
                for d in 0..3 {
                    rows[*v as usize][d] += 2.0 * w * abs_row[d];
                }
            }
        }
        self.contributors.stiffness_rows(&mut rows);
        rows.iter()
            .zip(&self.inv_mass)
            .map(|(r, im)| r.iter().fold(0.0f64, |a, b| a.max(*b)) * im)
            .fold(0.0, f64::max)
    }

    /// `K z` for the linearised model (tets plus undamaged penalty in the
    /// reference frames), given each cohesive element's reference frame and
    /// scaled penalty.
    fn linear_stiffness_apply(
        &self,
        z: &[[f64; 3]],
        elements: &[(Frame<f64>, Penalty<f64>)],
    ) -> Vec<[f64; 3]> {
        let (lambda, mu) = self.elastic.lame();
        let mut out = vec![[0.0; 3]; z.len()];
        for (tet, g) in self.tets.iter().zip(&self.geo) {
            let (f, _) = solid::internal_force(g, lambda, mu, &tet.map(|v| z[v as usize]));
            for (k, v) in tet.iter().enumerate() {
                for d in 0..3 {
                    out[*v as usize][d] += f[k][d];
                }
            }
        }
        let c = &self.cohesive;
        let gauss = rule::gauss::<f64>();
        for ((nodes, (frame, penalty)), w) in c.nodes.iter().zip(elements).zip(&c.weight) {
            let jump: [[f64; 3]; 3] =
                [0, 1, 2].map(|k| [0, 1, 2].map(|d| z[nodes[3 + k] as usize][d] - z[nodes[k] as usize][d]));
            let t = c
                .integration
                .points(&gauss, jump)
                .map(|d| penalty.traction_in(frame, d));
            let f = c.integration.spread(&gauss, *w, &t);
            for (v, fv) in nodes.iter().zip(&f) {
                for d in 0..3 {
                    out[*v as usize][d] += fv[d];
                }
            }
        }
        self.contributors.stiffness_apply(z, &mut out);
        out
    }
}
