//! Goal: the documented statuses of the C ABI (kernel/src/ffi/) for bad
//! input: null pointers, `nblock = 0`, wrong property counts, NaN and
//! other rejected properties, uninitialised or tampered laws, overflowing
//! strides, misaligned arrays, truncated messages; and the values of the
//! optional outputs.
//! Expected: `HFDEM_FAILED` (-1) with the stated `HFDEM_ERROR_*` code and
//! nothing written; `HFDEM_UNRELIABLE` (0) for rejected points with their
//! state kept; `HFDEM_OK` (1) otherwise.

use core::ffi::{CStr, c_char};
use core::ptr::{null, null_mut};

use hfdem_capi::*;
use hfdem_kernel::{CohesiveLaw, CohesiveState, LawParams, Opening, Softening};

const PROPS: [f64; 8] = [4.6e7, 4.6e7, 440.0, 440.0, 0.04, 0.04, 2.0, 0.0];

fn init(props: &[f64], nprops: i32) -> (i32, HfdemLawF64, String) {
    let mut law = HfdemLawF64 {
        props: [0.0; 8],
        tag: 0,
        reserved: 0,
    };
    let mut msg = [1 as c_char; 200];
    // SAFETY: `props` has at least `nprops` elements whenever nprops <= len (checked by callers), msg is 200 bytes.
    let status = unsafe { hfdem_law_init_f64(&mut law, props.as_ptr(), nprops, msg.as_mut_ptr(), msg.len()) };
    // SAFETY: the library NUL-terminates within the buffer.
    let text = unsafe { CStr::from_ptr(msg.as_ptr()) }
        .to_string_lossy()
        .into_owned();
    (status, law, text)
}

fn law() -> HfdemLawF64 {
    let (status, law, _) = init(&PROPS, 8);
    assert_eq!(status, HFDEM_OK);
    law
}

/// A point-fastest block of `n` points over caller arrays.
struct Arrays {
    strength: Vec<f64>,
    opening: Vec<f64>,
    old: Vec<f64>,
    new: Vec<f64>,
    traction: Vec<f64>,
    failed: Vec<i32>,
    dissipated: Vec<f64>,
    dt: Vec<f64>,
}

impl Arrays {
    fn new(n: usize) -> Self {
        Arrays {
            strength: vec![440.0; n],
            opening: vec![0.0; 3 * n],
            old: vec![0.0; 3 * n],
            new: vec![-7.0; 3 * n],
            traction: vec![-7.0; 3 * n],
            failed: vec![-7; n],
            dissipated: vec![-7.0; n],
            dt: vec![-7.0; n],
        }
    }
    fn block(&mut self) -> HfdemBlockF64 {
        let n = self.strength.len();
        let input = |v: &Vec<f64>, cs| HfdemInF64 {
            data: v.as_ptr(),
            point_stride: 1,
            comp_stride: cs,
        };
        let output = |v: &mut Vec<f64>, cs| HfdemOutF64 {
            data: v.as_mut_ptr(),
            point_stride: 1,
            comp_stride: cs,
        };
        HfdemBlockF64 {
            nblock: n,
            strength: input(&self.strength, 0),
            opening: input(&self.opening, n),
            state_old: input(&self.old, n),
            state_new: output(&mut self.new, n),
            traction: output(&mut self.traction, n),
            failed: HfdemOutI32 {
                data: self.failed.as_mut_ptr(),
                point_stride: 1,
            },
            dissipated: output(&mut self.dissipated, 0),
            dt_factor: output(&mut self.dt, 0),
        }
    }
    fn untouched(&self) -> bool {
        self.new
            .iter()
            .chain(&self.traction)
            .chain(&self.dissipated)
            .chain(&self.dt)
            .all(|&x| x == -7.0)
            && self.failed.iter().all(|&x| x == -7)
    }
}

fn integrate(law: *const HfdemLawF64, block: *const HfdemBlockF64) -> (i32, HfdemReport) {
    let mut report = HfdemReport::default();
    // SAFETY: every test passes arrays matching its block description.
    let status = unsafe { hfdem_integrate_f64(law, block, &mut report) };
    (status, report)
}

