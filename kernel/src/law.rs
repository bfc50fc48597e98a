//! The cohesive traction-separation law, Eqs. (1)-(6) of the paper, with the
//! corrections of docs/theory.md (#cohesive-law-eqs-1-6, #eq-2-energy-consistent-softening).
//!
//! A point of a cohesive facet carries a local opening `delta = (d1, d2, d3)`
//! (normal, shear 1, shear 2) and returns the traction
//! `t = (1 - D) K delta` (Eq. 1), except that a closing normal opening
//! (`d1 < 0`) carries the undamaged penalty contact traction `K1 d1` and never
//! damages. Damage `D` is irreversible: it is a function of the largest
//! effective opening reached, `delta_max`, and never decreases.
//!
//! Every facet has its own normal strength `s` (drawn from Eq. 8); its shear
//! strength is `s tau_0/sigma_0`, the penalty stiffnesses and fracture
//! energies are the law's. The final opening of each facet therefore follows
//! from its own strength.

use crate::real::Real;

/// Why a set of cohesive-law parameters was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawError {
    /// `normal_stiffness` (K1, N/mm^3) must be finite and > 0.
    NormalStiffness,
    /// `shear_stiffness` (K2 = K3, N/mm^3) must be finite and > 0.
    ShearStiffness,
    /// `normal_strength` (sigma_0, MPa) must be finite and > 0.
    NormalStrength,
    /// `shear_strength` (tau_0, MPa) must be finite and > 0.
    ShearStrength,
    /// `normal_toughness` (G1c, N/mm) must be finite and > 0.
    NormalToughness,
    /// `shear_toughness` (G_shear_c, N/mm) must be finite and > 0.
    ShearToughness,
    /// `exponent` (gamma of Eq. 5) must be finite and >= 1.
    Exponent,
    /// The parameters are individually valid but their ratios are not
    /// representable: `K/G` and `sigma_0/K` must be normal floats and the
    /// ratio of the shear to the normal onset opening within
    /// [`MIN_MODE_RATIO`, 1/`MIN_MODE_RATIO`].
    Range,
    /// The final opening would not exceed the onset opening (a snap-back
    /// law): `2 G1c K1 <= sigma_0^2 (1 + MIN_SOFTENING)` or the same in shear.
    SnapBack,
}

impl core::fmt::Display for LawError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            LawError::NormalStiffness => "`normal_stiffness` (K1, N/mm^3) must be finite and positive",
            LawError::ShearStiffness => "`shear_stiffness` (K2 = K3, N/mm^3) must be finite and positive",
            LawError::NormalStrength => "`normal_strength` (sigma_0, MPa) must be finite and positive",
            LawError::ShearStrength => "`shear_strength` (tau_0, MPa) must be finite and positive",
            LawError::NormalToughness => "`normal_toughness` (G1c, N/mm) must be finite and positive",
            LawError::ShearToughness => "`shear_toughness` (G_shear_c, N/mm) must be finite and positive",
            LawError::Exponent => "`exponent` (gamma of Eq. 5) must be finite and at least 1",
            LawError::Range => {
                "parameter ratios out of range: K/G and sigma_0/K must be normal numbers and (tau_0/K2)/(sigma_0/K1) within 1e-6..1e6"
            }
            LawError::SnapBack => {
                "final opening not larger than onset opening (snap-back): need 2 G1c K1 > sigma_0^2 and 2 G_shear_c K2 > tau_0^2"
            }
        })
    }
}

impl core::error::Error for LawError {}

/// Relative margin by which the final opening must exceed the onset opening
/// in every mode: `delta_c >= (1 + MIN_SOFTENING) delta_m^0`. Keeps the
/// softening slope finite in `f32` as well as `f64`.
pub const MIN_SOFTENING: f64 = 1e-3;

/// Smallest admissible ratio between the shear and the normal onset
/// openings (and its inverse the largest).
pub const MIN_MODE_RATIO: f64 = 1e-6;

/// Smallest admissible facet strength, as a fraction of
/// [`CohesiveLaw::strength_limit`]; keeps the onset openings normal floats.
pub const MIN_STRENGTH_FRACTION: f64 = 1e-9;

/// Local opening of a cohesive point (mm): normal, shear 1, shear 2.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C)]
pub struct Opening<T> {
    /// delta_1, positive when the faces separate.
    pub normal: T,
    /// delta_2.
    pub shear1: T,
    /// delta_3.
    pub shear2: T,
}

/// Local traction of a cohesive point (MPa): normal, shear 1, shear 2.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C)]
pub struct Traction<T> {
    /// sigma_1.
    pub normal: T,
    /// tau_1.
    pub shear1: T,
    /// tau_2.
    pub shear2: T,
}

