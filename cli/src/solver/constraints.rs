//! Boundary conditions of the nodes: the flags, decoded in one place
//! ([`component`]), and what the node update needs of them.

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
}

/// The boundary conditions as [`Model::advance`] applies them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Constraints {
    /// The fixed components, `[node, component]`.
    pub(crate) fixed: Vec<[u32; 2]>,
    /// The nodes whose z velocity is driven (and not fixed).
    pub(crate) driven: Vec<u32>,
    /// Their displacements before the update: the fixed ones, then the
    /// driven ones.
    pub(crate) saved: Vec<f64>,
    /// Per block of `4 LANES` nodes (the face assembly's blocks of a
    /// fully split mesh): whether any of its nodes has a flag.
    pub(crate) blocks: Vec<bool>,
}

impl Constraints {
    /// From the flags ([`bc`]) of the nodes.
    pub(crate) fn new(flags: &[u8]) -> Self {
        let mut fixed = Vec::new();
        let mut driven = Vec::new();
        for (i, flag) in flags.iter().enumerate() {
            for d in 0..3 {
                if flag & (1 << d) != 0 {
                    fixed.push([i as u32, d]);
                }
            }
            if flag & bc::DRIVE_Z != 0 && flag & bc::FIX_Z == 0 {
                driven.push(i as u32);
            }
        }
        let saved = vec![0.0; fixed.len() + driven.len()];
        let blocks = flags
            .chunks(4 * LANES)
            .map(|b| b.iter().any(|f| *f != 0))
            .collect();
        Constraints {
            fixed,
            driven,
            saved,
            blocks,
        }
    }

    /// Bytes held.
    pub(crate) fn memory_bytes(&self) -> usize {
        core::mem::size_of_val(self.fixed.as_slice())
            + core::mem::size_of_val(self.driven.as_slice())
            + core::mem::size_of_val(self.saved.as_slice())
            + core::mem::size_of_val(self.blocks.as_slice())
    }
}

/// A node's prescribed components after its update, as
/// [`crate::solver::Model::advance`] sets them: fixed components at
/// rest (`u_next = u + dt 0`), a driven z (and not fixed) at `v_top`.
#[inline(always)]
pub(crate) fn constrain(flag: u8, dt: f64, v_top: f64, u: &[f64; 3], v: &mut [f64; 3], un: &mut [f64; 3]) {
    if flag == 0 {
        return;
    }
    for d in 0..3 {
        if flag & (1 << d) != 0 {
            v[d] = 0.0;
            un[d] = u[d] + dt * 0.0;
        }
    }
    if flag & bc::DRIVE_Z != 0 && flag & bc::FIX_Z == 0 {
        v[2] = v_top;
        un[2] = u[2] + dt * v_top;
    }
}
