//! Fixed-width neighbour lists, built from the grid by a counting sort.
//!
//! Particles are put into cells by a counting sort (stable in particle index), and each
//! particle's list is filled by visiting the 3 x 3 (2D) or 3 x 3 x 3 (3D) cells around
//! its own in a fixed order (x fastest, then y, then z):
//! the lists, and so every sum over them, are the same on every run and target.

use super::grid::{Grid, NO_CELL};
use crate::error::{Error, Resource};
use crate::particles::{dot, Points};

/// Fixed-width neighbour lists: particle `i` owns slots `i*width .. i*width+count[i]`.
#[derive(Debug)]
pub struct NeighbourLists<'a> {
    /// Slots per particle.
    pub width: usize,
    /// Number of neighbours of each particle.
    pub count: &'a mut [u32],
    /// How many of them, listed first, lie within [`NeighbourLists::near_radius`].
    pub near: &'a mut [u32],
    /// Radius of the near part of every list (the small kernel radius plus the skin).
    pub near_radius: f64,
    /// Neighbour indices, `width` slots per particle.
    pub index: &'a mut [u32],
}

impl NeighbourLists<'_> {
    /// The neighbours of particle `i`.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        let start = i * self.width;
        &self.index[start..start + self.count[i] as usize]
    }

    /// The neighbours of `i` that a model of kernel radius `re` needs: the near part of
    /// the list when `re` fits in it, else the whole list. Both keep the visiting order
    /// of the cells, so sums over them do not depend on which part was stored where.
    #[inline]
    pub fn within(&self, i: usize, re: f64) -> &[u32] {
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
pub fn sort_into_cells(cell_of: &[u32], cell_start: &mut [u32], sorted: &mut [u32]) {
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
            sorted[*slot as usize] = i as u32;
            *slot += 1;
        }
    }
    for c in (1..cell_start.len()).rev() {
        cell_start[c] = cell_start[c - 1];
    }
    cell_start[0] = 0;
}

/// Fills the neighbour list of every particle `i` with `wants_list(i)`: all other
/// particles in a cell within `radius` (strictly closer than `radius`), those closer
/// than `lists.near_radius` first (near ones from the front of the row, far ones from
/// its back, in the same visiting order), so that the models of the small kernel radius
/// visit only those.
///
/// Returns [`Error::Capacity`] naming the neighbours per particle if one list would
/// overflow, with the count that particle needed.
#[allow(clippy::too_many_arguments)]
pub fn build_lists<const D: usize>(
    grid: &Grid,
    pts: &Points<D>,
    cell_of: &[u32],
    cell_start: &[u32],
    sorted: &[u32],
    radius: f64,
    wants_list: impl Fn(usize) -> bool,
    lists: &mut NeighbourLists<'_>,
) -> Result<(), Error> {
    let r2max = radius * radius;
    let r2near = lists.near_radius * lists.near_radius;
    let width = lists.width;
    for (i, &c) in cell_of.iter().enumerate() {
        let mut count = 0usize;
        let mut near = 0usize;
        if c != NO_CELL && wants_list(i) {
            // One pass: near neighbours fill the row from the front, far ones from the
            // back; the far ones are then moved behind the near ones in visiting order.
            let row = &mut lists.index[i * width..(i + 1) * width];
            let mut far = 0usize;
            grid.for_each_cell_around(c as usize, |cell| {
                let range = cell_start[cell] as usize..cell_start[cell + 1] as usize;
                for &j in &sorted[range] {
                    if j as usize == i {
                        continue;
                    }
                    let d = pts.offset(i, j as usize);
                    let r2 = dot::<D>(&d, &d);
                    if r2 >= r2max {
                        continue;
                    }
                    let is_near = r2 < r2near;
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
            count = near + far;
            if count <= width {
                row[width - far..].reverse();
                row.copy_within(width - far.., near);
            }
        }
        if count > width {
            return Err(Error::Capacity {
                what: Resource::NeighboursPerParticle,
                need: count,
                capacity: width,
            });
        }
        lists.count[i] = count as u32;
        lists.near[i] = near as u32;
    }
    Ok(())
}
