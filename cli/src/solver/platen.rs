//! A rigid flat platen pressing on a set of nodes (issue 20): penalty
//! contact of each node with a moving plane, Coulomb friction, the
//! platen's reaction (the load P of a compression test) and the work its
//! prescribed motion does, as a [`Contributor`].
//!
//! The platen is the half-space behind the plane `n . x = c(t)`, `n` its
//! unit normal pointing out of the platen into the specimen, `c` moving
//! at `velocity` along `n` (positive: towards the specimen). A node at
//! `x = x0 + u` with gap `g = n . x - c < 0` is pushed out by the normal
//! force `k (-g)` along `n`, `k` its penalty (N/mm, the node's own so
//! that a pressure can be spread by tributary area). Friction is the
//! penalty-regularised Coulomb law: the tangential force grows by
//! `k_t` times the node's tangential motion while in contact (stick) and
//! is capped at `mu` times the normal force (slip), the excess dissipated.
//! A node that leaves the platen forgets its tangential force.
//!
//! Energy: the penalty stores `k g^2 / 2` and the stick spring
//! `|t|^2 / (2 k_t)`; slip dissipates `mu f_n` times the slip; the
//! platen's motion does the work `P dc` (trapezoid rule over its steps),
//! which [`Contributor::work`] reports for the supplied side of the
//! balance.
//!
//! Stable step: each node's rows gain `k` (normal) and `k_t` (tangent),
//! as if every node were in contact ([`Contributor::stiffness_rows`],
//! [`Contributor::stiffness_apply`]), so the step holds however many
//! touch.
//!
//! Cost: a loop over the platen's nodes only, serial and in node order,
//! so the forces are bitwise the same on any thread count.

use super::contributor::{Contributor, NodeForceSink};

/// The platen's geometry, motion and contact parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatenSpec {
    /// Unit normal out of the platen, into the specimen.
    pub normal: [f64; 3],
    /// The plane's position `c` along the normal at t = 0 (mm).
    pub offset: f64,
    /// Velocity of the plane along the normal (mm/s; positive presses).
    pub velocity: f64,
    /// Tangential (stick) penalty over the normal penalty, k_t / k.
    pub tangent_ratio: f64,
    /// Coulomb friction coefficient mu (0: frictionless).
    pub friction: f64,
}

/// A rigid flat platen (see the module docs).
#[derive(Debug, Clone)]
pub struct Platen {
    spec: PlatenSpec,
    /// The nodes it may touch, their reference positions and penalties.
    nodes: Vec<u32>,
    x0: Vec<[f64; 3]>,
    stiffness: Vec<f64>,
    /// Per node: the stick spring's tangential force (N) and the
    /// displacement at the last evaluation (mm).
    tangent: Vec<[f64; 3]>,
    last_u: Vec<[f64; 3]>,
    /// The plane's displacement along the normal since t = 0 (mm).
    travel: f64,
    /// Its move since the last evaluation (mm), not yet booked as work.
    pending: f64,
    /// The normal reaction at the last evaluation (N).
    reaction: f64,
    /// Work done by the platen's motion (N mm).
    work: f64,
    /// Energy dissipated by slip (N mm).
    dissipated: f64,
}

/// Why a platen is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlatenError {
    /// The normal is not a finite vector of unit length (to 1e-9).
    #[error("platen normal {0:?} is not a unit vector")]
    Normal([f64; 3]),
    /// A parameter is negative or not finite.
    #[error("platen {0} = {1} must be finite and non-negative")]
    Parameter(&'static str, f64),
    /// The node lists differ in length.
    #[error("platen nodes ({0}), positions ({1}) and penalties ({2}) differ in number")]
    Lengths(usize, usize, usize),
}

