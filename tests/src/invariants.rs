//! Invariants of the cohesive law and the strength sampler, checked by the
//! fuzz targets in `fuzz/` and, on stable, by the replay of their corpus in
//! `tests/tests/fuzz_corpus_replay.rs`.
//!
//! Inputs are raw bytes so that the fuzzer and the replay see exactly the
//! same thing. A [`Bytes`] reader turns them into parameters: most values
//! are mapped into physically sensible log-ranges (so that valid laws are
//! common), and a mode byte lets some be raw `f64` bit patterns (NaN,
//! infinities, subnormals, huge values) to probe the validation.

use hfdem_kernel::{
    BlockInput, BlockOutput, CohesiveLaw, CohesiveState, ExtrinsicLaw, LawError, LawParams,
    MIN_STRENGTH_FRACTION, MixedMode, Opening, PointStatus, Softening, StrengthError, Traction, Weibull,
    WeibullParams, integrate_block, integrate_block_scaled,
};

/// Largest history length decoded from one input.
pub const MAX_STEPS: usize = 256;
/// Points per block in [`damage_monotone`].
pub const POINTS: usize = 4;

/// A little-endian reader that yields zeros once the input is exhausted.
#[derive(Debug)]
pub struct Bytes<'a> {
    data: &'a [u8],
}

impl<'a> Bytes<'a> {
    /// Reads from `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data }
    }

    /// True once every byte has been read.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The next byte (0 when exhausted).
    pub fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }

    /// The next 8 bytes as `u64` (zero-padded).
    pub fn u64(&mut self) -> u64 {
        let mut buf = [0u8; 8];
        for b in &mut buf {
            *b = self.u8();
        }
        u64::from_le_bytes(buf)
    }

    /// A raw `f64` bit pattern.
    pub fn raw_f64(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }

    /// A value in `[lo, hi]` spaced logarithmically (lo, hi > 0), from two bytes.
    pub fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
        let t = f64::from(u16::from_le_bytes([self.u8(), self.u8()])) / f64::from(u16::MAX);
        lo * (hi / lo).powf(t)
    }

    /// A value in `[-1, 1]` from two bytes.
    pub fn signed_unit(&mut self) -> f64 {
        f64::from(i16::from_le_bytes([self.u8(), self.u8()])) / f64::from(i16::MAX)
    }

    /// A mapped value, or a raw bit pattern when `raw`.
    pub fn param(&mut self, raw: bool, lo: f64, hi: f64) -> f64 {
        if raw {
            self.raw_f64()
        } else {
            self.log_range(lo, hi)
        }
    }
}

/// Law parameters from bytes: mapped to sensible ranges, or raw where the
/// bits of `raw_mask` say so.
pub fn law_params(b: &mut Bytes<'_>) -> (LawParams<f64>, Softening) {
    let raw_mask = b.u8();
    let raw = |i: u8| raw_mask & (1 << i) != 0 && raw_mask & 0x80 != 0;
    let params = LawParams {
        normal_stiffness: b.param(raw(0), 1e5, 1e9),
        shear_stiffness: b.param(raw(1), 1e5, 1e9),
        normal_strength: b.param(raw(2), 10.0, 2000.0),
        shear_strength: b.param(raw(3), 10.0, 2000.0),
        normal_toughness: b.param(raw(4), 1e-3, 1.0),
        shear_toughness: b.param(raw(5), 1e-3, 1.0),
        exponent: if raw(6) {
            b.raw_f64()
        } else {
            1.0 + 2.0 * (f64::from(b.u8()) / 255.0)
        },
        mixed_mode: MixedMode::PowerLaw,
    };
    // The options byte: bit 0 the softening; bits 1 and 2 both set (one
    // input in four) Benzeggagh-Kenane, with the mapped exponent moved
    // from [1, 3] to eta in (0, 3] (a raw exponent kept as it is).
    let options = b.u8();
    let softening = if options & 1 == 0 {
        Softening::Linear
    } else {
        Softening::PrintedEq2
    };
    let params = if options & 6 == 6 {
        LawParams {
            exponent: if raw(6) {
                params.exponent
            } else {
                1.5 * params.exponent - 1.5 + 3.0 / 256.0
            },
            mixed_mode: MixedMode::BenzeggaghKenane,
            ..params
        }
    } else {
        params
    };
    (params, softening)
}

