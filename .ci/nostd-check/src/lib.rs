//! Links the kernel into a `#![no_std]` static library (see Cargo.toml).
#![no_std]

use hfdem_kernel::{CohesiveLaw, CohesiveState, LawParams, Opening, Softening};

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

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
