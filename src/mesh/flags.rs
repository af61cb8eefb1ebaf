//! The layout of a triangle record's `flags` byte, in one table:
//!
//! | bits | name | meaning | written by |
//! |---|---|---|---|
//! | 0 | [`FLAG_MARKED`] | listed in the pending refinement marks | `topology` (marking) |
//! | 1 | [`FLAG_COARSEN`] | listed in the pending coarsening marks | `history` |
//! | 2-3 | [`LONGEST_MASK`] | the cached longest edge: its local index + 1, 0 = not computed yet | `topology` |
//! | 4-5 | [`ROT_MASK`] | a bisection child's rotation bits (`history`'s module documentation) | `topology` (splits), `history` (merges) |
//! | 6-7 | | unused | |
//!
//! A rotation of the record ([`super::Tri::rotated`]) drops the cached
//! longest edge and keeps the other bits.

/// The triangle is marked for refinement.
pub(crate) const FLAG_MARKED: u8 = 1;
/// The triangle is marked for coarsening.
pub(crate) const FLAG_COARSEN: u8 = 2;
/// The cached longest edge: refinement asks for it several times per
/// triangle.
pub(crate) const LONGEST_SHIFT: u8 = 2;
pub(crate) const LONGEST_MASK: u8 = 3 << LONGEST_SHIFT;
/// A bisection child's rotation: what a merge needs to restore its parent.
pub(in crate::mesh) const ROT_SHIFT: u8 = 4;
pub(in crate::mesh) const ROT_MASK: u8 = 3 << ROT_SHIFT;