/// An opening history for `POINTS` points, scaled by `scale` (mm).
fn history(b: &mut Bytes<'_>, scale: f64) -> ([f64; POINTS], History) {
    let mut strengths = [0.0; POINTS];
    for s in &mut strengths {
        *s = b.log_range(0.05, 1.5);
    }
    let mut steps = History::default();
    while !b.is_empty() && steps.len < MAX_STEPS {
        let raw = b.u8() == 0xFF;
        let mut step = [Opening::default(); POINTS];
        for o in &mut step {
            *o = if raw {
                Opening {
                    normal: b.raw_f64(),
                    shear1: b.raw_f64(),
                    shear2: b.raw_f64(),
                }
            } else {
                Opening {
                    normal: scale * 3.0 * b.signed_unit(),
                    shear1: scale * 3.0 * b.signed_unit(),
                    shear2: scale * 3.0 * b.signed_unit(),
                }
            };
        }
        steps.items[steps.len] = step;
        steps.len += 1;
    }
    (strengths, steps)
}

/// A fixed-capacity opening history of `POINTS` points (no allocation in
/// the fuzz loop).
#[derive(Debug)]
pub struct History {
    /// The steps; only the first `len` are used.
    pub items: [[Opening<f64>; POINTS]; MAX_STEPS],
    /// Number of steps.
    pub len: usize,
}

impl Default for History {
    fn default() -> Self {
        History {
            items: [[Opening::default(); POINTS]; MAX_STEPS],
            len: 0,
        }
    }
}

/// Fuzz invariant `damage_monotone`: arbitrary law parameters and opening
/// histories through the batch API. A law is either rejected by `new` or,
/// for every step and point: damage never decreases and stays in [0, 1],
/// the dissipated energy never decreases, the largest opening never
/// decreases, no state component is NaN, no traction is NaN, and a
/// rejected point keeps its state; the same through the scaled entry
/// point with a penalty scale per point, which at scale 1 gives the
/// unscaled result, and with a pressure-dependent shear onset (a shear
/// friction in [0, 2], which at 0 gives the paper's law). Panics (which
/// the fuzzer reports) if an invariant breaks.
pub fn damage_monotone(data: &[u8]) {
    let mut b = Bytes::new(data);
    let (params, softening) = law_params(&mut b);
    let Ok(law) = CohesiveLaw::new(params, softening) else {
        return;
    };
    let limit = law.strength_limit();
    let scale = 2.0 * params.normal_toughness / params.normal_strength;
    let (fractions, steps) = history(&mut b, scale);
    let strengths = fractions.map(|f| f * limit);
    // Penalty scales in [1e-7, 1e7] (outside [1e-6, 1e6] rejected), 1
    // where the input is exhausted, so that older inputs also replay
    // through the scaled entry point.
    let scales: [f64; POINTS] = core::array::from_fn(|_| 10f64.powf(7.0 * b.signed_unit()));
    let plain = monotone_pass(&law, &strengths, None, &steps);
    let scaled = monotone_pass(&law, &strengths, Some(&scales), &steps);
    for i in 0..POINTS {
        if scales[i] == 1.0 {
            assert_eq!(plain[i], scaled[i], "a unit scale changed point {i}");
        }
    }
    // The pressure-dependent shear onset, mu in [0, 2] (0 where the input
    // is exhausted, which must give the paper's law bit for bit).
    let mu = 2.0 * b.signed_unit().abs();
    let friction = law.with_shear_friction(mu).expect("mu finite and non-negative");
    let rubbed = monotone_pass(&friction, &strengths, None, &steps);
    if mu == 0.0 {
        assert_eq!(plain, rubbed, "a zero shear friction changed the law");
    }
}

/// One pass of [`damage_monotone`] through `integrate_block` or, with
/// `scales`, `integrate_block_scaled`: the invariants at every step;
/// returns the final states.
fn monotone_pass(
    law: &CohesiveLaw<f64>,
    strengths: &[f64; POINTS],
    scales: Option<&[f64; POINTS]>,
    steps: &History,
) -> [CohesiveState<f64>; POINTS] {
    let limit = law.strength_limit();
    let mut old = [CohesiveState::default(); POINTS];
    let mut new = [CohesiveState::default(); POINTS];
    let mut traction = [Traction::default(); POINTS];
    for step in &steps.items[..steps.len] {
        let input = BlockInput {
            strength: strengths,
            opening: step,
            old: &old,
        };
        let output = BlockOutput {
            new: &mut new,
            traction: &mut traction,
        };
        let report = match scales {
            None => integrate_block(law, input, output),
            Some(c) => integrate_block_scaled(law, c, input, output),
        }
        .expect("equal lengths");
        assert_eq!(report.ok + report.non_finite + report.invalid_strength, POINTS);
        for i in 0..POINTS {
            let (o, n, t) = (&old[i], &new[i], &traction[i]);
            check_history(o, n);
            assert!(
                !t.normal.is_nan() && !t.shear1.is_nan() && !t.shear2.is_nan(),
                "NaN traction {t:?}"
            );
            let c = scales.map_or(1.0, |c| c[i]);
            if strengths[i] > limit * c.sqrt() || !(1e-6..=1e6).contains(&c) {
                assert_eq!(n, o);
            }
        }
        old = new;
    }
    old
}

