//! Fuzz target: the C-facing block path (`hfdem_law_init_*`,
//! `hfdem_integrate_*`) with arbitrary properties, array layouts, strides,
//! null and misaligned pointers, and values.
//!
//! Invariants (any violation panics):
//! - no crash, and no write outside the described arrays: every array lives
//!   in its own buffer between guard regions, and every element that the
//!   layout does not address (guards and gaps between strided elements)
//!   keeps its sentinel;
//! - a refused call (`HFDEM_FAILED`) writes nothing at all, and is refused
//!   exactly when the harness expects it (bad law, null required array,
//!   overflowing extent, misaligned pointer);
//! - otherwise every point equals `CohesiveLaw::update` bit for bit, also
//!   when the state is updated in place, and the status and report agree
//!   with the per-point outcomes;
//! - the error message is NUL-terminated inside its buffer.
//!
//! `cargo fuzz run capi_block`; on stable,
//! `tests/tests/capi_fuzz_replay.rs` includes this file and runs
//! [`check`] on seeded random inputs.
// A cargo-fuzz target everywhere except when `tests/tests/capi_fuzz_replay.rs`
// includes this file as a module of its test crate (`cfg(test)`).
#![cfg_attr(not(test), no_main)]

use core::ffi::c_char;

use hfdem_capi::{
    HFDEM_FAILED, HFDEM_OK, HFDEM_UNRELIABLE, HfdemBlockF32, HfdemBlockF64, HfdemInF32, HfdemInF64,
    HfdemLawF32, HfdemLawF64, HfdemOutF32, HfdemOutF64, HfdemOutI32, HfdemReport, hfdem_integrate_f32,
    hfdem_integrate_f64, hfdem_law_init_f32, hfdem_law_init_f64,
};
use hfdem_kernel::{CohesiveLaw, CohesiveState, LawParams, MixedMode, Opening, PointStatus, Real, Softening};

#[cfg(not(test))]
libfuzzer_sys::fuzz_target!(|data: &[u8]| check(data));

/// Elements of sentinel on each side of every array.
const GUARD: usize = 8;
/// Largest block decoded.
const MAX_N: usize = 12;

/// A little-endian reader that yields zeros once the input is exhausted.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((b, rest)) => {
                self.0 = rest;
                *b
            }
            None => 0,
        }
    }
    fn u64(&mut self) -> u64 {
        (0..8).fold(0, |acc, i| acc | (u64::from(self.u8()) << (8 * i)))
    }
    /// A value near `typical` (factor 2^-8..2^8) or, one time in eight, raw bits.
    fn around(&mut self, typical: f64) -> f64 {
        let mode = self.u8();
        if mode & 7 == 0 {
            f64::from_bits(self.u64())
        } else {
            typical
                * 2f64.powf((f64::from(self.u8()) - 128.0) / 16.0)
                * if mode & 0x80 != 0 { -1.0 } else { 1.0 }
        }
    }
    /// A stride: small, zero, or (rarely) huge.
    fn stride(&mut self, natural: usize) -> usize {
        match self.u8() {
            0..=179 => natural,
            180..=249 => usize::from(self.u8() % 9),
            250..=252 => usize::MAX / (usize::from(self.u8() % 4) + 1),
            // Extents that overflow the address space (must be refused); no
            // stride in between, since an in-range extent larger than the
            // buffer would be the caller's bug, not the library's.
            _ => usize::MAX >> (self.u8() % 3),
        }
    }
}

/// The scalar types of the C ABI, with their entry points.
trait Prec: Real {
    type Law: Copy;
    type Block;
    fn bits(self) -> u64;
    fn from_bits64(bits: u64) -> Self;
    fn init(law: *mut Self::Law, props: *const Self, nprops: i32, msg: *mut c_char, len: usize) -> i32;
    fn integrate(law: *const Self::Law, block: *const Self::Block, report: *mut HfdemReport) -> i32;
    fn law_parts(law: &mut Self::Law) -> (&mut [Self; 8], &mut u32);
    fn sentinel_law() -> Self::Law;
    fn block(n: usize, a: [Arr<Self>; 8], failed: HfdemOutI32) -> Self::Block;
}

