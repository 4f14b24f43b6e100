//! What a checkpoint saves ([`super::checkpoint`]): every value a step can read before
//! it writes it. The solver's other buffers are scratch, written before they are read
//! in every step.

use crate::index::Index;

use crate::memory::Fields;
use crate::neighbours::NeighbourLists;
use crate::real::Real;

/// The step-relevant state of a [`super::Solver`]: the particles, the neighbour lists
/// (their order fixes the order of every sum, and the Verlet skin reuses them over
/// several steps) with the grid cell of each particle at their build (the deflation's
/// coarse space groups unknowns by it), and the run's counters.
pub(crate) struct State<'a> {
    /// Particles in use (the first `n` slots of every per-particle array).
    pub n: usize,
    /// Simulated time (s).
    pub time: Real,
    /// Steps taken.
    pub steps: u64,
    /// Upper bound on how far any particle moved since the lists were built.
    pub moved: Real,
    /// Fluid particles retired by leaving the domain.
    pub retired: usize,
    /// Wall and dummy particles removed by their motion or by leaving the domain.
    pub walls_removed: usize,
    /// Fluid particles put back across mirror walls, over the run.
    pub put_back: usize,
    /// [`super::Solver::prepare`] has run.
    pub prepared: bool,
    /// The neighbour lists hold the rows of the current positions within the skin.
    pub lists_valid: bool,
    /// The particle fields.
    pub f: Fields<'a>,
    /// The neighbour lists.
    pub lists: NeighbourLists<'a>,
    /// The grid cell of each particle at the last list build.
    pub cell_of: &'a mut [Index],
}

impl<'a> State<'a> {
    /// The state before the first particle is added.
    pub fn empty(f: Fields<'a>, lists: NeighbourLists<'a>, cell_of: &'a mut [Index]) -> Self {
        State {
            n: 0,
            time: 0.0,
            steps: 0,
            moved: 0.0,
            retired: 0,
            walls_removed: 0,
            put_back: 0,
            prepared: false,
            lists_valid: false,
            f,
            lists,
            cell_of,
        }
    }
}