/// History of a cohesive point. `Default` is the virgin state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C)]
pub struct CohesiveState<T> {
    /// Largest effective opening reached, delta_max (mm).
    pub max_opening: T,
    /// Damage D in [0, 1]; 1 means failed.
    pub damage: T,
    /// Energy dissipated per unit area (N/mm).
    pub dissipated: T,
}

impl<T: Real> CohesiveState<T> {
    /// True once the point has failed (D = 1).
    #[inline]
    pub fn is_failed(&self) -> bool {
        self.damage >= T::ONE
    }
}

/// The softening branch of Eq. (2).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Softening {
    /// Energy-consistent linear softening (default):
    /// `D = delta_c (delta_max - delta_m^0) / (delta_max (delta_c - delta_m^0))`.
    /// Dissipates exactly the Eq. (5) toughness (G1c in mode I).
    #[default]
    Linear,
    /// Eq. (2) exactly as printed, `D = (delta_max - delta_m^0)/(delta_c - delta_m^0)`.
    /// Inserted into Eq. (1) it gives a parabolic branch that dissipates
    /// `(dc^2 + dc d0 + d0^2)/(3 d0 dc)` times the toughness (6.69 G1c with
    /// Table 1). Offered only for comparison with the paper.
    PrintedEq2,
}

/// Named parameters of the cohesive law (Eqs. 1-5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawParams<T> {
    /// K1, normal penalty stiffness (N/mm^3).
    pub normal_stiffness: T,
    /// K2 = K3, shear penalty stiffness (N/mm^3).
    pub shear_stiffness: T,
    /// sigma_0 = sigma_1^0, the law's reference normal strength (MPa).
    ///
    /// No point is integrated at it: every point carries its own normal
    /// strength `s` (in hfdem the facet's Eq. (8) sample, whose scale is
    /// the other sigma_0, [`crate::WeibullParams::scale`]; in the C ABI the
    /// `strength` array). The law uses this value only
    ///
    /// - for the ratio tau_0/sigma_0 ([`Self::shear_to_normal_strength`])
    ///   that gives a point of normal strength `s` its shear strength
    ///   `s tau_0/sigma_0`, and through it for the shear bound of
    ///   [`CohesiveLaw::strength_limit`];
    /// - in [`CohesiveLaw::new`], which rejects a law that would snap back
    ///   at this strength.
    ///
    /// A host code may use it as the strength of points that have none
    /// (the Abaqus VUMAT shim does, for state 7 = 0). Table 1 gives it the
    /// value of the Eq. (8) sigma_0, 440 MPa, and [`LawParams::PAPER`]
    /// keeps them equal; nothing else ties the two.
    pub normal_strength: T,
    /// tau_0 = tau_1^0 = tau_2^0, the law's reference shear strength
    /// (MPa): the shear strength of a point whose normal strength is
    /// [`Self::normal_strength`]. Only the ratio tau_0/sigma_0 enters the
    /// law: a point of normal strength `s` has shear strength
    /// `s tau_0/sigma_0`.
    pub shear_strength: T,
    /// G1c, mode I fracture energy (N/mm).
    pub normal_toughness: T,
    /// G_shear_c = G2c = G3c, shear fracture energy (N/mm).
    pub shear_toughness: T,
    /// gamma, exponent of the energy criterion Eq. (5); >= 1.
    pub exponent: T,
}

impl LawParams<f64> {
    /// Table 1 of the paper, with the shear defaults of docs/theory.md#material-table-1-and-shear-defaults
    /// (K2 = K1, tau_0 = sigma_0, G_shear_c = G1c, gamma = 2).
    pub const PAPER: Self = LawParams {
        normal_stiffness: 4.6e7,
        shear_stiffness: 4.6e7,
        normal_strength: 440.0,
        shear_strength: 440.0,
        normal_toughness: 0.04,
        shear_toughness: 0.04,
        exponent: 2.0,
    };
}

impl<T: Real> LawParams<T> {
    /// tau_0/sigma_0: a point of normal strength `s` has shear strength
    /// `s` times this ratio. The only way [`Self::normal_strength`] and
    /// [`Self::shear_strength`] enter the integration of a point.
    #[inline]
    pub fn shear_to_normal_strength(&self) -> T {
        self.shear_strength / self.normal_strength
    }
}

impl LawParams<f64> {
    /// Converts to another scalar type (rounding to nearest).
    pub fn cast<T: Real>(&self) -> LawParams<T> {
        LawParams {
            normal_stiffness: T::from_f64(self.normal_stiffness),
            shear_stiffness: T::from_f64(self.shear_stiffness),
            normal_strength: T::from_f64(self.normal_strength),
            shear_strength: T::from_f64(self.shear_strength),
            normal_toughness: T::from_f64(self.normal_toughness),
            shear_toughness: T::from_f64(self.shear_toughness),
            exponent: T::from_f64(self.exponent),
        }
    }
}

/// The form of the Eq. (5) criterion, chosen once so that the common
/// exponents need no `powf`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Criterion<T> {
    Linear,
    Quadratic,
    Power(T),
}