/// A pointer and strides, precision-generic.
#[derive(Clone, Copy)]
struct Arr<T> {
    data: *mut T,
    point: usize,
    comp: usize,
}

macro_rules! prec {
    ($t:ty, $law:ident, $block:ident, $in:ident, $out:ident, $init:ident, $integrate:ident, $to:expr, $from:expr) => {
        impl Prec for $t {
            type Law = $law;
            type Block = $block;
            fn bits(self) -> u64 {
                $to(self)
            }
            fn from_bits64(bits: u64) -> Self {
                $from(bits)
            }
            fn init(law: *mut $law, props: *const $t, nprops: i32, msg: *mut c_char, len: usize) -> i32 {
                // SAFETY: the harness passes buffers of the stated sizes (or null).
                unsafe { $init(law, props, nprops, msg, len) }
            }
            fn integrate(law: *const $law, block: *const $block, report: *mut HfdemReport) -> i32 {
                // SAFETY: every array of the block is valid for its layout or expected to be refused.
                unsafe { $integrate(law, block, report) }
            }
            fn law_parts(law: &mut $law) -> (&mut [$t; 8], &mut u32) {
                (&mut law.props, &mut law.tag)
            }
            fn sentinel_law() -> $law {
                <$law>::from_sentinel()
            }
            fn block(n: usize, a: [Arr<$t>; 8], failed: HfdemOutI32) -> $block {
                let input = |x: Arr<$t>| $in {
                    data: x.data.cast_const(),
                    point_stride: x.point,
                    comp_stride: x.comp,
                };
                let output = |x: Arr<$t>| $out {
                    data: x.data,
                    point_stride: x.point,
                    comp_stride: x.comp,
                };
                $block {
                    nblock: n,
                    strength: input(a[0]),
                    opening: input(a[1]),
                    state_old: input(a[2]),
                    state_new: output(a[3]),
                    traction: output(a[4]),
                    failed,
                    dissipated: output(a[5]),
                    dt_factor: output(a[6]),
                }
            }
        }
    };
}

trait FromSentinel {
    fn from_sentinel() -> Self;
}
impl FromSentinel for HfdemLawF64 {
    fn from_sentinel() -> Self {
        HfdemLawF64 {
            props: [f64::from_bits(SENTINEL); 8],
            tag: 0xdead_beef,
            reserved: 7,
        }
    }
}
impl FromSentinel for HfdemLawF32 {
    fn from_sentinel() -> Self {
        HfdemLawF32 {
            props: [f32::from_bits(SENTINEL as u32); 8],
            tag: 0xdead_beef,
            reserved: 7,
        }
    }
}

prec!(
    f64,
    HfdemLawF64,
    HfdemBlockF64,
    HfdemInF64,
    HfdemOutF64,
    hfdem_law_init_f64,
    hfdem_integrate_f64,
    f64::to_bits,
    f64::from_bits
);
prec!(
    f32,
    HfdemLawF32,
    HfdemBlockF32,
    HfdemInF32,
    HfdemOutF32,
    hfdem_law_init_f32,
    hfdem_integrate_f32,
    |x: f32| u64::from(x.to_bits()),
    |b: u64| f32::from_bits(b as u32)
);

/// A NaN payload no computation produces.
const SENTINEL: u64 = 0x7ff4_dead_7ff4_dead;

/// A guarded buffer for one strided array of `ncomp` components.
struct Buffer<E> {
    cells: Vec<E>,
    /// Addressed element offsets (relative to the data pointer).
    addressed: Vec<usize>,
    layout: (usize, usize),
}

