//! Boundary conditions of the nodes: the flags ([`bc`]), decoded in one
//! place ([`component`]), and what the node update needs of them
//! ([`Constraints`], [`constrain`]).

use super::lanes::LANES;

/// Boundary-condition flags of a node.
pub mod bc {
    /// u_x = 0.
    pub const FIX_X: u8 = 1;
    /// u_y = 0.
    pub const FIX_Y: u8 = 2;
    /// u_z = 0.
    pub const FIX_Z: u8 = 4;
    /// v_z prescribed (the loaded top face).
    pub const DRIVE_Z: u8 = 8;
    /// With `DRIVE_Z`: driven at minus the loading velocity (the bottom
    /// face when both ends are driven).
    pub const REVERSE_Z: u8 = 16;
    /// v_x prescribed (uniform expansion: every boundary node).
    pub const DRIVE_X: u8 = 32;
    /// v_y prescribed (uniform expansion).
    pub const DRIVE_Y: u8 = 64;
}

/// Uniform expansion: a driven component `d` of a node at reference
/// position `x0` moves at `v_top (x0_d - centre_d) / half`, so that the
/// z faces move at `+-v_top` and every section strains at `v_top / half`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Expansion {
    /// Centre of the expansion (mm): the box's.
    pub centre: [f64; 3],
    /// Half the box's height (mm).
    pub half: f64,
}

impl Expansion {
    /// The velocity scale of a node at `x0`: its velocity over `v_top`.
    pub fn scale(&self, x0: &[f64; 3]) -> [f64; 3] {
        std::array::from_fn(|d| (x0[d] - self.centre[d]) / self.half)
    }
}

/// What the flags prescribe for one component of a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Component {
    /// Nothing: the component moves with its force.
    Free,
    /// At rest: `u = 0` from the start, `v = 0`.
    Fixed,
    /// Driven at the loading velocity (z of the top face, unless fixed).
    Driven,
    /// Driven at minus the loading velocity (z of the bottom face when
    /// both ends are driven).
    Reversed,
}

/// Component `d` (0, 1, 2 for x, y, z) of a node with flags `flag`: the
/// one decoding of [`bc`] (a fixed component stays fixed even if it is
/// also flagged driven).
#[inline(always)]
pub fn component(flag: u8, d: usize) -> Component {
    if flag & (1 << d) != 0 {
        Component::Fixed
    } else if (d == 0 && flag & bc::DRIVE_X != 0) || (d == 1 && flag & bc::DRIVE_Y != 0) {
        Component::Driven
    } else if d == 2 && flag & bc::DRIVE_Z != 0 {
        if flag & bc::REVERSE_Z != 0 {
            Component::Reversed
        } else {
            Component::Driven
        }
    } else {
        Component::Free
    }
}

/// The flags that prescribe component `d` (fixed or driven): a component
/// is [`Component::Free`] exactly when `flag & PRESCRIBED[d] == 0`, the
/// branch-free test of the energy sums.
pub const PRESCRIBED: [u8; 3] = [
    bc::FIX_X | bc::DRIVE_X,
    bc::FIX_Y | bc::DRIVE_Y,
    bc::FIX_Z | bc::DRIVE_Z,
];

/// A node's prescribed components after its update: fixed components at
/// rest (`u_next = u + dt 0`), driven ones at `v_top` (`u_next = u + dt
/// v_top`), reversed ones at `-v_top`, from the displacements `u` before the step. Free components
/// are left as the update wrote them.
#[inline(always)]
pub fn constrain(flag: u8, dt: f64, v_top: f64, u: &[f64; 3], v: &mut [f64; 3], un: &mut [f64; 3]) {
    constrain_scaled(flag, dt, v_top, None, u, v, un);
}

/// [`constrain`] with the driven components at `v_top scale[d]` when a
/// scale is given (uniform expansion, [`Expansion::scale`]).
#[inline(always)]
pub fn constrain_scaled(
    flag: u8,
    dt: f64,
    v_top: f64,
    scale: Option<&[f64; 3]>,
    u: &[f64; 3],
    v: &mut [f64; 3],
    un: &mut [f64; 3],
) {
    if flag == 0 {
        return;
    }
    for d in 0..3 {
        let velocity = match component(flag, d) {
            Component::Free => continue,
            Component::Fixed => 0.0,
            Component::Driven => scale.map_or(v_top, |g| v_top * g[d]),
            Component::Reversed => -v_top,
        };
        v[d] = velocity;
        un[d] = u[d] + dt * velocity;
    }
}