/// Outcome of one point update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(i32)]
pub enum PointStatus {
    /// Integrated.
    Ok = 0,
    /// The opening was NaN or infinite: state kept, zero traction returned.
    NonFinite = 1,
    /// The point's strength was not admissible (see
    /// [`CohesiveLaw::admits`]): NaN, below [`MIN_STRENGTH_FRACTION`] of
    /// the limit, or so high that the law would snap back
    /// (`strength > strength_limit()`): state kept, zero traction returned.
    InvalidStrength = 2,
}

/// Result of [`CohesiveLaw::update`]: the new state and traction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update<T> {
    /// Traction at the new opening (MPa).
    pub traction: Traction<T>,
    /// State after the step.
    pub state: CohesiveState<T>,
    /// Whether the point was integrated.
    pub status: PointStatus,
}

/// A validated cohesive law. Construct with [`CohesiveLaw::new`]; after
/// that every method is infallible and panic-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CohesiveLaw<T> {
    params: LawParams<T>,
    softening: Softening,
    criterion: Criterion<T>,
    inv_k1: T,
    /// (tau_0/sigma_0) / K2: shear onset opening per unit normal strength.
    shear_onset_per_strength: T,
    k1_over_g1: T,
    k2_over_gs: T,
    strength_limit: T,
    min_strength: T,
}

impl<T: Real> CohesiveLaw<T> {
    /// Validates `params`: all values finite and positive, `exponent >= 1`
    /// (which makes the smallest `delta_c / delta_m^0` over all mode mixes
    /// that of pure mode I or pure shear), and no snap-back at the
    /// reference strengths.
    pub fn new(params: LawParams<T>, softening: Softening) -> Result<Self, LawError> {
        let positive = |x: T| x.is_finite() && x > T::ZERO;
        let checks = [
            (params.normal_stiffness, LawError::NormalStiffness),
            (params.shear_stiffness, LawError::ShearStiffness),
            (params.normal_strength, LawError::NormalStrength),
            (params.shear_strength, LawError::ShearStrength),
            (params.normal_toughness, LawError::NormalToughness),
            (params.shear_toughness, LawError::ShearToughness),
        ];
        for (value, error) in checks {
            if !positive(value) {
                return Err(error);
            }
        }
        if !(params.exponent.is_finite() && params.exponent >= T::ONE) {
            return Err(LawError::Exponent);
        }
        let criterion = if params.exponent == T::ONE {
            Criterion::Linear
        } else if params.exponent == T::ONE + T::ONE {
            Criterion::Quadratic
        } else {
            Criterion::Power(params.exponent)
        };
        let ratio = params.shear_to_normal_strength();
        let margin = T::ONE + T::from_f64(MIN_SOFTENING);
        let two = T::ONE + T::ONE;
        // Why the two pure modes suffice (gamma >= 1): with x = beta^2,
        // delta_c/delta_m^0 = 2 (ds0^2 + x d10^2) / (d10^2 ds0^2 N(x)),
        // N(x) = ((K1/G1c)^g + (x K2/Gsc)^g)^(1/g) <= K1/G1c + x K2/Gsc
        // (Minkowski, g >= 1). The bound is a ratio of two linear
        // functions of x, hence monotone, and equals the exact ratio at
        // x = 0 and x -> infinity: the ratio is never below the smaller
        // of its pure mode I and pure shear values.
        // Mode I: delta_c/delta_1^0 = 2 G1c K1 / s^2 >= 1 + margin.
        let limit_normal = (two * params.normal_toughness * params.normal_stiffness / margin).sqrt();
        // Shear: 2 Gsc K2 / (s ratio)^2 >= 1 + margin.
        let limit_shear = (two * params.shear_toughness * params.shear_stiffness / margin).sqrt() / ratio;
        let strength_limit = limit_normal.min(limit_shear);
        let normal = |x: T| x.is_finite() && x.to_f64().abs() >= f64::from(f32::MIN_POSITIVE);
        let inv_k1 = T::ONE / params.normal_stiffness;
        let shear_onset_per_strength = ratio / params.shear_stiffness;
        let k1_over_g1 = params.normal_stiffness / params.normal_toughness;
        let k2_over_gs = params.shear_stiffness / params.shear_toughness;
        let mode_ratio = (shear_onset_per_strength / inv_k1).to_f64();
        let min_strength = strength_limit * T::from_f64(MIN_STRENGTH_FRACTION);
        let derived = [
            inv_k1,
            shear_onset_per_strength,
            k1_over_g1,
            k2_over_gs,
            strength_limit,
        ];
        if !derived.iter().all(|x| normal(*x))
            || !(MIN_MODE_RATIO..=1.0 / MIN_MODE_RATIO).contains(&mode_ratio)
            || !normal(min_strength * inv_k1)
            || !normal(min_strength * shear_onset_per_strength)
        {
            return Err(LawError::Range);
        }
        if params.normal_strength > strength_limit {
            return Err(LawError::SnapBack);
        }
        Ok(CohesiveLaw {
            params,
            softening,
            criterion,
            inv_k1,
            shear_onset_per_strength,
            k1_over_g1,
            k2_over_gs,
            strength_limit,
            min_strength,
        })
    }