#[test]
fn counts_and_version_works() {
    assert_eq!(hfdem_nstatev(), 3);
    assert_eq!(hfdem_nprops(), 8);
    // SAFETY: static NUL-terminated strings.
    let version = unsafe { CStr::from_ptr(hfdem_version()) };
    assert_eq!(version.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    for code in 0..=8 {
        // SAFETY: static NUL-terminated strings.
        let text = unsafe { CStr::from_ptr(hfdem_error_message(code)) };
        assert!(!text.to_bytes().is_empty());
    }
}

#[test]
fn wrong_property_count_fails() {
    for n in [-1, 0, 7, 9, i32::MAX] {
        let (status, law, msg) = init(&PROPS, n);
        assert_eq!(status, HFDEM_FAILED, "nprops {n}");
        assert_eq!(law.tag, 0, "law written for nprops {n}");
        assert!(msg.contains("expected 8 properties"), "{msg}");
    }
}

#[test]
fn rejected_properties_fail() {
    let names = [
        "normal_stiffness",
        "shear_stiffness",
        "normal_strength",
        "shear_strength",
        "normal_toughness",
    ];
    for (i, name) in names.iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, 0.0, -1.0] {
            let mut props = PROPS;
            props[i] = bad;
            let (status, law, msg) = init(&props, 8);
            assert_eq!(status, HFDEM_FAILED, "props[{i}] = {bad}");
            assert_eq!(law.tag, 0);
            assert!(msg.contains(name), "props[{i}] = {bad}: {msg}");
        }
    }
    for gamma in [f64::NAN, 0.5] {
        let mut props = PROPS;
        props[6] = gamma;
        assert!(init(&props, 8).2.contains("exponent"));
    }
    for flag in [f64::NAN, 0.5, 4.0, -1.0] {
        let mut props = PROPS;
        props[7] = flag;
        let (status, _, msg) = init(&props, 8);
        assert_eq!(status, HFDEM_FAILED);
        assert!(msg.contains("law options"), "{msg}");
    }
    // Benzeggagh-Kenane (options 2 and 3) takes an eta in (0, 1) that the
    // power law refuses; not 0.
    for flag in [2.0, 3.0] {
        let mut props = PROPS;
        props[7] = flag;
        props[6] = 0.5;
        assert_eq!(init(&props, 8).0, HFDEM_OK, "options {flag}");
        props[6] = 0.0;
        assert!(init(&props, 8).2.contains("exponent"), "options {flag}");
    }
    // Snap-back: a strength so high that delta_c < delta_0.
    let mut props = PROPS;
    props[2] = 1e5;
    assert!(init(&props, 8).2.contains("snap-back"));
    // The printed Eq. (2) is accepted as option 1.
    let mut props = PROPS;
    props[7] = 1.0;
    assert_eq!(init(&props, 8).0, HFDEM_OK);
}

