//! Checkpoints: the whole step-relevant state of a [`Solver`] as a stream of `u64` words,
//! so that a run restored from it continues with the same bits as the run that wrote it.
//!
//! "Step-relevant" means every value a step can read before it writes it: the
//! solver's [`super::state::State`], which a checkpoint saves whole and nothing else.
//! The work arrays (`b`, `r`, `z`, `d`, `q`, `inv_diag`, `diag`, `coef`, the
//! compressed PPE, the coarse space, the grid sort, the unknown list, the group search)
//! are written before they are read in every step and are not saved: the CG vectors are
//! dense over the unknowns and filled at the start of each solve.
//!
//! The per-particle arrays are listed once, in [`carried_arrays!`]: an array added to
//! the solver that carries state from one step to the next is one line there.
//!
//! Stream layout (all `u64`; `u32` values are packed two to a word, low half first; an
//! [`crate::Index`] is written as a `u32` value):
//!
//! ```text
//! MAGIC, VERSION, params hash, capacity (particles, neighbours, cells, dimension,
//! coarse space 0 or 1), index bytes (4, or 2 with the `u16` feature), n,
//! time bits, steps, moved bits, retired, walls removed, put back, state bits
//! (1 prepared, 2 lists_valid),
//! the Real arrays (n words each; z and w in 3D only), the index arrays (n values each),
//! the neighbour indices (count_i values for each particle i, in order),
//! FNV-1a checksum of all the words before it
//! ```
//!
//! The params hash is [`crate::Params::fingerprint`], FNV-1a over the bits of every
//! field, so a checkpoint is refused by a solver whose parameters differ in any bit.

use super::Solver;
use crate::digest::Fnv1a;
use crate::error::{CheckpointError as Refused, Error};
use crate::index::INDEX_BYTES;
use crate::memory::Capacity;
use words::{Reader, Writer};

mod fingerprint;
mod words;

/// First word of a checkpoint stream: `"MPSCKPT\0"` read as little-endian.
pub const MAGIC: u64 = u64::from_le_bytes(*b"MPSCKPT\0");
/// Format version; raised whenever the stream layout or the saved fields change.
pub const VERSION: u64 = 10;

/// Calls `$real!(slice)` for each `Real` array and then `$index!(slice)` for each [`crate::Index`]
/// array that carries state from one step to the next, in stream order. This is the
/// one list of saved arrays; see the module notes for what belongs in it.
macro_rules! carried_arrays {
    ($s:ident, $real:ident, $index:ident) => {
        $real!($s.state.f.x);
        $real!($s.state.f.y);
        $real!($s.state.f.z);
        $real!($s.state.f.u);
        $real!($s.state.f.v);
        $real!($s.state.f.w);
        $real!($s.state.f.p);
        $real!($s.state.f.nd);
        $index!($s.state.f.kind);
        $index!($s.state.f.flags);
        $index!($s.state.lists.count);
        $index!($s.state.lists.near);
        $index!($s.state.cell_of);
    };
}

/// The capacity recorded in a checkpoint stream, so that a host can size the arenas
/// before [`Solver::restore_state`]; `None` if `words` does not start like a checkpoint
/// of this version.
pub fn stream_capacity(words: &[u64]) -> Option<Capacity> {
    match *words {
        [MAGIC, VERSION, _, particles, neighbours, cells, dimension, coarse, ..] => {
            Some(Capacity {
                particles: usize::try_from(particles).ok()?,
                neighbours: usize::try_from(neighbours).ok()?,
                cells: usize::try_from(cells).ok()?,
                dimension: usize::try_from(dimension).ok()?,
                coarse: match coarse {
                    0 => false,
                    1 => true,
                    _ => return None,
                },
            })
        }
        _ => None,
    }
}