    /// The parameters the law was built from.
    pub fn params(&self) -> LawParams<T> {
        self.params
    }

    /// The softening branch in use.
    pub fn softening(&self) -> Softening {
        self.softening
    }

    /// The largest admissible facet normal strength (MPa): above it the
    /// facet's final opening would not exceed its onset opening by
    /// [`MIN_SOFTENING`] in pure mode I or pure shear (a snap-back law).
    pub fn strength_limit(&self) -> T {
        self.strength_limit
    }

    /// True if `strength` lies in `[MIN_STRENGTH_FRACTION, 1] x`
    /// [`Self::strength_limit`] (so NaN is not admitted).
    #[inline]
    pub fn admits(&self, strength: T) -> bool {
        strength >= self.min_strength && strength <= self.strength_limit
    }

    /// Eq. (4): pure-mode onset openings `(delta_1^0, delta_s^0)` of a facet
    /// of normal strength `s`: `delta_1^0 = s/K1`, `delta_s^0 = s (tau_0/sigma_0)/K2`.
    #[inline(always)]
    pub fn pure_onsets(&self, strength: T) -> (T, T) {
        (strength * self.inv_k1, strength * self.shear_onset_per_strength)
    }

    /// Eq. (3): mixed-mode onset opening `delta_m^0` for the direction with
    /// normal and shear direction cosines `(n, m)`, `n^2 + m^2 = 1`, `n >= 0`:
    /// `delta_m^0 = d1 ds sqrt((1 + beta^2)/(ds^2 + beta^2 d1^2))` with
    /// `beta = m/n`, written without the division so that pure shear
    /// (`n = 0`, beta = infinity) gives `delta_s^0`.
    #[inline(always)]
    fn onset_dir(d1: T, ds: T, n: T, m: T) -> T {
        // Scaled by the larger onset; `new` bounds their ratio, so the
        // denominator is at least MIN_MODE_RATIO.
        let big = d1.max(ds);
        let (a, b) = (d1 / big, ds / big);
        big * (a * b / (b * b * n * n + a * a * m * m).sqrt())
    }

    /// Eq. (5) with linear softening: final opening `delta_c` for direction
    /// cosines `(n, m)` and onset `dm0`:
    /// `delta_c = 2 (1+beta^2) / (dm0 [(K1/G1c)^g + (beta^2 K2/Gsc)^g]^(1/g))`,
    /// multiplied through by `n^2` so that it holds for every beta in
    /// [0, infinity].
    #[inline(always)]
    fn final_dir(&self, dm0: T, n: T, m: T) -> T {
        let a = n * n * self.k1_over_g1;
        let b = m * m * self.k2_over_gs;
        let norm = match self.criterion {
            Criterion::Linear => a + b,
            Criterion::Quadratic => (a * a + b * b).sqrt(),
            Criterion::Power(g) => {
                let big = a.max(b);
                let (ra, rb) = (a / big, b / big);
                big * (ra.powf(g) + rb.powf(g)).powf(T::ONE / g)
            }
        };
        (T::ONE + T::ONE) / (dm0 * norm)
    }

    /// Direction cosines `(n, m)` of an opening and its effective opening,
    /// `delta_e = sqrt(<d1>^2 + d2^2 + d3^2)` (Macaulay bracket on d1).
    #[inline(always)]
    fn direction(opening: &Opening<T>) -> (T, T, T) {
        let dn = opening.normal.max(T::ZERO);
        let (s1, s2) = (opening.shear1, opening.shear2);
        let abs = |x: T| if x < T::ZERO { -x } else { x };
        // Scale by the largest component first: no overflow or underflow
        // of the squares for any finite opening.
        let big = dn.max(abs(s1)).max(abs(s2));
        if big > T::ZERO {
            let (rn, r1, r2) = (dn / big, s1 / big, s2 / big);
            let rs = (r1 * r1 + r2 * r2).sqrt();
            let r = (rn * rn + rs * rs).sqrt();
            (rn / r, rs / r, big * r)
        } else {
            (T::ONE, T::ZERO, T::ZERO)
        }
    }

    /// Eqs. (3)-(4): mixed-mode onset opening of a facet of normal strength
    /// `strength` under the mode mix of `opening` (pure mode I if the
    /// opening is zero; pure shear if `d1 <= 0`).
    pub fn onset_opening(&self, strength: T, opening: &Opening<T>) -> T {
        let (d1, ds) = self.pure_onsets(strength);
        let (n, m, _) = Self::direction(opening);
        Self::onset_dir(d1, ds, n, m)
    }