/// Relative slack of the bounds checked by [`extrinsic_law`].
const SLACK: f64 = 1e-9;

/// The largest mixed toughness of the extrinsic law, `max_f G(f) =
/// (G1c^q + Gsc^q)^(1/q)`, `1/gamma + 1/q = 1` (docs/theory.md#extrinsic-law),
/// computed here independently of the kernel.
pub fn extrinsic_max_toughness(p: &LawParams<f64>) -> f64 {
    let (a, b) = (p.normal_toughness, p.shear_toughness);
    if p.exponent == 1.0 {
        return a.max(b);
    }
    let q = p.exponent / (p.exponent - 1.0);
    let big = a.max(b);
    big * ((a / big).powf(q) + (b / big).powf(q)).powf(1.0 / q)
}

/// Fuzz invariant `extrinsic_law`: arbitrary law parameters, facet
/// strengths (one of them possibly a raw bit pattern) and opening
/// histories through [`ExtrinsicLaw::update`]. A law is either rejected by
/// `new` or, for every step and point: a non-finite opening or an
/// inadmissible strength keeps the state and returns zero traction; damage
/// stays in [0, 1] and never decreases; the dissipated energy and the
/// largest opening never decrease and the dissipation stays below
/// `max_f G(f)`; no state, traction or energy is NaN; the cohesive
/// traction is bounded (normal in [0, s], each shear component and the
/// shear magnitude by `beta s`, effective traction by `s`, all to
/// `SLACK`) and, on the envelope, has effective traction `s (1 - D)`;
/// the normal traction in compression is the contact `K1 d_n`. Panics
/// (which the fuzzer reports) if an invariant breaks.
pub fn extrinsic_law(data: &[u8]) {
    let mut b = Bytes::new(data);
    let (params, _) = law_params(&mut b);
    if params.mixed_mode == MixedMode::BenzeggaghKenane {
        // The extrinsic law has the power law only and says so.
        let refused = ExtrinsicLaw::new(params).err();
        let intrinsic = CohesiveLaw::new(params, Softening::Linear).err();
        let want = intrinsic.unwrap_or(LawError::MixedMode);
        assert_eq!(refused, Some(want), "Benzeggagh-Kenane in the extrinsic law");
        return;
    }
    let Ok(law) = ExtrinsicLaw::new(params) else {
        return;
    };
    let raw_strength = b.u8() & 0x80 != 0;
    let raw = b.raw_f64();
    let scale = 2.0 * params.normal_toughness / params.normal_strength;
    let (fractions, steps) = history(&mut b, scale);
    let mut strengths = fractions.map(|f| f * params.normal_strength);
    if raw_strength {
        strengths[0] = raw;
    }
    let g_max = extrinsic_max_toughness(&params);
    let beta = law.beta();
    let k1 = params.normal_stiffness;
    let mut old = [CohesiveState::default(); POINTS];
    for step in &steps.items[..steps.len] {
        let mut new = old;
        for i in 0..POINTS {
            let (s, o, d) = (strengths[i], &old[i], &step[i]);
            let up = law.update(s, o, d);
            new[i] = up.state;
            let (n, t) = (&up.state, &up.traction);
            let finite = d.normal.is_finite() && d.shear1.is_finite() && d.shear2.is_finite();
            let admitted = s.is_finite()
                && s >= MIN_STRENGTH_FRACTION * params.normal_strength
                && (s * beta).is_finite();
            let expected = match (finite, admitted) {
                (false, _) => PointStatus::NonFinite,
                (true, false) => PointStatus::InvalidStrength,
                (true, true) => PointStatus::Ok,
            };
            assert_eq!(up.status, expected, "status for s = {s}, {d:?}");
            if expected != PointStatus::Ok {
                assert_eq!((n, t), (o, &Traction::default()), "rejected point changed");
                continue;
            }
            check_history(o, n);
            assert!(
                n.dissipated <= g_max * (1.0 + SLACK),
                "dissipated {} > max G(f) = {g_max}",
                n.dissipated
            );
            assert!(
                t.shear1.is_finite() && t.shear2.is_finite(),
                "shear traction {t:?}"
            );
            let shear_bound = beta * s * (1.0 + SLACK);
            let shear = t.shear1.hypot(t.shear2);
            assert!(shear <= shear_bound, "shear {t:?} above beta s = {}", beta * s);
            let cohesive = if d.normal > 0.0 {
                assert!(
                    t.normal.is_finite() && t.normal >= 0.0 && t.normal <= s * (1.0 + SLACK),
                    "normal traction {t:?} for s = {s}"
                );
                *t
            } else {
                assert_eq!(t.normal, k1 * d.normal, "contact traction {t:?} at {d:?}");
                Traction { normal: 0.0, ..*t }
            };
            let t_eff = law.effective_traction(&cohesive);
            assert!(t_eff <= s * (1.0 + SLACK), "effective traction {t_eff} > s = {s}");
            let d_eff = law.effective_opening(d);
            if d_eff > 0.0 && d_eff == n.max_opening && n.damage < 1.0 {
                let envelope = s * (1.0 - n.damage);
                assert!(
                    (t_eff - envelope).abs() <= SLACK * s,
                    "off the envelope: {t_eff} vs s (1 - D) = {envelope}"
                );
            }
            let energy = law.recoverable_energy(s, n, d);
            assert!(energy >= 0.0, "recoverable energy {energy}");
            let _ = law.inserts(s, t);
        }
        old = new;
    }
}