#[test]
fn null_pointers_and_message_truncation_work() {
    let mut law = HfdemLawF64 {
        props: [0.0; 8],
        tag: 0,
        reserved: 0,
    };
    // SAFETY: null pointers are documented inputs.
    unsafe {
        assert_eq!(
            hfdem_law_init_f64(&mut law, null(), 8, null_mut(), 0),
            HFDEM_FAILED
        );
        assert_eq!(
            hfdem_law_init_f64(null_mut(), PROPS.as_ptr(), 8, null_mut(), 99),
            HFDEM_FAILED
        );
        assert_eq!(
            hfdem_law_init_f64(&mut law, PROPS.as_ptr(), 8, null_mut(), 99),
            HFDEM_OK
        );
    }
    for len in [1usize, 2, 5, 16] {
        let mut msg = [0x55 as c_char; 20];
        // SAFETY: `msg` has 20 >= len bytes.
        let status = unsafe { hfdem_law_init_f64(&mut law, PROPS.as_ptr(), 3, msg.as_mut_ptr(), len) };
        assert_eq!(status, HFDEM_FAILED);
        assert_eq!(msg[len - 1], 0, "NUL at the end of a {len}-byte buffer");
        assert!(
            msg[..len - 1].iter().all(|&c| c != 0 && c != 0x55),
            "truncated text fills the buffer"
        );
        assert!(msg[len..].iter().all(|&c| c == 0x55), "nothing past the buffer");
    }
    let law = self::law();
    let mut a = Arrays::new(2);
    let block = a.block();
    assert_eq!(integrate(null(), &block).1.error, HFDEM_ERROR_NULL_LAW);
    assert_eq!(integrate(&law, null()).1.error, HFDEM_ERROR_NULL_BLOCK);
    // SAFETY: a null report is allowed.
    assert_eq!(unsafe { hfdem_integrate_f64(&law, &block, null_mut()) }, HFDEM_OK);
    // SAFETY: null law pointer is a documented input.
    assert!(unsafe { hfdem_strength_limit_f64(null()) }.is_nan());
    for k in 0..5 {
        let mut a = Arrays::new(2);
        let mut block = a.block();
        match k {
            0 => block.strength.data = null(),
            1 => block.opening.data = null(),
            2 => block.state_old.data = null(),
            3 => block.state_new.data = null_mut(),
            _ => block.traction.data = null_mut(),
        }
        let (status, report) = integrate(&law, &block);
        assert_eq!(
            (status, report.error),
            (HFDEM_FAILED, HFDEM_ERROR_NULL_ARRAY),
            "array {k}"
        );
        assert!(a.untouched());
    }
    // Optional outputs may be null.
    let mut a = Arrays::new(2);
    let mut block = a.block();
    block.failed.data = null_mut();
    block.dissipated.data = null_mut();
    block.dt_factor.data = null_mut();
    assert_eq!(integrate(&law, &block).0, HFDEM_OK);
}

#[test]
fn nblock_zero_reads_nothing_works() {
    let law = law();
    let block = HfdemBlockF64 {
        nblock: 0,
        strength: HfdemInF64 {
            data: null(),
            point_stride: 0,
            comp_stride: 0,
        },
        opening: HfdemInF64 {
            data: null(),
            point_stride: usize::MAX,
            comp_stride: usize::MAX,
        },
        state_old: HfdemInF64 {
            data: null(),
            point_stride: 0,
            comp_stride: 0,
        },
        state_new: HfdemOutF64 {
            data: null_mut(),
            point_stride: 0,
            comp_stride: 0,
        },
        traction: HfdemOutF64 {
            data: null_mut(),
            point_stride: 0,
            comp_stride: 0,
        },
        failed: HfdemOutI32 {
            data: null_mut(),
            point_stride: 0,
        },
        dissipated: HfdemOutF64 {
            data: null_mut(),
            point_stride: 0,
            comp_stride: 0,
        },
        dt_factor: HfdemOutF64 {
            data: null_mut(),
            point_stride: 0,
            comp_stride: 0,
        },
    };
    let (status, report) = integrate(&law, &block);
    assert_eq!(status, HFDEM_OK);
    assert_eq!(
        report,
        HfdemReport {
            first_rejected: -1,
            ..HfdemReport::default()
        }
    );
}

#[test]
fn bad_law_struct_fails() {
    let mut a = Arrays::new(2);
    let block = a.block();
    let zeroed = HfdemLawF64 {
        props: PROPS,
        tag: 0,
        reserved: 0,
    };
    assert_eq!(integrate(&zeroed, &block).1.error, HFDEM_ERROR_UNINITIALIZED_LAW);
    let mut tampered = law();
    tampered.props[4] = f64::NAN;
    assert_eq!(integrate(&tampered, &block).1.error, HFDEM_ERROR_INVALID_LAW);
    assert!(a.untouched());
}