/// The boundary conditions as the node update applies them.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraints {
    /// The nodes with a flag, and their flags.
    pub(crate) nodes: Vec<(u32, u8)>,
    /// Their displacements before the update (written by the update of a
    /// whole model, which updates in place).
    pub(crate) saved: Vec<[f64; 3]>,
    /// Per block of `4 LANES` nodes (the face assembly's blocks of a
    /// fully split mesh): whether any of its nodes has a flag.
    pub(crate) blocks: Vec<bool>,
    /// Uniform expansion, if the driven components move with it.
    pub(crate) expansion: Option<Expansion>,
    /// Under uniform expansion, the velocity scale of each node of
    /// `nodes` ([`Expansion::scale`]); empty otherwise.
    pub(crate) scale: Vec<[f64; 3]>,
}

impl Constraints {
    /// From the flags ([`bc`]) of the nodes; under uniform `expansion`,
    /// with the scales of the nodes at reference positions `x0`.
    pub(crate) fn with_expansion(flags: &[u8], expansion: Option<Expansion>, x0: &[[f64; 3]]) -> Self {
        let mut c = Self::new(flags);
        if let Some(e) = expansion {
            c.scale = c
                .nodes
                .iter()
                .map(|(i, _)| x0.get(*i as usize).map_or([0.0; 3], |x| e.scale(x)))
                .collect();
            c.expansion = Some(e);
        }
        c
    }

    /// From the flags ([`bc`]) of the nodes.
    pub(crate) fn new(flags: &[u8]) -> Self {
        let nodes: Vec<(u32, u8)> = flags
            .iter()
            .enumerate()
            .filter(|(_, f)| **f != 0)
            .map(|(i, f)| (i as u32, *f))
            .collect();
        let blocks = flags
            .chunks(4 * LANES)
            .map(|b| b.iter().any(|f| *f != 0))
            .collect();
        Constraints {
            saved: vec![[0.0; 3]; nodes.len()],
            nodes,
            blocks,
            expansion: None,
            scale: Vec::new(),
        }
    }

    /// Bytes held.
    pub(crate) fn memory_bytes(&self) -> usize {
        core::mem::size_of_val(self.nodes.as_slice())
            + core::mem::size_of_val(self.saved.as_slice())
            + core::mem::size_of_val(self.blocks.as_slice())
            + core::mem::size_of_val(self.scale.as_slice())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prescribed_masks_agree_with_the_decoding() {
        for flag in 0..=u8::MAX {
            for (d, mask) in PRESCRIBED.iter().enumerate() {
                assert_eq!(
                    flag & mask == 0,
                    component(flag, d) == Component::Free,
                    "flag {flag:#010b}, component {d}"
                );
            }
        }
    }

    #[test]
    fn component_decoding_works() {
        assert_eq!(component(0, 2), Component::Free);
        assert_eq!(component(bc::FIX_X, 0), Component::Fixed);
        assert_eq!(component(bc::FIX_X, 1), Component::Free);
        assert_eq!(component(bc::DRIVE_Z, 2), Component::Driven);
        assert_eq!(component(bc::DRIVE_Z, 0), Component::Free);
        assert_eq!(component(bc::DRIVE_Z | bc::FIX_Z, 2), Component::Fixed);
        assert_eq!(component(bc::DRIVE_Z | bc::REVERSE_Z, 2), Component::Reversed);
        assert_eq!(component(bc::REVERSE_Z, 2), Component::Free);
        assert_eq!(component(bc::DRIVE_X, 0), Component::Driven);
        assert_eq!(component(bc::DRIVE_Y, 1), Component::Driven);
        assert_eq!(component(bc::DRIVE_X, 1), Component::Free);
        let (mut v, mut un) = ([1.0; 3], [2.0; 3]);
        let all = bc::DRIVE_X | bc::DRIVE_Y | bc::DRIVE_Z;
        constrain_scaled(
            all,
            0.5,
            4.0,
            Some(&[0.5, -1.0, 0.25]),
            &[1.0; 3],
            &mut v,
            &mut un,
        );
        assert_eq!((v, un), ([2.0, -4.0, 1.0], [2.0, -1.0, 1.5]));
        let e = Expansion {
            centre: [1.0, 1.0, 1.0],
            half: 0.5,
        };
        assert_eq!(e.scale(&[1.5, 0.5, 1.25]), [1.0, -1.0, 0.5]);
        let (mut v, mut un) = ([1.0; 3], [2.0; 3]);
        constrain(bc::DRIVE_Z | bc::REVERSE_Z, 0.5, 4.0, &[1.0; 3], &mut v, &mut un);
        assert_eq!((v, un), ([1.0, 1.0, -4.0], [2.0, 2.0, -1.0]));
        let (mut v, mut un) = ([1.0; 3], [2.0; 3]);
        constrain(
            bc::FIX_Y | bc::DRIVE_Z,
            0.5,
            4.0,
            &[1.0, 1.0, 1.0],
            &mut v,
            &mut un,
        );
        assert_eq!((v, un), ([1.0, 0.0, 4.0], [2.0, 1.0, 3.0]));
    }
}