/// The state of a point from `o` to `n` is a history: no NaN, damage in
/// [0, 1] and never decreasing, dissipated energy and largest opening never
/// decreasing.
fn check_history(o: &CohesiveState<f64>, n: &CohesiveState<f64>) {
    assert!(
        !n.damage.is_nan() && !n.dissipated.is_nan() && !n.max_opening.is_nan(),
        "NaN state {n:?}"
    );
    assert!(n.damage >= o.damage, "damage decreased {o:?} -> {n:?}");
    assert!((0.0..=1.0).contains(&n.damage), "damage out of [0, 1]: {n:?}");
    assert!(
        n.dissipated >= o.dissipated,
        "dissipation decreased {o:?} -> {n:?}"
    );
    assert!(
        n.max_opening >= o.max_opening,
        "largest opening decreased {o:?} -> {n:?}"
    );
}

/// Fuzz invariant `sampler`: arbitrary Weibull parameters, areas and random
/// words. Either `Weibull::new` (or the area check) returns an error, or
/// the sampled strength is finite and positive and the CDF at it lies in
/// [0, 1].
pub fn sampler(data: &[u8]) {
    let mut b = Bytes::new(data);
    let raw = b.u8();
    let params = WeibullParams {
        modulus: b.param(raw & 1 != 0, 0.5, 60.0),
        scale: b.param(raw & 2 != 0, 1.0, 5000.0),
        ref_area: b.param(raw & 4 != 0, 1e-6, 10.0),
        area_modulus: if raw & 8 != 0 {
            b.raw_f64()
        } else {
            b.signed_unit() * 40.0
        },
    };
    let Ok(w) = Weibull::new(params) else {
        return;
    };
    let seed = b.u64();
    let mut areas = [0.0; 8];
    for a in &mut areas {
        *a = if raw & 16 != 0 {
            b.raw_f64()
        } else {
            b.log_range(1e-8, 10.0)
        };
    }
    let mut out = [0.0; 8];
    match w.facet_strengths(seed, b.u64() >> 8, &areas, &mut out) {
        Err(StrengthError::Area) => assert!(areas.iter().any(|a| !(a.is_finite() && *a > 0.0))),
        Err(e) => assert_eq!(e, StrengthError::Range),
        Ok(()) => {
            for (s, a) in out.iter().zip(&areas) {
                assert!(
                    *s > 0.0 && s.is_finite(),
                    "strength {s} for area {a} with {params:?}"
                );
                let f = w.strength_cdf(*s, *a).expect("area accepted above");
                assert!((0.0..=1.0).contains(&f), "cdf {f}");
            }
        }
    }
}