    /// Eq. (5): final opening `delta_c` of a facet of normal strength
    /// `strength` under the mode mix of `opening`, for linear softening.
    pub fn final_opening(&self, strength: T, opening: &Opening<T>) -> T {
        let (d1, ds) = self.pure_onsets(strength);
        let (n, m, _) = Self::direction(opening);
        self.final_dir(Self::onset_dir(d1, ds, n, m), n, m)
    }

    /// Eq. (2): damage at largest effective opening `dmax` for onset `dm0`
    /// and final opening `dc`, with the law's softening branch.
    #[inline(always)]
    fn damage_at(&self, dmax: T, dm0: T, dc: T) -> T {
        if dmax <= dm0 {
            T::ZERO
        } else if dmax >= dc {
            T::ONE
        } else {
            match self.softening {
                Softening::Linear => dc * (dmax - dm0) / (dmax * (dc - dm0)),
                Softening::PrintedEq2 => (dmax - dm0) / (dc - dm0),
            }
        }
    }

    /// Effective opening on the radial softening envelope at damage `d`:
    /// the inverse of [`Self::damage_at`].
    #[inline(always)]
    fn envelope_opening(&self, d: T, dm0: T, dc: T) -> T {
        match self.softening {
            Softening::Linear => dc * dm0 / (dc - d * (dc - dm0)),
            Softening::PrintedEq2 => dm0 + d * (dc - dm0),
        }
    }

    /// Eq. (6) along the envelope: `integral of delta^2 dD` between the
    /// envelope openings `lo` and `hi` (the dissipation per unit effective
    /// stiffness, times 2).
    #[inline(always)]
    fn envelope_integral(&self, lo: T, hi: T, dm0: T, dc: T) -> T {
        match self.softening {
            Softening::Linear => dc * dm0 * (hi - lo) / (dc - dm0),
            Softening::PrintedEq2 => {
                let three = T::ONE + T::ONE + T::ONE;
                (hi * hi * hi - lo * lo * lo) / (three * (dc - dm0))
            }
        }
    }

    /// Eq. (1) with the Macaulay split: `t = (1-D) K delta`, except that a
    /// closing normal opening carries the undamaged contact traction `K1 d1`.
    #[inline(always)]
    fn traction_at(&self, damage: T, opening: &Opening<T>) -> Traction<T> {
        let keep = T::ONE - damage;
        let k1 = self.params.normal_stiffness;
        let k2 = self.params.shear_stiffness;
        let dn = opening.normal;
        Traction {
            // (keep * K) first: a failed point gives 0, never 0 * inf.
            normal: if dn > T::ZERO { (keep * k1) * dn } else { k1 * dn },
            shear1: (keep * k2) * opening.shear1,
            shear2: (keep * k2) * opening.shear2,
        }
    }

