//! Links the kernel into a `#![no_std]` static library (see Cargo.toml).
#![no_std]

use hfdem_kernel::{CohesiveLaw, CohesiveState, ExtrinsicLaw, LawParams, Opening, Softening};

/// Mode I damage at `opening` (mm), or -1 if the law is rejected.
#[unsafe(no_mangle)]
pub extern "C" fn hfdem_nostd_check(opening: f64) -> f64 {
    match CohesiveLaw::new(LawParams::PAPER, Softening::Linear) {
        Ok(law) => {
            let o = Opening { normal: opening, shear1: 0.0, shear2: 0.0 };
            law.update(440.0, &CohesiveState::default(), &o).state.damage
        }
        Err(_) => -1.0,
    }
}

/// Mode I damage of the extrinsic law at `opening` (mm), or -1 if the law
/// is rejected (f32, so that both scalar types are instantiated).
#[unsafe(no_mangle)]
pub extern "C" fn hfdem_nostd_check_extrinsic(opening: f32) -> f32 {
    match ExtrinsicLaw::<f32>::new(LawParams::PAPER.cast()) {
        Ok(law) => {
            let o = Opening { normal: opening, shear1: 0.0, shear2: 0.0 };
            law.update(440.0, &CohesiveState::default(), &o).state.damage
        }
        Err(_) => -1.0,
    }
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
