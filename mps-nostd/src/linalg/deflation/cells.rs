//! The coarse space's cells: which grid cells hold unknowns and how they are numbered,
//! the coarse index of each cell around an unknown's own, and `AZ` from the matrix.
//!
//! Every coupling of the PPE lies inside the neighbour-list radius, which is the cell
//! size, so an unknown couples only to the `3^D` cells around its own (offset slots
//! `s = 9 (oz + 1) + 3 (oy + 1) + (ox + 1)`, without the `oz` term in 2D; the own cell
//! is the middle slot and the opposite offset is slot `3^D - 1 - s`).

use crate::index::Index;

use crate::real::Real;
use super::{CoarseFailure, NONE};
use crate::linalg::upper::Upper;
use crate::neighbours::Grid;

/// Offset slots per unknown in `D` dimensions: the 3 x 3 or 3 x 3 x 3 cells around its
/// own.
pub const fn slots(d: usize) -> usize {
    if d == 3 {
        27
    } else {
        9
    }
}

/// Numbers the cells that hold unknowns with the shortest grid direction fastest and
/// the longest slowest (so `E` is banded: in 2D the half-bandwidth is at most
/// `min(nx, ny) + 1`, in 3D `a b + a + 1` for the two shortest sides `a <= b`); the
/// others get [`NONE`]. Returns how many are active.
pub(super) fn number_active_cells<const D: usize>(
    grid: &Grid,
    cell: &impl Fn(usize) -> usize,
    m: usize,
    active: &mut [Index],
) -> usize {
    active.fill(NONE);
    for k in 0..m {
        active[cell(k)] = 0;
    }
    let mut mc: Index = 0;
    let mut number = |c: usize| {
        if active[c] != NONE {
            active[c] = mc;
            mc += 1;
        }
    };
    if D == 3 {
        let n = [grid.nx, grid.ny, grid.nz];
        let stride = [1, grid.nx, grid.nx * grid.ny];
        // Axes by length, shortest first (ties in axis order).
        let mut axes = [0usize, 1, 2];
        axes.sort_unstable_by_key(|&a| (n[a], a));
        let [fast, mid, slow] = axes;
        for c2 in 0..n[slow] {
            for c1 in 0..n[mid] {
                for c0 in 0..n[fast] {
                    number(c0 * stride[fast] + c1 * stride[mid] + c2 * stride[slow]);
                }
            }
        }
    } else if grid.nx <= grid.ny {
        for c in 0..grid.cells() {
            number(c);
        }
    } else {
        for cx in 0..grid.nx {
            for cy in 0..grid.ny {
                number(cy * grid.nx + cx);
            }
        }
    }
    mc as usize
}

/// Fills the coarse indices of the cells around each unknown's cell (`mc` for cells
/// without unknowns or outside the grid) and zeroes `AZ`; returns the half-bandwidth of
/// `E`.
pub(super) fn neighbour_cells<const D: usize>(
    grid: &Grid,
    cell: &impl Fn(usize) -> usize,
    (m, mc): (usize, usize),
    active: &[Index],
    nb: &mut [Index],
    az: &mut [Real],
) -> usize {
    let slots = slots(D);
    let (nx, ny, nz) = (grid.nx as isize, grid.ny as isize, grid.nz as isize);
    let reach_z = if D == 3 { 1 } else { 0 };
    let mut bw = 0usize;
    for k in 0..m {
        let c = cell(k);
        let (cx, cy) = ((c % grid.nx) as isize, (c / grid.nx % grid.ny) as isize);
        let cz = (c / (grid.nx * grid.ny)) as isize;
        let own = active[c] as usize;
        let mut s = k * slots;
        for oz in -reach_z..=reach_z {
            for oy in -1..=1isize {
                for ox in -1..=1isize {
                    let (x, y, z) = (cx + ox, cy + oy, cz + oz);
                    let mut idx = mc as Index;
                    if (0..nx).contains(&x) && (0..ny).contains(&y) && (0..nz).contains(&z) {
                        let t = active[((z * ny + y) * nx + x) as usize];
                        if t != NONE {
                            idx = t;
                            bw = bw.max(own.abs_diff(t as usize));
                        }
                    }
                    nb[s] = idx;
                    az[s] = 0.0;
                    s += 1;
                }
            }
        }
    }
    bw
}

/// `AZ`: every stored coupling `(k, j)` adds to row `k` at `j`'s cell and to row `j` at
/// `k`'s (the opposite slot). `j`'s cell is the slot of `k`'s row in `nb` (from
/// [`neighbour_cells`]) that holds the coarse index of `j`'s own cell: active cells have
/// distinct indices, so the match is the offset, and no match means the two cells are
/// not neighbours.
pub(super) fn add_az<const D: usize>(
    a: &Upper,
    nb: &[Index],
    az: &mut [Real],
) -> Result<(), CoarseFailure> {
    let slots = slots(D);
    for k in 0..a.len() {
        az[k * slots + slots / 2] += a.diag[k];
        let cells = &nb[k * slots..(k + 1) * slots];
        for e in a.row(k) {
            let j = a.col[e] as usize;
            let cj = nb[j * slots + slots / 2];
            let s = cells
                .iter()
                .position(|&c| c == cj)
                .ok_or(CoarseFailure::NotNeighbours)?;
            az[k * slots + s] += a.val[e];
            az[j * slots + (slots - 1 - s)] += a.val[e];
        }
    }
    Ok(())
}
