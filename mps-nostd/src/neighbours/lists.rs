//! Fixed-width neighbour lists, built from the grid by a counting sort.
//!
//! Particles are put into cells by a counting sort (stable in particle index), and each
//! particle's list is filled by visiting the 3 x 3 (2D) or 3 x 3 x 3 (3D) cells around
//! its own in a fixed order (x fastest, then y, then z; the cells beyond the radius
//! left out): the lists, and so every sum over them, are the same on every run and
//! target.

use crate::index::Index;

use crate::real::Real;
use super::grid::{Grid, NO_CELL};
use crate::error::{Error, Resource};
use crate::parallel::{Executor, BLOCK};
use crate::particles::{dot, Points};

/// Fixed-width neighbour lists: particle `i` owns slots `i*width .. i*width+count[i]`.
#[derive(Debug)]
pub struct NeighbourLists<'a> {
    /// Slots per particle.
    pub width: usize,
    /// Number of neighbours of each particle.
    pub count: &'a mut [Index],
    /// How many of them, listed first, lie within [`NeighbourLists::near_radius`].
    pub near: &'a mut [Index],
    /// Radius of the near part of every list (the small kernel radius plus the skin).
    pub near_radius: Real,
    /// Neighbour indices, `width` slots per particle.
    pub index: &'a mut [Index],
}

impl NeighbourLists<'_> {
    /// The neighbours of particle `i`.
    #[inline]
    pub fn of(&self, i: usize) -> &[Index] {
        let start = i * self.width;
        &self.index[start..start + self.count[i] as usize]
    }

    /// The neighbours of `i` that a model of kernel radius `re` needs: the near part of
    /// the list when `re` fits in it, else the whole list. Both keep the visiting order
    /// of the cells, so sums over them do not depend on which part was stored where.
    #[inline]
    pub fn within(&self, i: usize, re: Real) -> &[Index] {
        let start = i * self.width;
        let n = if re <= self.near_radius {
            self.near[i]
        } else {
            self.count[i]
        };
        &self.index[start..start + n as usize]
    }
}

/// Puts the particles `0..n` with `cell_of[i] != NO_CELL` into cells by counting sort.
///
/// On return `sorted[cell_start[c]..cell_start[c+1]]` are the particles of cell `c` in
/// increasing index order.
pub fn sort_into_cells(cell_of: &[Index], cell_start: &mut [Index], sorted: &mut [Index]) {
    for c in cell_start.iter_mut() {
        *c = 0;
    }
    for &c in cell_of {
        if c != NO_CELL {
            cell_start[c as usize + 1] += 1;
        }
    }
    for c in 1..cell_start.len() {
        cell_start[c] += cell_start[c - 1];
    }
    // Use cell_start[c] as a cursor, then shift back.
    for (i, &c) in cell_of.iter().enumerate() {
        if c != NO_CELL {
            let slot = &mut cell_start[c as usize];
            sorted[*slot as usize] = i as Index;
            *slot += 1;
        }
    }
    for c in (1..cell_start.len()).rev() {
        cell_start[c] = cell_start[c - 1];
    }
    cell_start[0] = 0;
}

/// Copies the positions of the particles in cell order, `by_cell[a][k]` the coordinate
/// `a` of particle `sorted[k]` (z only in 3D), so that a row's build reads the particles
/// of a cell from consecutive memory. The copies are exact: the lists are the same.
pub fn positions_by_cell<const D: usize>(
    pts: &Points<D>,
    sorted: &[Index],
    by_cell: [&mut [Real]; 3],
) {
    let [xs, ys, zs] = by_cell;
    for (k, &j) in sorted.iter().enumerate() {
        let r = pts.at(j as usize);
        (xs[k], ys[k]) = (r[0], r[1]);
        if D == 3 {
            zs[k] = r[2];
        }
    }
}

/// What the rows of the lists are built from.
struct Sources<'s, const D: usize, W, K> {
    grid: &'s Grid,
    pts: &'s Points<'s, D>,
    /// The positions of [`positions_by_cell`].
    by_cell: [&'s [Real]; 3],
    cell_of: &'s [Index],
    cell_start: &'s [Index],
    sorted: &'s [Index],
    radius: Real,
    r2max: Real,
    r2near: Real,
    wants_list: W,
    /// A row that is still current and is left as it is.
    keeps: K,
}