impl<E: Copy> Buffer<E> {
    /// `None` when the extent overflows the address space (the call must be refused).
    fn new(n: usize, point: usize, comp: usize, ncomp: usize, fill: E) -> Option<Self> {
        let last = if n == 0 {
            0
        } else {
            (n as u128 - 1) * point as u128 + (ncomp as u128 - 1) * comp as u128
        };
        let bytes = (last + 1) * core::mem::size_of::<E>() as u128;
        if bytes > isize::MAX as u128 / 2 {
            return None;
        }
        if last > 4096 {
            // Valid but too large to allocate in a fuzz run: use a block of one point.
            return None;
        }
        let mut addressed: Vec<usize> = (0..n)
            .flat_map(|p| (0..ncomp).map(move |c| p * point + c * comp))
            .collect();
        addressed.sort_unstable();
        Some(Buffer {
            cells: vec![fill; last as usize + 1 + 2 * GUARD],
            addressed,
            layout: (point, comp),
        })
    }
    fn ptr(&mut self) -> *mut E {
        self.cells[GUARD..].as_mut_ptr()
    }
    fn at(&self, p: usize, c: usize) -> E {
        self.cells[GUARD + p * self.layout.0 + c * self.layout.1]
    }
    fn set(&mut self, p: usize, c: usize, v: E) {
        self.cells[GUARD + p * self.layout.0 + c * self.layout.1] = v;
    }
    /// True if no two addressed elements coincide.
    fn injective(&self) -> bool {
        self.addressed.windows(2).all(|w| w[0] != w[1])
    }
}

/// Checks one input; panics on a violated invariant.
pub fn check(data: &[u8]) {
    let mut bytes = Bytes(data);
    if bytes.u8() & 1 == 0 {
        run::<f64>(&mut bytes)
    } else {
        run::<f32>(&mut bytes)
    }
}