    /// Eqs. (1)-(6): integrates one point from `old` to the opening
    /// `opening` for a facet of normal strength `strength` (MPa).
    ///
    /// Damage (Eq. 2, linear softening by default) is driven by the
    /// largest effective opening and never decreases; the onset (Eqs. 3-4)
    /// and final opening (Eq. 5) use the current mode mix. The dissipated
    /// energy grows by `Y dD` (`Y = (K1 <d1>^2 + K2 |d_s|^2)/2`): the part
    /// of the growth due to a change of mode mix at the current opening,
    /// the part due to a larger opening integrated exactly along the radial
    /// envelope, so proportional loading dissipates exactly the Eq. (5)
    /// toughness whatever the step size.
    ///
    /// Non-finite openings and inadmissible strengths leave the state
    /// unchanged, return zero traction and are reported in `status`.
    #[inline]
    pub fn update(&self, strength: T, old: &CohesiveState<T>, opening: &Opening<T>) -> Update<T> {
        let (d1, ds) = self.pure_onsets(strength);
        let onset_min = d1.min(ds);
        // Fast path: an undamaged point of admissible strength below the
        // smallest possible onset (Eq. 3 lies between delta_1^0 and
        // delta_s^0) stays elastic. NaN or infinite openings fail the
        // comparison and reach the checks below (the normal explicitly:
        // the Macaulay bracket would turn a NaN into 0); so do huge
        // openings whose square overflows.
        let dn = opening.normal.max(T::ZERO);
        let de2 = dn * dn + opening.shear1 * opening.shear1 + opening.shear2 * opening.shear2;
        if de2 < onset_min * onset_min
            && opening.normal.is_finite()
            && old.damage <= T::ZERO
            && old.max_opening < onset_min
            && strength <= self.strength_limit
            && strength >= self.min_strength
        {
            return Update {
                traction: self.traction_at(T::ZERO, opening),
                state: CohesiveState {
                    max_opening: old.max_opening.max(de2.sqrt()),
                    ..*old
                },
                status: PointStatus::Ok,
            };
        }
        let finite = opening.normal.is_finite() && opening.shear1.is_finite() && opening.shear2.is_finite();
        if !finite {
            return Update {
                traction: Traction::default(),
                state: *old,
                status: PointStatus::NonFinite,
            };
        }
        if !self.admits(strength) {
            return Update {
                traction: Traction::default(),
                state: *old,
                status: PointStatus::InvalidStrength,
            };
        }
        let (n, m, de) = Self::direction(opening);
        let dmax = old.max_opening.max(de);
        let mut state = CohesiveState {
            max_opening: dmax,
            ..*old
        };
        if de > T::ZERO {
            let dm0 = Self::onset_dir(d1, ds, n, m);
            let dc = self.final_dir(dm0, n, m);
            let trial = self.damage_at(dmax, dm0, dc);
            if trial > old.damage {
                // Split the damage growth in two. (a) A change of mode mix
                // at the old largest opening, at about constant opening:
                // it dissipates Y dD with Y = (K1 <d1>^2 + K2 |d_s|^2)/2 at
                // the current opening. (b) Growth of delta_max along the
                // current direction: Eq. (6) integrated exactly along the
                // radial envelope, scaled to the current opening, so that
                // proportional loading dissipates exactly the Eq. (5)
                // toughness whatever the step size.
                let k_eff = n * n * self.params.normal_stiffness + m * m * self.params.shear_stiffness;
                let mid = self
                    .damage_at(old.max_opening, dm0, dc)
                    .max(old.damage)
                    .min(trial);
                let mode_change = T::HALF * k_eff * de * de * (mid - old.damage);
                let lo = self.envelope_opening(mid, dm0, dc);
                let hi = self.envelope_opening(trial, dm0, dc);
                let scale = if de < dmax { de / dmax } else { T::ONE };
                let radial = T::HALF * k_eff * scale * scale * self.envelope_integral(lo, hi, dm0, dc);
                state.damage = trial;
                state.dissipated += (mode_change + radial).max(T::ZERO);
            }
        }
        Update {
            traction: self.traction_at(state.damage, opening),
            state,
            status: PointStatus::Ok,
        }
    }

    /// Recoverable (elastic) energy per unit area stored at `opening` with
    /// damage `damage`: `((1-D)(K1 <d1>^2 + K2 |d_s|^2) + K1 <-d1>^2)/2` (N/mm).
    pub fn recoverable_energy(&self, damage: T, opening: &Opening<T>) -> T {
        let k1 = self.params.normal_stiffness;
        let k2 = self.params.shear_stiffness;
        let dn = opening.normal;
        let shear = opening.shear1 * opening.shear1 + opening.shear2 * opening.shear2;
        let (open, closed) = if dn > T::ZERO {
            (dn * dn, T::ZERO)
        } else {
            (T::ZERO, dn * dn)
        };
        T::HALF * ((T::ONE - damage) * (k1 * open + k2 * shear) + k1 * closed)
    }

