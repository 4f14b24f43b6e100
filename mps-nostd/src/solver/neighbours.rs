//! The neighbour phase: the lists are rebuilt when some pair may have closed in by more
//! than the Verlet skin, and particles that left the grid domain are retired.

use crate::index::Index;

use super::{points, Solver, StepStats};
use crate::error::Error;
use crate::neighbours::{lists, NO_CELL};
use crate::parallel::{each_particle, Executor};
use crate::particles::flags::group_of;
use crate::particles::{DUMMY, FLUID, RETIRED, WALL};

/// A still particle's row that holds a moving particle (built in the first pass).
const MOVED_IN: Index = 1;
/// A still particle's row that a moving particle's new row reaches (built in the
/// second pass).
const REACHED: Index = 2;

/// Whether particle `i` is still: a wall or dummy particle in no motion.
#[inline]
fn still(kind: &[Index], flags: &[Index], i: usize) -> bool {
    (kind[i] == WALL || kind[i] == DUMMY) && group_of(flags[i]).is_none()
}

/// The rows a pass of the list build builds.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Pass {
    /// Every row.
    Every,
    /// Every row but those of still particles whose old row holds still ones only.
    AllButStill,
    /// The rows marked [`REACHED`].
    Reached,
}

impl<const D: usize> Solver<'_, D> {
    /// [`Solver::ensure_lists`] within a step, counted in `stats`.
    pub(super) fn refresh_lists(
        &mut self,
        exec: &dyn Executor,
        stats: &mut StepStats,
    ) -> Result<(), Error> {
        if let Some(kept) = self.ensure_lists(exec)? {
            stats.list_builds += 1;
            stats.rows_kept += kept;
        }
        Ok(())
    }

    /// Rebuilds the neighbour lists when they are stale: not yet built, or some pair may
    /// have closed in by more than the skin. Retires particles outside the domain
    /// (fluid ones are counted as retired, wall and dummy ones as removed walls).
    /// Returns `None` when the lists were current, else the number of rows the rebuild
    /// kept. The lists are filled in blocks on `exec` ([`lists::build_lists`]).
    ///
    /// A still particle (a wall or dummy particle in no motion) that had no moving
    /// particle in its row and has none within the radius now keeps its row: it holds
    /// the same still particles as before, in the same visiting order, so it is the row
    /// a full build gives. The first pass builds every other row but those of still
    /// particles whose old row holds only still ones; the second builds the rows of the
    /// still particles that a moving particle's new row reaches (the radius test is
    /// symmetric). Dry walls ahead of a flow and high tank walls are then not rebuilt.
    /// With prescribed wall motions every row is built: a moving dummy has no row to
    /// reach its still neighbours by.
    pub(super) fn ensure_lists(&mut self, exec: &dyn Executor) -> Result<Option<usize>, Error> {
        let skin = self.params.skin_ratio * self.params.l0;
        if self.state.lists_valid && 2.0 * self.state.moved <= skin {
            return Ok(None);
        }
        self.retire_outside();
        self.sort_into_cells();
        let known = self.rows_known && self.params.motions.iter().all(Option::is_none);
        self.rows_known = false;
        let mut kept = 0;
        if known {
            self.mark_moved_in(exec);
            self.build_rows(exec, Pass::AllButStill)?;
            kept = self.mark_reached();
            self.build_rows(exec, Pass::Reached)?;
        } else {
            self.build_rows(exec, Pass::Every)?;
        }
        self.rows_known = true;
        self.state.lists_valid = true;
        self.state.moved = 0.0;
        Ok(Some(kept))
    }

    /// The counting sort into cells, and the positions in cell order
    /// ([`lists::positions_by_cell`]) in the scratch vectors of
    /// [`crate::memory::Vectors::components`].
    fn sort_into_cells(&mut self) {
        let (n, f, s) = (self.state.n, &self.state.f, &mut self.sort);
        lists::sort_into_cells(&self.state.cell_of[..n], s.cell_start, &mut s.sorted[..n]);
        let listed = s.cell_start[s.cell_start.len() - 1] as usize;
        let by_cell = self.vec.components().map(|c| &mut c[..listed]);
        lists::positions_by_cell(&points!(f, n), &s.sorted[..listed], by_cell);
    }

    /// Marks each still particle whose row holds a particle that is not still
    /// ([`MOVED_IN`]; 0 otherwise), in the work list `label`.
    fn mark_moved_in(&mut self, exec: &dyn Executor) {
        let (kind, flags, lists) = (&*self.state.f.kind, &*self.state.f.flags, &self.state.lists);
        each_particle(exec, &mut self.ppe.label[..self.state.n], |i, m| {
            let moved_in = lists.of(i).iter().any(|&j| !still(kind, flags, j as usize));
            *m = if still(kind, flags, i) && moved_in {
                MOVED_IN
            } else {
                0
            };
        });
    }

    /// Marks [`REACHED`] the still particles with a row that the new row of a particle
    /// that is not still reaches and the first pass kept; returns how many rows stay
    /// kept.
    fn mark_reached(&mut self) -> usize {
        let (n, kind, flags) = (self.state.n, &*self.state.f.kind, &*self.state.f.flags);
        let mark = &mut self.ppe.label[..n];
        for i in (0..n).filter(|&i| !still(kind, flags, i)) {
            for &j in self.state.lists.of(i) {
                let j = j as usize;
                if still(kind, flags, j) && kind[j] != DUMMY && mark[j] == 0 {
                    mark[j] = REACHED;
                }
            }
        }
        let kept = |i: usize| kind[i] != DUMMY && still(kind, flags, i) && mark[i] == 0;
        (0..n).filter(|&i| kept(i)).count()
    }

    /// Builds the rows of `pass` from the sort of [`Solver::sort_into_cells`].
    fn build_rows(&mut self, exec: &dyn Executor, pass: Pass) -> Result<(), Error> {
        let (n, f, s) = (self.state.n, &self.state.f, &self.sort);
        let (kind, flags, mark) = (&*f.kind, &*f.flags, &self.ppe.label[..n]);
        let listed = s.cell_start[s.cell_start.len() - 1] as usize;
        let by_cell = self.vec.components().map(|c| &c[..listed]);
        let keeps = |i: usize| match pass {
            Pass::Every => false,
            Pass::AllButStill => still(kind, flags, i) && mark[i] == 0,
            Pass::Reached => mark[i] != REACHED,
        };
        lists::build_lists(
            exec,
            &self.grid,
            (&points!(f, n), by_cell),
            (&self.state.cell_of[..n], &*s.cell_start, &s.sorted[..n]),
            self.params.list_radius(),
            |i| kind[i] != DUMMY,
            keeps,
            &mut self.state.lists,
        )
    }

    /// Puts every particle into its grid cell; one outside the grid is retired: frozen
    /// at rest with `P = 0` and no flags, in no cell.
    fn retire_outside(&mut self) {
        let st = &mut self.state;
        let f = &mut st.f;
        for i in 0..st.n {
            if f.kind[i] == RETIRED {
                st.cell_of[i] = NO_CELL;
                continue;
            }
            let z = if D == 3 { f.z[i] } else { self.grid.origin_z };
            match self.grid.cell_of_point(f.x[i], f.y[i], z) {
                Some(c) => st.cell_of[i] = c as Index,
                None => {
                    if f.kind[i] == FLUID {
                        st.retired += 1;
                    } else {
                        st.walls_removed += 1;
                    }
                    f.kind[i] = RETIRED;
                    st.cell_of[i] = NO_CELL;
                    f.u[i] = 0.0;
                    f.v[i] = 0.0;
                    if D == 3 {
                        f.w[i] = 0.0;
                    }
                    f.p[i] = 0.0;
                    f.flags[i] = 0;
                }
            }
        }
    }
}