fn run<T: Prec>(b: &mut Bytes<'_>) {
    // Properties: Table 1 with perturbations, sometimes raw bits.
    let p = LawParams::PAPER;
    let typical = [p.normal_stiffness, p.shear_stiffness, 440.0, 440.0, 0.04, 0.04];
    let mut props = [T::ZERO; 8];
    for (slot, t) in props.iter_mut().zip(typical) {
        *slot = T::from_f64(if b.u8() < 240 { t } else { b.around(t) });
    }
    props[6] = T::from_f64(match b.u8() {
        0..=99 => 2.0,
        100..=149 => 1.0,
        150..=239 => 1.0 + f64::from(b.u8()) / 32.0,
        _ => b.around(1.0),
    });
    // Law options: 0 and 1 the power law (as before), 2 and 3
    // Benzeggagh-Kenane (drawn from the top of the byte range, so that
    // the earlier corpus keeps its meaning but for inputs past 250).
    props[7] = T::from_f64(match b.u8() {
        0..=179 => 0.0,
        180..=249 => 1.0,
        250 | 251 => 2.0,
        252 => 3.0,
        _ => b.around(1.0),
    });
    let nprops = if b.u8() < 240 { 8 } else { i32::from(b.u8() as i8) };
    let expected_law = {
        let flag = props[7];
        let two = T::ONE + T::ONE;
        let (softening, mixed_mode) = if flag == T::ZERO {
            (Some(Softening::Linear), MixedMode::PowerLaw)
        } else if flag == T::ONE {
            (Some(Softening::PrintedEq2), MixedMode::PowerLaw)
        } else if flag == two {
            (Some(Softening::Linear), MixedMode::BenzeggaghKenane)
        } else if flag == two + T::ONE {
            (Some(Softening::PrintedEq2), MixedMode::BenzeggaghKenane)
        } else {
            (None, MixedMode::PowerLaw)
        };
        let params = LawParams {
            normal_stiffness: props[0],
            shear_stiffness: props[1],
            normal_strength: props[2],
            shear_strength: props[3],
            normal_toughness: props[4],
            shear_toughness: props[5],
            exponent: props[6],
            mixed_mode,
        };
        softening
            .and_then(|s| CohesiveLaw::new(params, s).ok())
            .filter(|_| nprops == 8)
    };

    // Law initialisation, with a guarded message buffer.
    let msg_len = usize::from(b.u8() % 80);
    let mut msg = vec![0x55u8 as c_char; msg_len + GUARD];
    let mut law = T::sentinel_law();
    let mut copy = law;
    let before = T::law_parts(&mut copy).0.map(T::bits);
    let status = T::init(&mut law, props.as_ptr(), nprops, msg.as_mut_ptr(), msg_len);
    assert!(
        msg[msg_len..].iter().all(|&c| c == 0x55u8 as c_char),
        "message written past its buffer"
    );
    if msg_len > 0 {
        assert!(msg[..msg_len].contains(&0), "message not NUL-terminated");
    }
    match &expected_law {
        Some(_) => assert_eq!(status, HFDEM_OK, "valid properties rejected"),
        None => {
            assert_eq!(status, HFDEM_FAILED, "invalid properties accepted");
            assert_eq!(
                T::law_parts(&mut law).0.map(T::bits),
                before,
                "failed init wrote the law"
            );
            if msg_len > 1 {
                assert!(msg[0] != 0, "failure without a message");
            }
        }
    }
    // Sometimes tamper with the law after initialisation.
    let mut law_ok = expected_law.is_some();
    match b.u8() {
        0..=5 => {
            *T::law_parts(&mut law).1 ^= 1;
            law_ok = false;
        }
        6..=11 => {
            T::law_parts(&mut law).0[0] = T::from_f64(-1.0);
            law_ok = false;
        }
        _ => {}
    }

    // The block layout.
    let n = usize::from(b.u8()) % (MAX_N + 1);
    let in_place = b.u8() < 64;
    let mut layouts = [(0usize, 0usize, 1usize); 8];
    let ncomp = [1, 3, 3, 3, 3, 1, 1, 1];
    for (k, slot) in layouts.iter_mut().enumerate() {
        let (pn, cn) = if b.u8() < 128 {
            (ncomp[k], 1)
        } else {
            (1, n.max(1))
        };
        *slot = (
            b.stride(pn),
            if ncomp[k] > 1 { b.stride(cn) } else { 0 },
            ncomp[k],
        );
    }
    if in_place {
        layouts[3] = layouts[2];
    }
    let nulls = b.u8();
    let null_of = |k: usize| nulls < 24 && usize::from(nulls) % 8 == k;
    let misaligned = if b.u8() < 6 {
        Some(usize::from(b.u8()) % 8)
    } else {
        None
    };

    let fill = T::from_bits64(SENTINEL);
    let mut bufs: Vec<Option<Buffer<T>>> = Vec::new();
    for (k, &(ps, cs, nc)) in layouts.iter().enumerate().take(7) {
        bufs.push(if k == 3 && in_place {
            None
        } else {
            Buffer::new(n, ps, cs, nc, fill)
        });
    }
    let mut failed_buf = Buffer::<i32>::new(n, layouts[7].0, 0, 1, 0x5a5a_5a5a);
    // Overflowing or oversized extents: a small real buffer, and expect the
    // refusal only where the extent truly overflows.
    let mut overflow = false;
    let mut tiny: Vec<T> = vec![fill; 16];
    let mut tiny_flags: Vec<i32> = vec![0x5a5a_5a5a; 16];
    let mut arrays = [Arr {
        data: core::ptr::null_mut::<T>(),
        point: 0,
        comp: 0,
    }; 8];
    for k in 0..7 {
        let (ps, cs, nc) = layouts[k];
        let extent_ok = Buffer::<T>::new(n, ps, cs, nc, fill).is_some();
        let real_overflow = n > 0 && !fits::<T>(n, ps, cs, nc);
        if !extent_ok && !real_overflow && n > 0 {
            // Valid but too big to allocate: skip this input.
            return;
        }
        overflow |= real_overflow && !(k >= 5 && null_of(k));
        let data = if k == 3 && in_place {
            arrays[2].data
        } else if let Some(buf) = bufs[k].as_mut() {
            buf.ptr()
        } else {
            tiny[GUARD..].as_mut_ptr()
        };
        arrays[k] = Arr {
            data,
            point: ps,
            comp: cs,
        };
    }
    if n > 0 && !null_of(7) && !fits::<i32>(n, layouts[7].0, 0, 1) {
        overflow = true;
    }
    // Values: strengths near 440 (sometimes inadmissible), openings around
    // the onset, old states from a plausible history or raw.
    for p in 0..n {
        let strength = T::from_f64(b.around(440.0));
        if let Some(buf) = bufs[0].as_mut() {
            buf.set(p, 0, strength);
        }
        for c in 0..3 {
            let o = T::from_f64(b.around(2e-5));
            if let Some(buf) = bufs[1].as_mut() {
                buf.set(p, c, o);
            }
        }
        let state = [
            b.around(1e-5).abs(),
            (f64::from(b.u8()) / 255.0),
            b.around(0.01).abs(),
        ];
        if let Some(buf) = bufs[2].as_mut() {
            for (c, v) in state.into_iter().enumerate() {
                buf.set(p, c, T::from_f64(v));
            }
        }
    }
    let snapshot: Vec<Option<Vec<u64>>> = bufs
        .iter()
        .map(|b| b.as_ref().map(|b| b.cells.iter().map(|x| x.bits()).collect()))
        .collect();
    let inputs: Vec<(T, Opening<T>, CohesiveState<T>)> = (0..n)
        .filter(|_| bufs[0].is_some() && bufs[1].is_some() && bufs[2].is_some())
        .map(|p| {
            let (s, o, st) = (
                bufs[0].as_ref().unwrap(),
                bufs[1].as_ref().unwrap(),
                bufs[2].as_ref().unwrap(),
            );
            (
                s.at(p, 0),
                Opening {
                    normal: o.at(p, 0),
                    shear1: o.at(p, 1),
                    shear2: o.at(p, 2),
                },
                CohesiveState {
                    max_opening: st.at(p, 0),
                    damage: st.at(p, 1),
                    dissipated: st.at(p, 2),
                },
            )
        })
        .collect();

    for (k, arr) in arrays.iter_mut().enumerate().take(7) {
        if null_of(k) {
            arr.data = core::ptr::null_mut();
        }
    }
    let mut failed = HfdemOutI32 {
        data: failed_buf
            .as_mut()
            .map_or(tiny_flags[GUARD..].as_mut_ptr(), |f| f.ptr()),
        point_stride: layouts[7].0,
    };
    if null_of(7) {
        failed.data = core::ptr::null_mut();
    }
    let mut misaligned_used = false;
    if let Some(k) = misaligned
        && k < 7
        && !arrays[k].data.is_null()
    {
        arrays[k].data = arrays[k].data.cast::<u8>().wrapping_add(1).cast();
        misaligned_used = true;
    }
    let required_null = (0..5).any(null_of) && n > 0;
    let expect_refusal = !law_ok || (n > 0 && (required_null || overflow || misaligned_used));

    let block = T::block(n, arrays, failed);
    let mut report = HfdemReport {
        n_ok: 99,
        first_rejected: 99,
        error: 99,
        ..HfdemReport::default()
    };
    let status = T::integrate(&law, &block, &mut report);

    // Guards and gaps: nothing written outside the addressed elements.
    for (k, buf) in bufs.iter().enumerate() {
        let (Some(buf), Some(snap)) = (buf, &snapshot[k]) else {
            continue;
        };
        for (i, (cell, old)) in buf.cells.iter().zip(snap).enumerate() {
            let addressed = i >= GUARD && buf.addressed.binary_search(&(i - GUARD)).is_ok();
            if !addressed || status == HFDEM_FAILED || (k < 3 && !(in_place && k == 2)) {
                assert_eq!(
                    cell.bits(),
                    *old,
                    "array {k} element {i} changed (status {status})"
                );
            }
        }
    }
    assert!(
        tiny.iter().all(|x| x.bits() == fill.bits()),
        "stand-in buffer written"
    );
    assert!(
        tiny_flags.iter().all(|&x| x == 0x5a5a_5a5a),
        "stand-in flags written"
    );
    if let Some(f) = &failed_buf {
        for (i, cell) in f.cells.iter().enumerate() {
            let addressed = i >= GUARD && f.addressed.binary_search(&(i - GUARD)).is_ok();
            if !addressed || status == HFDEM_FAILED || null_of(7) {
                assert_eq!(*cell, 0x5a5a_5a5a, "failure flags element {i} changed");
            }
        }
    }
    if expect_refusal {
        assert_eq!(status, HFDEM_FAILED, "expected a refusal");
        assert!(report.error > 0);
        return;
    }
    assert_ne!(status, HFDEM_FAILED, "unexpected refusal, error {}", report.error);
    assert_eq!(report.error, 0);
    let law = expected_law.expect("law accepted");
    if in_place && !bufs[2].as_ref().is_some_and(Buffer::injective) {
        // Points share state cells: later points read what earlier ones
        // wrote; only the absence of stray writes (checked above) holds.
        return;
    }
    // Per point: bit-for-bit `CohesiveLaw::update` where outputs do not collide.
    let mut rejected = None;
    let mut counts = [0usize; 4];
    for (p, (strength, opening, old)) in inputs.iter().enumerate() {
        let up = law.update(*strength, old, opening);
        match up.status {
            PointStatus::Ok => counts[0] += 1,
            PointStatus::NonFinite => counts[1] += 1,
            PointStatus::InvalidStrength => counts[2] += 1,
        }
        counts[3] += usize::from(up.state.is_failed());
        if up.status != PointStatus::Ok && rejected.is_none() {
            rejected = Some(p as i64);
        }
        let state = [up.state.max_opening, up.state.damage, up.state.dissipated];
        let traction = [up.traction.normal, up.traction.shear1, up.traction.shear2];
        let new_buf = if in_place { &bufs[2] } else { &bufs[3] };
        for (buf, want) in [(new_buf, state), (&bufs[4], traction)] {
            if let Some(buf) = buf.as_ref().filter(|b| b.injective()) {
                for (c, w) in want.into_iter().enumerate() {
                    assert_eq!(buf.at(p, c).bits(), w.bits(), "point {p} component {c}");
                }
            }
        }
        if let Some(buf) = bufs[5].as_ref().filter(|b| b.injective() && !null_of(5)) {
            assert_eq!(buf.at(p, 0).bits(), up.state.dissipated.bits());
        }
        if let Some(f) = failed_buf.as_ref().filter(|f| f.injective() && !null_of(7)) {
            assert_eq!(f.at(p, 0), i32::from(up.state.is_failed()));
        }
    }
    if !inputs.is_empty() {
        assert_eq!(
            [
                report.n_ok,
                report.n_non_finite,
                report.n_invalid_strength,
                report.n_failed
            ],
            counts
        );
        assert_eq!(report.first_rejected, rejected.unwrap_or(-1));
        assert_eq!(
            status,
            if rejected.is_some() {
                HFDEM_UNRELIABLE
            } else {
                HFDEM_OK
            }
        );
    }
}

/// True if the extent of a strided array fits the library's checks.
fn fits<E>(n: usize, point: usize, comp: usize, ncomp: usize) -> bool {
    let last = (n as u128 - 1) * point as u128 + (ncomp as u128 - 1) * comp as u128;
    (last + 1) * (core::mem::size_of::<E>() as u128) <= isize::MAX as u128 / 2
}
