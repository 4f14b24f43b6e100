//! FNV-1a digest of the state, for bit-for-bit comparison of runs.

use crate::real::Real;
/// 64-bit FNV-1a, fed eight bytes at a time in little-endian order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fnv1a(pub u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    /// Feeds one 64-bit word.
    #[inline]
    pub fn word(&mut self, w: u64) {
        for byte in w.to_le_bytes() {
            self.0 ^= byte as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// Feeds the bits of a `Real` (so `-0.0` and `0.0` differ, as they should here).
    #[inline]
    pub fn float(&mut self, x: Real) {
        self.word(crate::real::to_word(x));
    }
}