    /// Eqs. (5)-(6): the toughness `G1 + Gs` dissipated by a facet of
    /// strength `strength` under proportional loading in the mode mix of
    /// `opening`, `(K1 n^2 + K2 m^2) dm0 dc / 2` (linear softening).
    pub fn mixed_toughness(&self, strength: T, opening: &Opening<T>) -> T {
        let (d1, ds) = self.pure_onsets(strength);
        let (n, m, _) = Self::direction(opening);
        let dm0 = Self::onset_dir(d1, ds, n, m);
        let dc = self.final_dir(dm0, n, m);
        let k_eff = n * n * self.params.normal_stiffness + m * m * self.params.shear_stiffness;
        T::HALF * k_eff * dm0 * dc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> CohesiveLaw<f64> {
        CohesiveLaw::new(LawParams::PAPER, Softening::Linear).unwrap()
    }

    fn normal(d: f64) -> Opening<f64> {
        Opening {
            normal: d,
            shear1: 0.0,
            shear2: 0.0,
        }
    }

    /// Loads monotonically along `dir` (unit) up to `end` in `n` steps and
    /// returns the final state and the peak traction magnitude.
    fn load(law: &CohesiveLaw<f64>, s: f64, dir: [f64; 3], end: f64, n: usize) -> (CohesiveState<f64>, f64) {
        let mut st = CohesiveState::default();
        let mut peak: f64 = 0.0;
        for i in 1..=n {
            let d = end * i as f64 / n as f64;
            let o = Opening {
                normal: d * dir[0],
                shear1: d * dir[1],
                shear2: d * dir[2],
            };
            let up = law.update(s, &st, &o);
            assert_eq!(up.status, PointStatus::Ok);
            st = up.state;
            let t = up.traction;
            peak = peak.max((t.normal * t.normal + t.shear1 * t.shear1 + t.shear2 * t.shear2).sqrt());
        }
        (st, peak)
    }

    #[test]
    fn mode_i_to_failure_works() {
        let law = paper();
        let d0 = 440.0 / 4.6e7;
        let dc = 2.0 * 0.04 / 440.0;
        assert!((law.onset_opening(440.0, &normal(1.0)) - d0).abs() < 1e-18);
        assert!((law.final_opening(440.0, &normal(1.0)) - dc).abs() < 1e-17);
        // Peak traction sigma_0 exactly at the onset opening.
        let at_onset = law.update(440.0, &CohesiveState::default(), &normal(d0));
        assert!((at_onset.traction.normal - 440.0).abs() < 1e-9);
        assert_eq!(at_onset.state.damage, 0.0);
        // Zero traction at delta_c, dissipated energy G1c, for coarse and fine histories.
        for n in [3, 50, 10_000] {
            let (st, peak) = load(&law, 440.0, [1.0, 0.0, 0.0], dc, n);
            assert_eq!(st.damage, 1.0);
            assert!(peak <= 440.0 * (1.0 + 1e-12));
            assert!(
                (st.dissipated - 0.04).abs() < 1e-9 * 0.04,
                "n = {n}: {}",
                st.dissipated
            );
            let t = law.update(440.0, &st, &normal(dc)).traction;
            assert_eq!(t.normal, 0.0);
        }
    }

    #[test]
    fn unloading_follows_secant_works() {
        let law = paper();
        let dc = 2.0 * 0.04 / 440.0;
        let (st, _) = load(&law, 440.0, [1.0, 0.0, 0.0], 0.4 * dc, 100);
        let secant = (1.0 - st.damage) * 4.6e7;
        for f in [0.75, 0.5, 0.1, 0.0] {
            let o = normal(0.4 * dc * f);
            let up = law.update(440.0, &st, &o);
            assert_eq!(up.state.damage, st.damage);
            assert_eq!(up.state.dissipated, st.dissipated);
            assert!((up.traction.normal - secant * o.normal).abs() < 1e-9);
        }
        // Reloading follows the secant back to the envelope, then softens on.
        let back = law.update(440.0, &st, &normal(0.4 * dc));
        assert_eq!(back.state.damage, st.damage);
        let on = law.update(440.0, &st, &normal(0.41 * dc));
        assert!(on.state.damage > st.damage);
    }

    #[test]
    fn pure_shear_works() {
        let p = LawParams {
            shear_strength: 300.0,
            shear_toughness: 0.06,
            shear_stiffness: 3.0e7,
            ..LawParams::PAPER
        };
        let law = CohesiveLaw::new(p, Softening::Linear).unwrap();
        let ds0 = 300.0 / 3.0e7;
        let dc = 2.0 * 0.06 / 300.0;
        let dir = [0.0, 0.6, 0.8];
        let o = Opening {
            normal: 0.0,
            shear1: 0.6,
            shear2: 0.8,
        };
        assert!((law.onset_opening(440.0, &o) - ds0).abs() < 1e-18);
        assert!((law.final_opening(440.0, &o) - dc).abs() < 1e-16);
        for n in [7, 10_000] {
            let (st, peak) = load(&law, 440.0, dir, dc, n);
            assert_eq!(st.damage, 1.0);
            assert!(peak <= 300.0 * (1.0 + 1e-12));
            assert!((st.dissipated - 0.06).abs() < 1e-9 * 0.06);
        }
        // Shear with the faces pressed together is still pure shear.
        let closed = Opening { normal: -1e-5, ..o };
        assert!((law.onset_opening(440.0, &closed) - ds0).abs() < 1e-18);
    }

    #[test]
    fn reference_strengths_set_only_the_shear_ratio_works() {
        // Halving sigma_0 and tau_0 together changes nothing a point sees.
        let half = LawParams {
            normal_strength: 220.0,
            shear_strength: 220.0,
            ..LawParams::PAPER
        };
        let (a, b) = (paper(), CohesiveLaw::new(half, Softening::Linear).unwrap());
        assert_eq!(half.shear_to_normal_strength(), 1.0);
        assert_eq!(a.pure_onsets(300.0), b.pure_onsets(300.0));
        assert_eq!(a.strength_limit(), b.strength_limit());
        // Halving sigma_0 alone doubles every point's shear strength.
        let c = LawParams {
            normal_strength: 220.0,
            ..LawParams::PAPER
        };
        let c = CohesiveLaw::new(c, Softening::Linear).unwrap();
        assert_eq!(c.params().shear_to_normal_strength(), 2.0);
        assert_eq!(c.pure_onsets(300.0).0, a.pure_onsets(300.0).0);
        assert_eq!(c.pure_onsets(300.0).1, 2.0 * a.pure_onsets(300.0).1);
    }

    #[test]
    fn compression_does_not_damage_works() {
        let law = paper();
        let mut st = CohesiveState::default();
        for i in 1..100 {
            let up = law.update(440.0, &st, &normal(-1e-4 * i as f64));
            assert_eq!(up.state.damage, 0.0);
            assert!((up.traction.normal - 4.6e7 * -1e-4 * i as f64).abs() < 1e-6);
            st = up.state;
        }
        // A failed facet still carries the contact traction.
        let (failed, _) = load(&law, 440.0, [1.0, 0.0, 0.0], 1e-3, 10);
        assert!(failed.is_failed());
        let t = law.update(440.0, &failed, &normal(-1e-6)).traction;
        assert!((t.normal + 46.0).abs() < 1e-9);
    }

    #[test]
    fn printed_eq2_dissipates_6_69_g1c_works() {
        let law = CohesiveLaw::new(LawParams::PAPER, Softening::PrintedEq2).unwrap();
        let dc: f64 = 2.0 * 0.04 / 440.0;
        let d0: f64 = 440.0 / 4.6e7;
        let expected = (dc * dc + dc * d0 + d0 * d0) / (3.0 * d0 * dc);
        assert!((expected - 6.69).abs() < 5e-3, "{expected}");
        let (st, _) = load(&law, 440.0, [1.0, 0.0, 0.0], dc, 20);
        assert!((st.dissipated / 0.04 - expected).abs() < 1e-9 * expected);
    }

    #[test]
    fn new_fails_for_bad_parameters() {
        let p = LawParams::PAPER;
        let cases = [
            (
                LawParams {
                    normal_stiffness: 0.0,
                    ..p
                },
                LawError::NormalStiffness,
            ),
            (
                LawParams {
                    shear_stiffness: f64::INFINITY,
                    ..p
                },
                LawError::ShearStiffness,
            ),
            (
                LawParams {
                    normal_strength: -1.0,
                    ..p
                },
                LawError::NormalStrength,
            ),
            (
                LawParams {
                    shear_strength: f64::NAN,
                    ..p
                },
                LawError::ShearStrength,
            ),
            (
                LawParams {
                    normal_toughness: 0.0,
                    ..p
                },
                LawError::NormalToughness,
            ),
            (
                LawParams {
                    shear_toughness: -0.1,
                    ..p
                },
                LawError::ShearToughness,
            ),
            (LawParams { exponent: 0.5, ..p }, LawError::Exponent),
            // 2 G1c K1 = 3.68e6 < 2000^2: snap-back.
            (
                LawParams {
                    normal_strength: 2000.0,
                    ..p
                },
                LawError::SnapBack,
            ),
            (
                LawParams {
                    shear_toughness: 1e-4,
                    ..p
                },
                LawError::SnapBack,
            ),
        ];
        for (params, err) in cases {
            assert_eq!(CohesiveLaw::new(params, Softening::Linear).unwrap_err(), err);
        }
    }

    #[test]
    fn rejected_points_keep_state_works() {
        let law = paper();
        // From the virgin state too, where the elastic fast path applies.
        let fresh = CohesiveState::default();
        for o in [
            normal(f64::NAN),
            normal(f64::NEG_INFINITY),
            Opening {
                shear1: f64::NAN,
                ..normal(0.0)
            },
        ] {
            assert_eq!(law.update(440.0, &fresh, &o).status, PointStatus::NonFinite);
        }
        let st = CohesiveState {
            max_opening: 2e-5,
            damage: 0.3,
            dissipated: 0.01,
        };
        for o in [
            normal(f64::NAN),
            Opening {
                shear2: f64::INFINITY,
                ..normal(0.0)
            },
        ] {
            let up = law.update(440.0, &st, &o);
            assert_eq!(up.status, PointStatus::NonFinite);
            assert_eq!(up.state, st);
        }
        let limit = law.strength_limit();
        assert!((limit - (2.0 * 0.04 * 4.6e7 / (1.0 + MIN_SOFTENING)).sqrt()).abs() < 1e-9);
        for s in [0.0, -5.0, f64::NAN, limit * 1.0001] {
            let up = law.update(s, &st, &normal(1e-5));
            assert_eq!(up.status, PointStatus::InvalidStrength);
            assert_eq!(up.state, st);
        }
        assert_eq!(law.update(limit, &st, &normal(1e-5)).status, PointStatus::Ok);
    }

    #[test]
    fn f32_mode_i_works() {
        let law = CohesiveLaw::<f32>::new(LawParams::PAPER.cast(), Softening::Linear).unwrap();
        let dc = 2.0f32 * 0.04 / 440.0;
        let mut st = CohesiveState::default();
        for i in 1..=1000 {
            let o = Opening {
                normal: dc * i as f32 / 1000.0,
                shear1: 0.0,
                shear2: 0.0,
            };
            st = law.update(440.0, &st, &o).state;
        }
        assert!(st.is_failed());
        assert!((st.dissipated - 0.04).abs() < 1e-5);
    }
}