impl Platen {
    /// A platen touching `nodes` (reference positions `x0`, penalties
    /// `stiffness` in N/mm, one per node).
    pub fn new(
        spec: PlatenSpec,
        nodes: Vec<u32>,
        x0: Vec<[f64; 3]>,
        stiffness: Vec<f64>,
    ) -> Result<Self, PlatenError> {
        let n = spec.normal;
        let len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if !((len2 - 1.0).abs() <= 1e-9) {
            return Err(PlatenError::Normal(n));
        }
        for (name, x) in [("tangent_ratio", spec.tangent_ratio), ("friction", spec.friction)] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(PlatenError::Parameter(name, x));
            }
        }
        for (name, x) in [("offset", spec.offset), ("velocity", spec.velocity)] {
            if !x.is_finite() {
                return Err(PlatenError::Parameter(name, x));
            }
        }
        if let Some(k) = stiffness.iter().find(|k| !(k.is_finite() && **k >= 0.0)) {
            return Err(PlatenError::Parameter("stiffness", *k));
        }
        if nodes.len() != x0.len() || nodes.len() != stiffness.len() {
            return Err(PlatenError::Lengths(nodes.len(), x0.len(), stiffness.len()));
        }
        let count = nodes.len();
        Ok(Platen {
            spec,
            nodes,
            x0,
            stiffness,
            tangent: vec![[0.0; 3]; count],
            last_u: vec![[0.0; 3]; count],
            travel: 0.0,
            pending: 0.0,
            reaction: 0.0,
            work: 0.0,
            dissipated: 0.0,
        })
    }

    /// The normal force the nodes press on the platen with at the last
    /// evaluation (N): the load P.
    pub fn reaction(&self) -> f64 {
        self.reaction
    }

    /// How many nodes it may touch.
    pub fn nodes(&self) -> usize {
        self.nodes.len()
    }

    /// The plane's displacement along its normal since t = 0 (mm).
    pub fn travel(&self) -> f64 {
        self.travel
    }

    /// Energy dissipated by slip so far (N mm).
    pub fn dissipated(&self) -> f64 {
        self.dissipated
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Contributor for Platen {
    fn add_forces(&mut self, u: &[[f64; 3]], force: &mut dyn NodeForceSink, energy: bool) -> f64 {
        let n = self.spec.normal;
        let plane = self.spec.offset + self.travel;
        let (mu, ratio) = (self.spec.friction, self.spec.tangent_ratio);
        let mut reaction = 0.0;
        let mut stored = 0.0;
        for i in 0..self.nodes.len() {
            let node = self.nodes[i] as usize;
            let Some(&ui) = u.get(node) else { continue };
            let x = self.x0[i];
            let gap = dot(n, [x[0] + ui[0], x[1] + ui[1], x[2] + ui[2]]) - plane;
            let step = [0, 1, 2].map(|d| ui[d] - self.last_u[i][d]);
            self.last_u[i] = ui;
            let k = self.stiffness[i];
            if !(gap < 0.0) {
                // Released: the stick spring's energy is lost to friction.
                let t = self.tangent[i];
                let kt = ratio * k;
                if kt > 0.0 {
                    self.dissipated += 0.5 * dot(t, t) / kt;
                }
                self.tangent[i] = [0.0; 3];
                continue;
            }
            let normal = -k * gap;
            reaction += normal;
            // Stick: the tangential force follows the tangential motion.
            let kt = ratio * k;
            let along = dot(step, n);
            let mut t = [0, 1, 2].map(|d| self.tangent[i][d] + kt * (step[d] - along * n[d]));
            let size = dot(t, t).sqrt();
            let cap = mu * normal;
            if size > cap {
                // Slip: back to the cone, the excess dissipated.
                let keep = if size > 0.0 { cap / size } else { 0.0 };
                if kt > 0.0 {
                    self.dissipated += cap * (size - cap) / kt;
                }
                t = t.map(|c| c * keep);
            }
            self.tangent[i] = t;
            // Internal (resisting) force: minus what the platen exerts.
            force.add(node, [0, 1, 2].map(|d| -normal * n[d] + t[d]));
            if energy {
                stored += 0.5 * k * gap * gap;
                if kt > 0.0 {
                    stored += 0.5 * dot(t, t) / kt;
                }
            }
        }
        // The platen's move since the last evaluation, at the mean of the
        // reactions before and after it.
        self.work += 0.5 * (self.reaction + reaction) * self.pending;
        self.pending = 0.0;
        self.reaction = reaction;
        if energy { stored + self.dissipated } else { 0.0 }
    }

    fn advance(&mut self, dt: f64) {
        let d = self.spec.velocity * dt;
        self.travel += d;
        self.pending += d;
    }

    fn work(&self) -> f64 {
        self.work
    }

    fn load(&self) -> Option<(f64, f64)> {
        Some((self.reaction, self.travel))
    }

    fn stiffness_apply(&self, z: &[[f64; 3]], out: &mut [[f64; 3]]) {
        let n = self.spec.normal;
        for (i, node) in self.nodes.iter().enumerate() {
            let (Some(zi), k) = (z.get(*node as usize), self.stiffness[i]) else {
                continue;
            };
            let kt = self.spec.tangent_ratio * k;
            // k n n^T + k_t (I - n n^T).
            let along = dot(*zi, n);
            if let Some(o) = out.get_mut(*node as usize) {
                for d in 0..3 {
                    o[d] += k * along * n[d] + kt * (zi[d] - along * n[d]);
                }
            }
        }
    }

    fn stiffness_rows(&self, rows: &mut [[f64; 3]]) {
        let n = self.spec.normal;
        for (i, node) in self.nodes.iter().enumerate() {
            let k = self.stiffness[i];
            let kt = self.spec.tangent_ratio * k;
            if let Some(r) = rows.get_mut(*node as usize) {
                for (d, x) in r.iter_mut().enumerate() {
                    // Row d of k n n^T + k_t (I - n n^T), absolute sum.
                    *x += (0..3)
                        .map(|j| {
                            let eye = if j == d { 1.0 } else { 0.0 };
                            (k * n[d] * n[j] + kt * (eye - n[d] * n[j])).abs()
                        })
                        .sum::<f64>();
                }
            }
        }
    }

    fn boxed(&self) -> Box<dyn Contributor> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Node forces by node.
    struct Sink(Vec<[f64; 3]>);

    impl NodeForceSink for Sink {
        fn add(&mut self, node: usize, f: [f64; 3]) {
            for (x, fd) in self.0[node].iter_mut().zip(f) {
                *x += fd;
            }
        }
    }

    fn spec(friction: f64) -> PlatenSpec {
        PlatenSpec {
            normal: [0.0, 0.0, 1.0],
            offset: 0.0,
            velocity: 0.0,
            tangent_ratio: 0.5,
            friction,
        }
    }

    fn one_node(friction: f64, k: f64) -> Platen {
        Platen::new(spec(friction), vec![0], vec![[0.0; 3]], vec![k]).unwrap()
    }

    fn eval(p: &mut Platen, u: [f64; 3]) -> ([f64; 3], f64) {
        let mut sink = Sink(vec![[0.0; 3]]);
        let e = p.add_forces(&[u], &mut sink, true);
        (sink.0[0], e)
    }

    #[test]
    fn normal_force_is_linear_in_penetration_works() {
        let k = 1e3;
        for depth in [1e-5, 2e-5, 4e-5] {
            let mut p = one_node(0.0, k);
            let (f, e) = eval(&mut p, [0.0, 0.0, -depth]);
            assert_eq!(f, [0.0, 0.0, -k * depth]);
            assert_eq!(p.reaction(), k * depth);
            assert!((e - 0.5 * k * depth * depth).abs() <= 1e-15 * e);
        }
        let mut p = one_node(0.0, k);
        assert_eq!(eval(&mut p, [0.0, 0.0, 1e-6]), ([0.0; 3], 0.0));
        assert_eq!(p.reaction(), 0.0);
    }

    #[test]
    fn friction_sticks_then_slips_at_the_cone_works() {
        let (k, mu, depth) = (1e3, 0.3, 1e-4);
        let kt = 0.5 * k;
        let mut p = one_node(mu, k);
        eval(&mut p, [0.0, 0.0, -depth]);
        // Stick: the tangential force follows the motion.
        let s = 1e-5;
        let (f, _) = eval(&mut p, [s, 0.0, -depth]);
        assert!((f[0] - kt * s).abs() <= 1e-15 && f[1] == 0.0, "{f:?}");
        assert_eq!(p.dissipated(), 0.0);
        // Slip: capped at mu k depth, the excess of the trial dissipated.
        let big = 1e-3;
        let (f, _) = eval(&mut p, [big, 0.0, -depth]);
        let cap = mu * k * depth;
        assert!((f[0] - cap).abs() <= 1e-15, "{f:?}");
        let trial = kt * big;
        let slip = (trial - cap) / kt;
        assert!((p.dissipated() - cap * slip).abs() <= 1e-12 * cap * slip);
        // Released: the stick energy is dissipated too, nothing stored.
        let before = p.dissipated();
        let (f, e) = eval(&mut p, [big, 0.0, 1e-6]);
        assert_eq!(f, [0.0; 3]);
        let released = 0.5 * cap * cap / kt;
        assert!((p.dissipated() - before - released).abs() <= 1e-12 * released);
        assert_eq!(e, p.dissipated());
    }

    #[test]
    fn moving_platen_books_its_work_works() {
        let k = 1e3;
        let mut s = spec(0.0);
        s.velocity = 10.0;
        let mut p = Platen::new(s, vec![0], vec![[0.0; 3]], vec![k]).unwrap();
        eval(&mut p, [0.0; 3]);
        // The plane rises through a fixed node: work = k c^2 / 2 in the
        // limit, the trapezoid rule exact for a force linear in c.
        let dt = 1e-7;
        for _ in 0..100 {
            p.advance(dt);
            eval(&mut p, [0.0; 3]);
        }
        let c = 10.0 * 100.0 * dt;
        assert!((p.travel() - c).abs() <= 1e-15);
        assert!((p.work() - 0.5 * k * c * c).abs() <= 1e-12 * p.work());
    }

    #[test]
    fn stiffness_rows_and_product_work() {
        let p = one_node(0.2, 1e3);
        let mut rows = vec![[0.0; 3]];
        p.stiffness_rows(&mut rows);
        assert_eq!(rows[0], [500.0, 500.0, 1e3]);
        let mut out = vec![[0.0; 3]];
        p.stiffness_apply(&[[1.0, 2.0, 3.0]], &mut out);
        assert_eq!(out[0], [500.0, 1000.0, 3e3]);
    }

    #[test]
    fn bad_parameters_are_refused_works() {
        let mut s = spec(0.0);
        s.normal = [0.0, 0.0, 2.0];
        assert!(matches!(
            Platen::new(s, vec![], vec![], vec![]),
            Err(PlatenError::Normal(_))
        ));
        assert!(matches!(
            Platen::new(spec(-0.1), vec![], vec![], vec![]),
            Err(PlatenError::Parameter("friction", _))
        ));
        assert!(matches!(
            Platen::new(spec(0.1), vec![0], vec![[0.0; 3]], vec![f64::NAN]),
            Err(PlatenError::Parameter("stiffness", _))
        ));
        assert!(matches!(
            Platen::new(spec(0.1), vec![0, 1], vec![[0.0; 3]], vec![1.0]),
            Err(PlatenError::Lengths(2, 1, 1))
        ));
    }
}