impl<const D: usize> Solver<'_, D> {
    /// Writes the step-relevant state as a stream of words into `sink` (layout in the
    /// module notes of `solver::checkpoint`). Restoring it with
    /// [`Solver::restore_state`] into a solver of the same parameters and capacity
    /// gives a solver whose further steps are bit-identical to this one's.
    pub fn save_state(&self, sink: &mut impl FnMut(u64)) {
        let n = self.state.n;
        let mut w = Writer {
            sink,
            sum: Fnv1a::default(),
            half: None,
        };
        w.word(MAGIC);
        w.word(VERSION);
        w.word(self.params.fingerprint());
        w.word(self.capacity.particles as u64);
        w.word(self.capacity.neighbours as u64);
        w.word(self.capacity.cells as u64);
        w.word(self.capacity.dimension as u64);
        w.word(u64::from(self.capacity.coarse));
        w.word(INDEX_BYTES as u64);
        w.word(n as u64);
        w.real(self.state.time);
        w.word(self.state.steps);
        w.real(self.state.moved);
        w.word(self.state.retired as u64);
        w.word(self.state.walls_removed as u64);
        w.word(self.state.put_back as u64);
        w.word(u64::from(self.state.prepared) | u64::from(self.state.lists_valid) << 1);
        macro_rules! put_real {
            ($a:expr) => {
                for &v in &$a[..n.min($a.len())] {
                    w.real(v);
                }
            };
        }
        macro_rules! put_index {
            ($a:expr) => {
                for &v in &$a[..n] {
                    w.index(v);
                }
            };
        }
        carried_arrays!(self, put_real, put_index);
        for i in 0..n {
            for &j in self.state.lists.of(i) {
                w.index(j);
            }
        }
        w.flush_half();
        let sum = w.sum.0;
        (w.sink)(sum);
    }

    /// Replaces the state with the one saved by [`Solver::save_state`], read from
    /// `words`. The stream is refused with [`Error::Checkpoint`] when its magic word,
    /// version, parameter hash or capacity differ from this solver's, when it is
    /// truncated, when a value is out of range (a kind code, a neighbour count beyond
    /// the capacity, a neighbour index beyond the particle count) or when its checksum
    /// does not match. After an error the solver holds no particles and is not
    /// prepared (a `step` is then an [`Error::State`]); restore again or build anew.
    pub fn restore_state(&mut self, words: &mut impl Iterator<Item = u64>) -> Result<(), Error> {
        self.rows_known = false;
        let result = self.restore_inner(words);
        if result.is_err() {
            self.state.n = 0;
            self.state.prepared = false;
            self.state.lists_valid = false;
        }
        result
    }

    fn restore_inner(&mut self, words: &mut impl Iterator<Item = u64>) -> Result<(), Error> {
        let mut r = Reader {
            words,
            sum: Fnv1a::default(),
            half: None,
        };
        if r.word()? != MAGIC {
            return Err(Error::Checkpoint(Refused::BadMagic));
        }
        if r.word()? != VERSION {
            return Err(Error::Checkpoint(Refused::Version));
        }
        if r.word()? != self.params.fingerprint() {
            return Err(Error::Checkpoint(Refused::Params));
        }
        let cap = [
            self.capacity.particles,
            self.capacity.neighbours,
            self.capacity.cells,
            self.capacity.dimension,
            usize::from(self.capacity.coarse),
        ];
        for c in cap {
            if r.word()? != c as u64 {
                return Err(Error::Checkpoint(Refused::Capacity));
            }
        }
        if r.word()? != INDEX_BYTES as u64 {
            return Err(Error::Checkpoint(Refused::IndexWidth));
        }
        let n = r.word()?;
        if n > self.capacity.particles as u64 {
            return Err(Error::Checkpoint(Refused::ParticleCount));
        }
        let n = n as usize;
        self.state.n = n;
        self.state.time = r.real()?;
        self.state.steps = r.word()?;
        self.state.moved = r.real()?;
        self.state.retired = r.word()? as usize;
        self.state.walls_removed = r.word()? as usize;
        self.state.put_back = r.word()? as usize;
        let state = r.word()?;
        self.state.prepared = state & 1 != 0;
        self.state.lists_valid = state & 2 != 0;
        macro_rules! get_real {
            ($a:expr) => {
                let len = n.min($a.len());
                for v in &mut $a[..len] {
                    *v = r.real()?;
                }
            };
        }
        macro_rules! get_index {
            ($a:expr) => {
                for v in &mut $a[..n] {
                    *v = r.index()?;
                }
            };
        }
        carried_arrays!(self, get_real, get_index);
        let width = self.state.lists.width;
        for i in 0..n {
            if self.state.f.kind[i] > crate::particles::RETIRED {
                return Err(Error::Checkpoint(Refused::KindCode));
            }
            let count = self.state.lists.count[i] as usize;
            if count > width {
                return Err(Error::Checkpoint(Refused::NeighbourCount));
            }
            for slot in i * width..i * width + count {
                let j = r.index()?;
                if j as usize >= n {
                    return Err(Error::Checkpoint(Refused::NeighbourIndex));
                }
                self.state.lists.index[slot] = j;
            }
        }
        let expected = r.sum.0;
        let sum = r
            .words
            .next()
            .ok_or(Error::Checkpoint(Refused::Truncated))?;
        if sum != expected {
            return Err(Error::Checkpoint(Refused::Checksum));
        }
        if r.words.next().is_some() {
            return Err(Error::Checkpoint(Refused::TrailingWords));
        }
        // The saved rows are those of the saved build, so the next build may keep the
        // still ones as the saving run would have.
        self.rows_known = self.state.lists_valid;
        Ok(())
    }
}

#[cfg(test)]
mod tests;
