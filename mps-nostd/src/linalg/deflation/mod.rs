//! The coarse space of the deflated CG ([`super::cg`]): one piecewise-constant function
//! per neighbour-grid cell that holds PPE unknowns, in 2D and in 3D.
//!
//! With `Z` the `m x mc` matrix whose column `C` is 1 on the unknowns of cell `C`, the
//! deflated CG needs `AZ` (each unknown couples only to the `3^D` cells around its own,
//! because every coupling lies inside the neighbour-list radius, which is the cell size:
//! 9 values per unknown in 2D, 27 in 3D; `deflation/cells.rs`) and the coarse matrix
//! `E = Z^T A Z`, a 9- or 27-point stencil on the active cells. The active cells are numbered with the
//! shortest grid direction fastest, so `E` is banded (half-bandwidth at most
//! `min(nx, ny) + 1` in 2D, `a b + a + 1` in 3D for the two shortest sides `a <= b`), and
//! is factorised by a banded Cholesky once per step (`mc * bw^2 / 2` multiply-adds:
//! about 3e6 for 20k particles in 2D). All storage is fixed: see [`crate::memory`].

use crate::index::Index;

use crate::real::Real;
mod band;
mod cells;

pub use cells::slots;

use super::upper::Upper;
use crate::neighbours::Grid;

/// Marks a cell without unknowns.
const NONE: Index = Index::MAX;

/// Why the coarse space could not be built (the solve then runs with Jacobi alone).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoarseFailure {
    /// A coupling between cells that are not neighbours (cannot happen with lists built
    /// on the grid).
    NotNeighbours,
    /// The banded Cholesky met a non-positive pivot (round-off on a near-singular `E`).
    NotPositive,
    /// The band does not fit the preallocated storage.
    Band,
}

/// The size of a factorised coarse space: what [`setup`] found, enough to open the
/// factor again in its buffers ([`CoarseSpace::open`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CoarseShape {
    /// Coarse unknowns (active cells); index `mc` is a sink slot that stays 0.
    pub mc: usize,
    /// Half-bandwidth of `E` in the active numbering.
    pub bw: usize,
}

/// The fixed buffers a coarse space is built in (sizes in [`crate::memory`]).
pub struct CoarseBuffers<'a> {
    /// Work list, one slot per grid cell.
    pub active: &'a mut [Index],
    /// For unknown `k` and offset slot `s`: the coarse index of the cell at that offset
    /// from `k`'s cell (`mc` when it has no unknowns); [`slots`] per unknown.
    pub nb: &'a mut [Index],
    /// `(AZ)_{k, nb[slots k + s]}`, [`slots`] per unknown.
    pub az: &'a mut [Real],
    /// Lower band of the Cholesky factor of `E`, row `C` at `C (bw + 1)`, column
    /// `C - bw + t` in slot `t`; [`band_words`] of the grid.
    pub band: &'a mut [Real],
    /// Coarse vector (`mc + 1` entries used, the last one the sink); cells + 1.
    pub g: &'a mut [Real],
}

/// A factorised coarse space of a `D`-dimensional grid opened on its buffers: what CG
/// applies.
pub struct CoarseSpace<'a, const D: usize> {
    /// Coarse unknowns (active cells); index `mc` is a sink slot that stays 0.
    pub mc: usize,
    /// Half-bandwidth of `E` in the active numbering.
    pub bw: usize,
    nb: &'a [Index],
    az: &'a [Real],
    band: &'a [Real],
    g: &'a mut [Real],
}

