//! The neighbour phase: the lists are rebuilt when some pair may have closed in by more
//! than the Verlet skin, and particles that left the grid domain are retired.

use super::{points, Solver};
use crate::error::Error;
use crate::neighbours::{lists, NO_CELL};
use crate::parallel::Executor;
use crate::particles::{DUMMY, FLUID, RETIRED};

impl<const D: usize> Solver<'_, D> {
    /// Rebuilds the neighbour lists when they are stale: not yet built, or some pair may
    /// have closed in by more than the skin. Retires particles outside the domain
    /// (fluid ones are counted as retired, wall and dummy ones as removed walls).
    /// Returns the number of rebuilds (0 or 1). The lists are filled in blocks on
    /// `exec` ([`lists::build_lists`]).
    pub(super) fn ensure_lists(&mut self, exec: &dyn Executor) -> Result<usize, Error> {
        let skin = self.params.skin_ratio * self.params.l0;
        if self.lists_valid && 2.0 * self.moved <= skin {
            return Ok(0);
        }
        self.retire_outside();
        let n = self.n;
        let (f, s) = (&self.f, &mut self.sort);
        lists::sort_into_cells(&s.cell_of[..n], s.cell_start, &mut s.sorted[..n]);
        let kind = &*f.kind;
        let pts = points!(f, n);
        lists::build_lists(
            exec,
            &self.grid,
            &pts,
            &s.cell_of[..n],
            s.cell_start,
            &s.sorted[..n],
            self.params.list_radius(),
            |i| kind[i] != DUMMY,
            &mut self.lists,
        )?;
        self.lists_valid = true;
        self.moved = 0.0;
        Ok(1)
    }

    /// Puts every particle into its grid cell; one outside the grid is retired: frozen
    /// at rest with `P = 0` and no flags, in no cell.
    fn retire_outside(&mut self) {
        let f = &mut self.f;
        for i in 0..self.n {
            if f.kind[i] == RETIRED {
                self.sort.cell_of[i] = NO_CELL;
                continue;
            }
            let z = if D == 3 { f.z[i] } else { self.grid.origin_z };
            match self.grid.cell_of_point(f.x[i], f.y[i], z) {
                Some(c) => self.sort.cell_of[i] = c as u32,
                None => {
                    if f.kind[i] == FLUID {
                        self.retired += 1;
                    } else {
                        self.walls_removed += 1;
                    }
                    f.kind[i] = RETIRED;
                    self.sort.cell_of[i] = NO_CELL;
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