impl<const D: usize, W: Fn(usize) -> bool, K: Fn(usize) -> bool> Sources<'_, D, W, K> {
    /// Fills `row` (its `width` slots) with the neighbours of `i` if it wants a list:
    /// near ones from the front, far ones from the back, then the far ones moved behind
    /// the near ones in visiting order. Returns `(count, near)`; a count above the width
    /// leaves the row partly filled.
    fn fill_row(&self, i: usize, row: &mut [Index]) -> (usize, usize) {
        let c = self.cell_of[i];
        if c == NO_CELL || !(self.wants_list)(i) {
            return (0, 0);
        }
        let width = row.len();
        let (mut near, mut far) = (0usize, 0usize);
        let ri = self.pts.at(i);
        let [xs, ys, zs] = self.by_cell;
        self.grid
            .for_each_cell_within(c as usize, ri, self.radius, |cell| {
                let range = self.cell_start[cell] as usize..self.cell_start[cell + 1] as usize;
                for k in range {
                    let j = self.sorted[k];
                    if j as usize == i {
                        continue;
                    }
                    // r_j - r_i, the bits of `Points::offset`.
                    let dz = if D == 3 { zs[k] - ri[2] } else { 0.0 };
                    let d = [xs[k] - ri[0], ys[k] - ri[1], dz];
                    let r2 = dot::<D>(&d, &d);
                    if r2 >= self.r2max {
                        continue;
                    }
                    let is_near = r2 < self.r2near;
                    if near + far < width {
                        let slot = if is_near { near } else { width - 1 - far };
                        row[slot] = j;
                    }
                    if is_near {
                        near += 1;
                    } else {
                        far += 1;
                    }
                }
            });
        let count = near + far;
        if count <= width {
            row[width - far..].reverse();
            row.copy_within(width - far.., near);
        }
        (count, near)
    }
}

/// The rows `first..first + count.len()` of the lists: their slots, counts and near
/// counts.
struct Rows<'r> {
    first: usize,
    index: &'r mut [Index],
    count: &'r mut [Index],
    near: &'r mut [Index],
}

/// Fills `rows` block by block of [`BLOCK`] particles, halves of whole blocks handed to
/// `exec.join`; returns the first particle (in index order) whose list overflowed, with
/// the count it needed.
fn fill_rows<const D: usize, W: Fn(usize) -> bool + Sync, K: Fn(usize) -> bool + Sync>(
    exec: &dyn Executor,
    rows: Rows<'_>,
    width: usize,
    src: &Sources<'_, D, W, K>,
) -> Option<(usize, usize)> {
    let n = rows.count.len();
    if n <= BLOCK {
        let mut first_overflow = None;
        for k in 0..n {
            let i = rows.first + k;
            if (src.keeps)(i) {
                continue;
            }
            let (count, near) = src.fill_row(i, &mut rows.index[k * width..(k + 1) * width]);
            if count > width && first_overflow.is_none() {
                first_overflow = Some((i, count));
            }
            rows.count[k] = count.min(width) as Index;
            rows.near[k] = near.min(width) as Index;
        }
        return first_overflow;
    }
    let mid = n.div_ceil(BLOCK) / 2 * BLOCK;
    let (i1, i2) = rows.index.split_at_mut(mid * width);
    let (c1, c2) = rows.count.split_at_mut(mid);
    let (n1, n2) = rows.near.split_at_mut(mid);
    let (mut left, mut right) = (None, None);
    let first = rows.first;
    exec.join(
        &mut || {
            let rows = Rows {
                first,
                index: &mut *i1,
                count: &mut *c1,
                near: &mut *n1,
            };
            left = fill_rows(exec, rows, width, src);
        },
        &mut || {
            let rows = Rows {
                first: first + mid,
                index: &mut *i2,
                count: &mut *c2,
                near: &mut *n2,
            };
            right = fill_rows(exec, rows, width, src);
        },
    );
    left.or(right)
}

/// Fills the neighbour list of every particle `i` with `wants_list(i)`: all other
/// particles in a cell within `radius` (strictly closer than `radius`), those closer
/// than `lists.near_radius` first (near ones from the front of the row, far ones from
/// its back, in the same visiting order), so that the models of the small kernel radius
/// visit only those. Each particle's row is its own, so the particles are filled in
/// blocks on `exec`'s threads with the same lists as on one.
///
/// `by_cell` holds the positions in cell order ([`positions_by_cell`]). The rows with
/// `keeps(i)` are left as they are (rows the caller knows to be current).
///
/// Returns [`Error::Capacity`] naming the neighbours per particle if one list would
/// overflow, with the count the first such particle (in index order) needed.
#[allow(clippy::too_many_arguments)]
pub fn build_lists<const D: usize>(
    exec: &dyn Executor,
    grid: &Grid,
    (pts, by_cell): (&Points<D>, [&[Real]; 3]),
    (cell_of, cell_start, sorted): (&[Index], &[Index], &[Index]),
    radius: Real,
    wants_list: impl Fn(usize) -> bool + Sync,
    keeps: impl Fn(usize) -> bool + Sync,
    lists: &mut NeighbourLists<'_>,
) -> Result<(), Error> {
    let n = cell_of.len();
    let width = lists.width;
    let src = Sources {
        grid,
        pts,
        by_cell,
        cell_of,
        cell_start,
        sorted,
        radius,
        r2max: radius * radius,
        r2near: lists.near_radius * lists.near_radius,
        wants_list,
        keeps,
    };
    let rows = Rows {
        first: 0,
        index: &mut lists.index[..n * width],
        count: &mut lists.count[..n],
        near: &mut lists.near[..n],
    };
    match fill_rows(exec, rows, width, &src) {
        Some((_, need)) => Err(Error::Capacity {
            what: Resource::NeighboursPerParticle,
            need,
            capacity: width,
        }),
        None => Ok(()),
    }
}