#[test]
fn overflowing_and_misaligned_arrays_fail() {
    let law = law();
    for (which, stride) in [
        (0, usize::MAX),
        (1, usize::MAX / 4),
        (2, usize::MAX / 8 + 1),
        (3, usize::MAX / 2),
    ] {
        let mut a = Arrays::new(2);
        let mut block = a.block();
        match which {
            0 => block.opening.point_stride = stride,
            1 => block.state_new.comp_stride = stride,
            2 => block.traction.point_stride = stride,
            _ => block.failed.point_stride = stride,
        }
        let (status, report) = integrate(&law, &block);
        assert_eq!(
            (status, report.error),
            (HFDEM_FAILED, HFDEM_ERROR_STRIDE_OVERFLOW),
            "case {which}"
        );
        assert!(a.untouched(), "case {which} wrote");
    }
    let mut a = Arrays::new(2);
    let mut block = a.block();
    block.traction.data = block.traction.data.cast::<u8>().wrapping_add(4).cast();
    let (status, report) = integrate(&law, &block);
    assert_eq!((status, report.error), (HFDEM_FAILED, HFDEM_ERROR_MISALIGNED));
    assert!(a.untouched());
}

#[test]
fn rejected_points_are_unreliable_works() {
    let law = law();
    // SAFETY: a valid law.
    let limit = unsafe { hfdem_strength_limit_f64(&law) };
    let rust = CohesiveLaw::new(LawParams::PAPER, Softening::Linear).unwrap();
    assert_eq!(limit, rust.strength_limit());
    let mut a = Arrays::new(5);
    a.strength = vec![440.0, f64::NAN, limit * 1.01, 440.0, 0.0];
    // Point-fastest: opening[c * n + p]. All open to 3e-5 mm; point 3 NaN.
    for p in 0..5 {
        a.opening[p] = 3e-5;
        a.old[p] = 1e-6;
    }
    a.opening[3] = f64::NAN;
    let block = a.block();
    let (status, report) = integrate(&law, &block);
    assert_eq!(status, HFDEM_UNRELIABLE);
    assert_eq!(
        (report.n_ok, report.n_invalid_strength, report.n_non_finite),
        (1, 3, 1)
    );
    assert_eq!(report.first_rejected, 1);
    for p in 1..5 {
        assert_eq!(
            [a.new[p], a.new[5 + p], a.new[10 + p]],
            [1e-6, 0.0, 0.0],
            "point {p} state kept"
        );
        assert_eq!(
            [a.traction[p], a.traction[5 + p], a.traction[10 + p]],
            [0.0; 3],
            "point {p} traction"
        );
    }
    let up = rust.update(
        440.0,
        &CohesiveState {
            max_opening: 1e-6,
            ..Default::default()
        },
        &Opening {
            normal: 3e-5,
            shear1: 0.0,
            shear2: 0.0,
        },
    );
    assert_eq!(a.traction[0], up.traction.normal);
    assert_eq!(a.dissipated[0], up.state.dissipated);
    assert_eq!(a.failed[..], [0; 5]);
}

#[test]
fn failure_flag_and_dt_factor_work() {
    // K2 = 4 K1: the time step factor follows the damaged shear stiffness
    // until (1-D) K2 drops below K1.
    let mut props = PROPS;
    props[1] = 4.0 * PROPS[0];
    let (status, law, msg) = init(&props, 8);
    assert_eq!(status, HFDEM_OK, "{msg}");
    let mut a = Arrays::new(3);
    // Point 0 undamaged, point 1 failed in mode I, point 2 open far in shear.
    a.opening[0] = 1e-6;
    a.opening[1] = 1e-3;
    a.opening[3 + 2] = 1e-3;
    let block = a.block();
    let (status, report) = integrate(&law, &block);
    assert_eq!(status, HFDEM_OK);
    assert_eq!(a.failed, [0, 1, 1]);
    assert_eq!(report.n_failed, 2);
    assert_eq!(a.dt[0], 1.0 / (4.0 * PROPS[0]).sqrt());
    assert_eq!(a.dt[1], 1.0 / PROPS[0].sqrt());
    assert_eq!(a.dt[2], 1.0 / PROPS[0].sqrt());
    assert_eq!(a.new[3 + 1], 1.0, "D = 1");
    assert_eq!(a.dissipated[1], a.new[6 + 1]);
}
