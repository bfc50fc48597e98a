//! The six-node cohesive facet element through the C ABI: one facet per
//! call, its inputs and outputs in two plain structs.

use nalgebra::{Point3, Vector3};

use super::c_types::{HfdemLawF32, HfdemLawF64};
use super::props::load_law;
use super::{HFDEM_FAILED, HFDEM_OK, HFDEM_UNRELIABLE};
use crate::element::{FacetNodes, Rule, facet};
use crate::law::{CohesiveState, PointStatus};
use crate::real::Real;

/// Rule code of [`hfdem_facet_f64`]: nodal (Newton-Cotes) points at the
/// node pairs.
pub const HFDEM_RULE_NODAL: i32 = 0;
/// Rule code of [`hfdem_facet_f64`]: the 3-point Gauss rule.
pub const HFDEM_RULE_GAUSS: i32 = 1;

/// One facet's inputs in double precision: node pairs 0, 1, 2 run
/// counter-clockwise seen from side B (the normal points from A to B).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HfdemFacetInF64 {
    /// Reference positions of node pairs 0, 1, 2 (mm): x, y, z of each.
    pub reference: [f64; 9],
    /// Displacements of nodes a0, a1, a2, b0, b1, b2 (mm): x, y, z of each.
    pub displacement: [f64; 18],
    /// Start-of-step state of points 0, 1, 2: delta_max (mm), D, G (N/mm)
    /// of each.
    pub state: [f64; 9],
    /// The facet's normal strength (MPa).
    pub strength: f64,
    /// Factor on both penalties (1: the law's own).
    pub scale: f64,
}

/// One facet's outputs in double precision.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HfdemFacetOutF64 {
    /// Internal (resisting) forces on a0, a1, a2, b0, b1, b2 (N), global.
    pub force: [f64; 18],
    /// Local tractions of points 0, 1, 2 (MPa): normal, shear 1, shear 2.
    pub traction: [f64; 9],
    /// End-of-step state of points 0, 1, 2 (as the input's).
    pub state: [f64; 9],
    /// Rows: the unit normal and the two unit tangents of the current
    /// mid-surface.
    pub frame: [f64; 9],
    /// Energy dissipated by the facet so far (N mm).
    pub dissipated: f64,
    /// Recoverable energy stored in the facet (N mm).
    pub recoverable: f64,
    /// Stiffness (N/mm) of the spring between a node and its partner that
    /// bounds the facet's next step: node pair masses m_a, m_b (t) are
    /// stable for `dt <= 2 sqrt(m_a m_b / ((m_a + m_b) pair_stiffness))`.
    pub pair_stiffness: f64,
    /// Reference area (mm^2).
    pub area: f64,
    /// Points rejected (non-finite opening or inadmissible strength):
    /// their state kept, no traction.
    pub n_rejected: i32,
    /// Zero.
    pub reserved: i32,
}

/// Single-precision twin of [`HfdemFacetInF64`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HfdemFacetInF32 {
    /// As [`HfdemFacetInF64::reference`].
    pub reference: [f32; 9],
    /// As [`HfdemFacetInF64::displacement`].
    pub displacement: [f32; 18],
    /// As [`HfdemFacetInF64::state`].
    pub state: [f32; 9],
    /// As [`HfdemFacetInF64::strength`].
    pub strength: f32,
    /// As [`HfdemFacetInF64::scale`].
    pub scale: f32,
}

/// Single-precision twin of [`HfdemFacetOutF64`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HfdemFacetOutF32 {
    /// As [`HfdemFacetOutF64::force`].
    pub force: [f32; 18],
    /// As [`HfdemFacetOutF64::traction`].
    pub traction: [f32; 9],
    /// As [`HfdemFacetOutF64::state`].
    pub state: [f32; 9],
    /// As [`HfdemFacetOutF64::frame`].
    pub frame: [f32; 9],
    /// As [`HfdemFacetOutF64::dissipated`].
    pub dissipated: f32,
    /// As [`HfdemFacetOutF64::recoverable`].
    pub recoverable: f32,
    /// As [`HfdemFacetOutF64::pair_stiffness`].
    pub pair_stiffness: f32,
    /// As [`HfdemFacetOutF64::area`].
    pub area: f32,
    /// As [`HfdemFacetOutF64::n_rejected`].
    pub n_rejected: i32,
    /// Zero.
    pub reserved: i32,
}

/// The flat arrays of one precision's structs.
struct Flat<T> {
    force: [T; 18],
    traction: [T; 9],
    state: [T; 9],
    frame: [T; 9],
    scalars: [T; 4],
    n_rejected: i32,
}

fn run<T: Real + nalgebra::Scalar>(
    law: &crate::CohesiveLaw<T>,
    rule: Rule,
    reference: &[T; 9],
    displacement: &[T; 18],
    state: &[T; 9],
    strength: T,
    scale: T,
) -> Flat<T> {
    let nodes = FacetNodes {
        reference: [0, 1, 2]
            .map(|k| Point3::new(reference[3 * k], reference[3 * k + 1], reference[3 * k + 2])),
        displacement: [0, 1, 2, 3, 4, 5].map(|k| {
            Vector3::new(
                displacement[3 * k],
                displacement[3 * k + 1],
                displacement[3 * k + 2],
            )
        }),
    };
    let old = [0, 1, 2].map(|p| CohesiveState {
        max_opening: state[3 * p],
        damage: state[3 * p + 1],
        dissipated: state[3 * p + 2],
    });
    let r = facet(law, rule, &nodes, &old, strength, scale);
    let mut flat = Flat {
        force: [T::ZERO; 18],
        traction: [T::ZERO; 9],
        state: [T::ZERO; 9],
        frame: [T::ZERO; 9],
        scalars: [r.dissipated, r.recoverable, r.pair_stiffness, r.area],
        n_rejected: r.status.iter().filter(|s| **s != PointStatus::Ok).count() as i32,
    };
    for k in 0..6 {
        for i in 0..3 {
            flat.force[3 * k + i] = r.force[k][i];
        }
    }
    for p in 0..3 {
        let t = r.traction[p];
        flat.traction[3 * p..3 * p + 3].copy_from_slice(&[t.normal, t.shear1, t.shear2]);
        let s = r.state[p];
        flat.state[3 * p..3 * p + 3].copy_from_slice(&[s.max_opening, s.damage, s.dissipated]);
        for i in 0..3 {
            flat.frame[3 * p + i] = r.frame[(p, i)];
        }
    }
    flat
}

