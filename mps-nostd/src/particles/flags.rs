//! The flag word of a particle, all of its layout in one place.
//!
//! ```text
//! bit  0      SURFACE   on the free surface this step (eq. 17), so P = 0
//! bit  1      UNKNOWN   a PPE unknown this step
//! bit  3      TOUCHES   an unknown with a P = 0 neighbour within the PPE radius
//! bits 4-7    motion group + 1 (0: none), see crate::boundary::motion
//! bits 8-15   the mirror walls of eq. (16) the particle sees, bit k for wall k
//! ```
//!
//! Sixteen bits, so that the word fits an [`Index`] of either width.
//!
//! The per-step bits (0-3) are cleared by [`crate::pressure::surface::detect`]; the
//! motion group is set once when a wall particle joins a motion; the wall set is
//! rewritten by [`crate::boundary::mirror::update_masks`] before each model that reads
//! it. Moving and mirror walls therefore cost no memory.

use crate::index::Index;

/// On the free surface, eq. (17): `P = 0`.
pub const SURFACE: Index = 1;
/// A PPE unknown this step.
pub const UNKNOWN: Index = 2;
/// An unknown with a `P = 0` neighbour within the PPE radius (set by
/// [`crate::pressure::assembly::assemble_upper`], read by
/// [`crate::pressure::pinning::pin_isolated_groups`]).
pub const TOUCHES: Index = 8;

/// First bit of the motion group.
pub const GROUP_SHIFT: Index = 4;
/// Mask of the motion-group bits after shifting.
pub const GROUP_MASK: Index = 0xf;
/// First bit of the mirror-wall set.
pub const PLANE_SHIFT: Index = 8;
/// Mask of the mirror-wall set after shifting.
pub const PLANE_MASK: Index = 0xff;

/// The motion group of a particle, if it has one.
#[inline]
pub fn group_of(flags: Index) -> Option<usize> {
    let g = (flags >> GROUP_SHIFT) & GROUP_MASK;
    if g == 0 {
        None
    } else {
        Some(g as usize - 1)
    }
}

/// The flag bits that put a particle into motion group `group`.
#[inline]
pub fn group_bits(group: usize) -> Index {
    ((group as Index + 1) & GROUP_MASK) << GROUP_SHIFT
}

/// The set of mirror walls a particle sees (bit `k` for wall `k`).
#[inline]
pub fn walls_of(flags: Index) -> Index {
    (flags >> PLANE_SHIFT) & PLANE_MASK
}

/// `flags` with its mirror-wall set replaced by `walls`.
#[inline]
pub fn with_walls(flags: Index, walls: Index) -> Index {
    (flags & !(PLANE_MASK << PLANE_SHIFT)) | (walls << PLANE_SHIFT)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn group_bits_round_trip_and_leave_the_low_flags_alone() {
        for g in 0..crate::boundary::motion::MAX_MOTIONS {
            let f = group_bits(g) | SURFACE | UNKNOWN | TOUCHES;
            assert_eq!(group_of(f), Some(g));
            assert_eq!(walls_of(f), 0);
        }
        assert_eq!(group_of(SURFACE | UNKNOWN), None);
    }

    #[test]
    fn wall_sets_round_trip_beside_the_other_bits() {
        let f = group_bits(2) | TOUCHES;
        let g = with_walls(f, 0b1010_0101);
        assert_eq!(walls_of(g), 0b1010_0101);
        assert_eq!(group_of(g), Some(2));
        assert_eq!(g & TOUCHES, TOUCHES);
        assert_eq!(with_walls(g, 0), f);
    }
}
