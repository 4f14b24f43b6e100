//! The word stream of a checkpoint: `u64` words, `u32` values packed two to a word (low
//! half first), with a running FNV-1a checksum on both sides.

use crate::digest::Fnv1a;
use crate::error::{CheckpointError as Refused, Error};
use crate::index::Index;

/// Emits words, packing `u32` values in pairs, and keeps the running checksum.
pub(super) struct Writer<'s, F: FnMut(u64)> {
    pub(super) sink: &'s mut F,
    pub(super) sum: Fnv1a,
    pub(super) half: Option<u32>,
}

impl<F: FnMut(u64)> Writer<'_, F> {
    pub(super) fn word(&mut self, w: u64) {
        self.flush_half();
        self.sum.word(w);
        (self.sink)(w);
    }
    /// A [`crate::Real`] as one word ([`crate::real::to_word`]).
    pub(super) fn real(&mut self, x: crate::Real) {
        self.word(crate::real::to_word(x));
    }
    /// An [`Index`] as the low half of a `u32` value.
    pub(super) fn index(&mut self, v: Index) {
        self.u32(crate::index::widen(v));
    }
    pub(super) fn u32(&mut self, v: u32) {
        match self.half.take() {
            None => self.half = Some(v),
            Some(lo) => {
                let w = lo as u64 | (v as u64) << 32;
                self.sum.word(w);
                (self.sink)(w);
            }
        }
    }
    pub(super) fn flush_half(&mut self) {
        if let Some(lo) = self.half.take() {
            self.sum.word(lo as u64);
            (self.sink)(lo as u64);
        }
    }
}

/// Reads words, unpacking `u32` pairs, and keeps the running checksum.
pub(super) struct Reader<'s, I: Iterator<Item = u64>> {
    pub(super) words: &'s mut I,
    pub(super) sum: Fnv1a,
    pub(super) half: Option<u32>,
}

impl<I: Iterator<Item = u64>> Reader<'_, I> {
    pub(super) fn raw(&mut self) -> Result<u64, Error> {
        let w = self
            .words
            .next()
            .ok_or(Error::Checkpoint(Refused::Truncated))?;
        self.sum.word(w);
        Ok(w)
    }
    pub(super) fn word(&mut self) -> Result<u64, Error> {
        self.half = None;
        self.raw()
    }
    /// A [`crate::Real`] from one word; a word of the other precision is refused.
    pub(super) fn real(&mut self) -> Result<crate::Real, Error> {
        crate::real::from_word(self.word()?).ok_or(Error::Checkpoint(Refused::Precision))
    }
    /// An [`Index`] from a `u32` value; one beyond this build's width is refused.
    pub(super) fn index(&mut self) -> Result<Index, Error> {
        Index::try_from(self.u32()?).map_err(|_| Error::Checkpoint(Refused::IndexWidth))
    }
    pub(super) fn u32(&mut self) -> Result<u32, Error> {
        match self.half.take() {
            Some(hi) => Ok(hi),
            None => {
                let w = self.raw()?;
                self.half = Some((w >> 32) as u32);
                Ok(w as u32)
            }
        }
    }
}