fn rule_of(code: i32) -> Option<Rule> {
    match code {
        HFDEM_RULE_NODAL => Some(Rule::Nodal),
        HFDEM_RULE_GAUSS => Some(Rule::Gauss),
        _ => None,
    }
}

/// The C structs of one precision: what a facet call reads (`Self`) and
/// writes ([`FacetIo::Out`]).
trait FacetIo: Copy {
    /// The scalar type.
    type Real: Real + nalgebra::Scalar;
    /// The output struct.
    type Out;
    /// Reference coordinates, displacements, states, strength and scale.
    #[allow(clippy::type_complexity)]
    fn parts(
        &self,
    ) -> (
        &[Self::Real; 9],
        &[Self::Real; 18],
        &[Self::Real; 9],
        Self::Real,
        Self::Real,
    );
    /// The output struct of a result.
    fn output(f: Flat<Self::Real>) -> Self::Out;
}

macro_rules! facet_io {
    ($input:ty, $out:ident, $real:ty) => {
        impl FacetIo for $input {
            type Real = $real;
            type Out = $out;
            fn parts(&self) -> (&[$real; 9], &[$real; 18], &[$real; 9], $real, $real) {
                (
                    &self.reference,
                    &self.displacement,
                    &self.state,
                    self.strength,
                    self.scale,
                )
            }
            fn output(f: Flat<$real>) -> $out {
                let [dissipated, recoverable, pair_stiffness, area] = f.scalars;
                $out {
                    force: f.force,
                    traction: f.traction,
                    state: f.state,
                    frame: f.frame,
                    dissipated,
                    recoverable,
                    pair_stiffness,
                    area,
                    n_rejected: f.n_rejected,
                    reserved: 0,
                }
            }
        }
    };
}

facet_io!(HfdemFacetInF64, HfdemFacetOutF64, f64);
facet_io!(HfdemFacetInF32, HfdemFacetOutF32, f32);

/// The body of [`hfdem_facet_f64`] and [`hfdem_facet_f32`].
///
/// # Safety
/// As [`hfdem_facet_f64`].
unsafe fn facet_call<L: Copy, I: FacetIo>(
    law: *const L,
    parts: fn(&L) -> ([I::Real; 8], u32),
    rule: i32,
    input: *const I,
    out: *mut I::Out,
) -> i32 {
    // SAFETY: the caller guarantees `law` is null or readable.
    let Ok(law) = (unsafe { load_law(law, parts) }) else {
        return HFDEM_FAILED;
    };
    let Some(rule) = rule_of(rule) else {
        return HFDEM_FAILED;
    };
    if input.is_null() || out.is_null() || !input.is_aligned() || !out.is_aligned() {
        return HFDEM_FAILED;
    }
    // SAFETY: non-null and aligned; the caller guarantees it is readable.
    let i = unsafe { input.read() };
    let (reference, displacement, state, strength, scale) = i.parts();
    let f = run(&law, rule, reference, displacement, state, strength, scale);
    let rejected = f.n_rejected;
    // SAFETY: non-null and aligned; the caller guarantees it is writable.
    unsafe { out.write(I::output(f)) };
    if rejected > 0 { HFDEM_UNRELIABLE } else { HFDEM_OK }
}

/// Eqs. (1)-(6) on one six-node cohesive facet (COH3D6-like): the jumps of
/// its three node pairs, the frame of the current mid-surface, the rule's
/// three points (`rule`: [`HFDEM_RULE_NODAL`] or [`HFDEM_RULE_GAUSS`]),
/// the law at each (penalties times `scale`), and the node forces,
/// tractions, new states, energies and stable-step stiffness in `out`;
/// bit for bit the Rust `hfdem_kernel::element::facet`.
///
/// Returns [`HFDEM_OK`]; [`HFDEM_UNRELIABLE`] if some points were rejected
/// (`out.n_rejected`; their state kept, no traction); [`HFDEM_FAILED`]
/// with `out` untouched if `law`, `input` or `out` is null or misaligned,
/// the law was not filled by `hfdem_law_init_f64` (or was changed since),
/// or `rule` is not a rule code. `out` may not overlap `input`.
///
/// # Safety
/// `law` and `input` must be null or readable, `out` null or writable,
/// for one struct each.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_facet_f64(
    law: *const HfdemLawF64,
    rule: i32,
    input: *const HfdemFacetInF64,
    out: *mut HfdemFacetOutF64,
) -> i32 {
    // SAFETY: the caller's guarantees, passed on.
    unsafe { facet_call(law, |l| (l.props, l.tag), rule, input, out) }
}

/// Single-precision twin of [`hfdem_facet_f64`].
///
/// # Safety
/// As [`hfdem_facet_f64`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_facet_f32(
    law: *const HfdemLawF32,
    rule: i32,
    input: *const HfdemFacetInF32,
    out: *mut HfdemFacetOutF32,
) -> i32 {
    // SAFETY: the caller's guarantees, passed on.
    unsafe { facet_call(law, |l| (l.props, l.tag), rule, input, out) }
}