/// Integer square root (largest `s` with `s * s <= n`), usable in constants.
pub const fn isqrt(n: usize) -> usize {
    if n < 2 {
        return n;
    }
    let mut lo = 1usize;
    // sqrt(usize::MAX) < 2^(bits/2), on 32- and 64-bit targets alike.
    let half = 1usize << (usize::BITS / 2);
    let mut hi = if n < half { n } else { half - 1 };
    while lo < hi {
        let mid = lo + (hi - lo).div_ceil(2);
        if mid <= n / mid {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    lo
}

/// Integer cube root (largest `s` with `s^3 <= n`), usable in constants.
pub const fn icbrt(n: usize) -> usize {
    let mut s = 0usize;
    // (s + 1)^3 <= n without overflow: s + 1 <= n / (s + 1)^2.
    while s < n && (s + 1) * (s + 1) <= n / (s + 1) {
        s += 1;
    }
    s
}

/// `Real` words of the band for a 2D grid of `cells` cells: `cells * (isqrt(cells) +
/// 2)`, since `min(nx, ny) <= isqrt(nx ny)`.
pub const fn band_words(cells: usize) -> usize {
    cells * (isqrt(cells) + 2)
}

/// `Real` words of the band for a 3D grid of `cells = a b c` cells (`a <= b <= c`):
/// `cells * (isqrt(cells q) + q + 2)` with `q = icbrt(cells)`, since `a <= q` and
/// `(a b)^2 <= a b c a`, or `None` when it does not fit a `usize`.
pub const fn band_words_3d(cells: usize) -> Option<usize> {
    let q = icbrt(cells);
    let Some(cq) = cells.checked_mul(q) else {
        return None;
    };
    cells.checked_mul(isqrt(cq) + q + 2)
}

/// Builds the coarse space for the unknowns whose grid cells are `cell(k)` and the
/// matrix `a`, and factorises `E`, in the buffers `buf` ([`slots`]`(D)` per unknown).
pub fn setup<const D: usize>(
    grid: &Grid,
    cell: impl Fn(usize) -> usize,
    a: &Upper,
    buf: &mut CoarseBuffers,
) -> Result<CoarseShape, CoarseFailure> {
    let m = a.len();
    let active = &mut buf.active[..grid.cells()];
    let mc = cells::number_active_cells::<D>(grid, &cell, m, active);
    let bw = cells::neighbour_cells::<D>(grid, &cell, (m, mc), active, buf.nb, buf.az);
    cells::add_az::<D>(a, buf.nb, buf.az)?;
    let shape = CoarseShape { mc, bw };
    if mc * (bw + 1) > buf.band.len() || mc + 1 > buf.g.len() {
        return Err(CoarseFailure::Band);
    }
    let band = &mut buf.band[..mc * (bw + 1)];
    coarse_matrix::<D>(m, shape, buf.nb, buf.az, band);
    band::cholesky(mc, bw, band)?;
    Ok(shape)
}

/// `E = Z^T (AZ)`, its lower band.
fn coarse_matrix<const D: usize>(
    m: usize,
    shape: CoarseShape,
    nb: &[Index],
    az: &[Real],
    band: &mut [Real],
) {
    let (mc, bw, slots) = (shape.mc, shape.bw, slots(D));
    let width = bw + 1;
    band.fill(0.0);
    for k in 0..m {
        let own = nb[k * slots + slots / 2] as usize;
        for s in 0..slots {
            let t = nb[k * slots + s] as usize;
            if t < mc && t <= own {
                band[own * width + (t + bw - own)] += az[k * slots + s];
            }
        }
    }
}

impl<'a, const D: usize> CoarseSpace<'a, D> {
    /// The coarse space of `shape` factorised in `buf` by [`setup`] (for the same
    /// matrix and unknowns).
    pub fn open(shape: CoarseShape, buf: &'a mut CoarseBuffers) -> Self {
        CoarseSpace {
            mc: shape.mc,
            bw: shape.bw,
            nb: buf.nb,
            az: buf.az,
            band: buf.band,
            g: buf.g,
        }
    }

    /// `g = Z^T v`.
    pub fn restrict(&mut self, v: &[Real]) {
        self.g[..=self.mc].fill(0.0);
        let slots = slots(D);
        for (k, &vk) in v.iter().enumerate() {
            self.g[self.nb[k * slots + slots / 2] as usize] += vk;
        }
    }

    /// `g = (AZ)^T v`, each `g_t` summed in unknown order; the sink (cells outside the
    /// grid or without unknowns) stays 0.
    pub fn restrict_az(&mut self, v: &[Real]) {
        let mc = self.mc;
        self.g[..=mc].fill(0.0);
        if D == 3 {
            self.restrict_az_each(v);
        } else {
            self.restrict_az_runs(v);
        }
    }

    /// [`Self::restrict_az`] one unknown at a time.
    fn restrict_az_each(&mut self, v: &[Real]) {
        let (g, mc) = (&mut self.g[..=self.mc], self.mc);
        let slots = slots(D);
        let rows = self.nb.chunks_exact(slots).zip(self.az.chunks_exact(slots));
        for ((nb, az), &vk) in rows.zip(v) {
            for (&t, &a) in nb.iter().zip(az) {
                // Skipping the sink also spares a chain of updates to one address.
                if (t as usize) < mc {
                    g[t as usize] += a * vk;
                }
            }
        }
    }

    /// [`Self::restrict_az`] by runs: unknowns in the same cell have the same cells
    /// around them, so a run of them in unknown order adds into the same 9 entries of
    /// `g`, which are summed in registers through the run and stored once (the same
    /// additions in the same order, without a store and a load between each two). In
    /// 3D the 27 sums do not fit the registers, and this measured slower than
    /// [`Self::restrict_az_each`].
    fn restrict_az_runs(&mut self, v: &[Real]) {
        let (g, mc) = (&mut self.g[..=self.mc], self.mc);
        let slots = slots(D);
        debug_assert_eq!(slots, 9, "2D only");
        let own = |k: usize| self.nb[k * slots + slots / 2];
        let m = v.len();
        let mut k = 0;
        while k < m {
            let end = (k + 1..m).find(|&e| own(e) != own(k)).unwrap_or(m);
            let cells = &self.nb[k * slots..(k + 1) * slots];
            let mut sum: [Real; 9] = [0.0; 9];
            for (s, &t) in sum.iter_mut().zip(cells) {
                *s = g[t as usize];
            }
            let rows = self.az[k * slots..end * slots].chunks_exact(slots);
            for (az, &vk) in rows.zip(&v[k..end]) {
                for (s, &a) in sum.iter_mut().zip(az) {
                    *s += a * vk;
                }
            }
            for (&s, &t) in sum.iter().zip(cells) {
                if (t as usize) < mc {
                    g[t as usize] = s;
                }
            }
            k = end;
        }
    }

    /// `g = E^{-1} g` by the two banded triangular solves.
    pub fn solve(&mut self) {
        let (mc, bw) = (self.mc, self.bw);
        band::solve(mc, bw, &self.band[..mc * (bw + 1)], &mut self.g[..mc]);
    }

    /// `x += c Z g`.
    pub fn prolong_add(&self, c: Real, x: &mut [Real]) {
        let slots = slots(D);
        for (k, xk) in x.iter_mut().enumerate() {
            *xk += c * self.g[self.nb[k * slots + slots / 2] as usize];
        }
    }

    /// `r -= (AZ) g`.
    pub fn subtract_az(&self, r: &mut [Real]) {
        let (g, slots) = (&self.g[..=self.mc], slots(D));
        let rows = self.nb.chunks_exact(slots).zip(self.az.chunks_exact(slots));
        for ((nb, az), rk) in rows.zip(r) {
            let mut s = 0.0;
            for (&t, &a) in nb.iter().zip(az) {
                s += a * g[t as usize];
            }
            *rk -= s;
        }
    }

    /// `x += Z E^{-1} Z^T r`, `r -= (AZ) E^{-1} Z^T r`: the coarse correction, after
    /// which `Z^T r = 0`.
    pub fn correct(&mut self, r: &mut [Real], x: &mut [Real]) {
        self.restrict(r);
        self.solve();
        self.prolong_add(1.0, x);
        self.subtract_az(r);
    }

    /// `d -= Z E^{-1} (AZ)^T z`: makes the direction `A`-orthogonal to the coarse space.
    pub fn project(&mut self, z: &[Real], d: &mut [Real]) {
        self.restrict_az(z);
        self.solve();
        self.prolong_add(-1.0, d);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_square_root() {
        for n in 0..2000usize {
            let s = isqrt(n);
            assert!(s * s <= n && (s + 1) * (s + 1) > n, "{n}");
        }
        assert_eq!(isqrt(usize::MAX), (1usize << (usize::BITS / 2)) - 1);
    }

    #[test]
    fn integer_cube_root_and_the_3d_band_bound() {
        for n in 0..5000usize {
            let s = icbrt(n);
            assert!(s * s * s <= n && (s + 1) * (s + 1) * (s + 1) > n, "{n}");
        }
        assert!(icbrt(usize::MAX) > 0);
        // The numbering's half-bandwidth a b + a + 1 fits every shape of grid.
        for a in 1..12usize {
            for b in a..12 {
                for c in b..12 {
                    let cells = a * b * c;
                    assert!(cells * (a * b + a + 2) <= band_words_3d(cells).unwrap());
                }
            }
        }
        assert_eq!(band_words_3d(usize::MAX), None);
    }
}
