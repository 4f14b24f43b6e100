//! The core's index word, [`Index`]: `u32`, or `u16` with the `u16` feature (half the
//! memory of the neighbour lists, the PPE's columns and every per-particle list, for a
//! microcontroller's SRAM). It is the element of the second arena
//! ([`crate::Solver::new`]): particle, cell and column numbers, counts, kinds and flags.
//! No floating-point value depends on it, so both widths give the same bits.
//! [`crate::Capacity::check_index_range`] refuses a capacity whose numbers do not fit.

/// The word of the index arena.
#[cfg(not(feature = "u16"))]
pub type Index = u32;
/// The word of the index arena.
#[cfg(feature = "u16")]
pub type Index = u16;

/// Bytes of an [`Index`].
pub const INDEX_BYTES: usize = core::mem::size_of::<Index>();

/// The largest number an [`Index`] holds.
pub const INDEX_MAX: usize = Index::MAX as usize;

/// Numbers the core reserves at the top of the range as markers (no cell, a particle
/// that is not an unknown, ...): particle, cell and unknown numbers stay below
/// `INDEX_MAX - RESERVED`.
pub const RESERVED: usize = 3;

/// An [`Index`] as a `u32` (a kind code, a checkpoint value): the identity with `u32`
/// indices, a widening with `u16`.
#[inline]
#[allow(clippy::useless_conversion)] // not useless with the `u16` feature
pub fn widen(i: Index) -> u32 {
    u32::from(i)
}

/// Index words per row start of the compressed PPE. A row start is a position among up
/// to `N K / 2` stored entries, which outgrows a `u16` long before the particle numbers
/// do (at 96 neighbour slots, past 1 365 particles), so with the `u16` feature it takes
/// two words (low half first) and holds any `u32`; with `u32` indices, one.
pub const START_WORDS: usize = 4 / INDEX_BYTES;

/// Row start `k` of `starts`, stored [`START_WORDS`] words each.
#[inline]
pub fn row_start(starts: &[Index], k: usize) -> usize {
    #[cfg(not(feature = "u16"))]
    return starts[k] as usize;
    #[cfg(feature = "u16")]
    return starts[2 * k] as usize | (starts[2 * k + 1] as usize) << 16;
}

/// Writes row start `k` of `starts` (`e` at most `u32::MAX`, which
/// [`crate::Capacity::check_index_range`] guarantees).
#[inline]
pub fn set_row_start(starts: &mut [Index], k: usize, e: usize) {
    #[cfg(not(feature = "u16"))]
    {
        starts[k] = e as Index;
    }
    #[cfg(feature = "u16")]
    {
        starts[2 * k] = e as Index;
        starts[2 * k + 1] = (e >> 16) as Index;
    }
}
