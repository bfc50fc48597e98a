//! The softening branch of Eq. (2): damage as a function of the largest
//! effective opening, its inverse and the Eq. (6) integral along it.

use super::CohesiveLaw;
use crate::real::Real;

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

impl<T: Real> CohesiveLaw<T> {
    /// Eq. (2): damage at largest effective opening `dmax` for onset `dm0`
    /// and final opening `dc`, with the law's softening branch.
    #[inline(always)]
    pub(super) fn damage_at(&self, dmax: T, dm0: T, dc: T) -> T {
        if dmax <= dm0 {
            T::ZERO
        } else if dmax >= dc {
            T::ONE
        } else {
            // Below 1 for dmax < dc, but rounding can give 1 + 1 ulp
            // (found by the fuzzer): capped.
            let d = match self.softening {
                Softening::Linear => dc * (dmax - dm0) / (dmax * (dc - dm0)),
                Softening::PrintedEq2 => (dmax - dm0) / (dc - dm0),
            };
            d.min(T::ONE)
        }
    }

    /// Effective opening on the radial softening envelope at damage `d`:
    /// the inverse of [`Self::damage_at`].
    #[inline(always)]
    pub(super) fn envelope_opening(&self, d: T, dm0: T, dc: T) -> T {
        match self.softening {
            Softening::Linear => dc * dm0 / (dc - d * (dc - dm0)),
            Softening::PrintedEq2 => dm0 + d * (dc - dm0),
        }
    }

    /// Eq. (6) along the envelope: `integral of delta^2 dD` between the
    /// envelope openings `lo` and `hi` (the dissipation per unit effective
    /// stiffness, times 2).
    #[inline(always)]
    pub(super) fn envelope_integral(&self, lo: T, hi: T, dm0: T, dc: T) -> T {
        match self.softening {
            Softening::Linear => dc * dm0 * (hi - lo) / (dc - dm0),
            Softening::PrintedEq2 => {
                let three = T::ONE + T::ONE + T::ONE;
                (hi * hi * hi - lo * lo * lo) / (three * (dc - dm0))
            }
        }
    }
}
