//! The uniform grid of the neighbour search, in two or three dimensions.

use crate::index::Index;

use crate::real::Real;
use crate::particles::Vec3;

/// Marks a particle that is in no cell (retired, or a dummy not listed).
pub const NO_CELL: Index = Index::MAX;

/// The geometry of the uniform grid: cells as wide as the neighbour-list radius, so every
/// neighbour of a particle lies in its own or one of the 8 (2D) or 26 (3D) surrounding
/// cells. A 2D grid is one layer deep (`nz = 1`, every point at `z = 0` in it), so the
/// same code walks both.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Lower-left corner.
    pub origin: [Real; 2],
    /// Lower z bound (0 in 2D).
    pub origin_z: Real,
    /// Cell width (the neighbour-list radius).
    pub cell: Real,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Cells along z (1 in 2D).
    pub nz: usize,
}

/// Cells along one axis of length `extent`.
fn cells_along(extent: Real, cell: Real) -> usize {
    (crate::real::floor(extent / cell) as usize).saturating_add(1)
}

impl Grid {
    /// The 2D grid covering the domain `min..max` with square cells of width `cell`.
    pub fn new(min: [Real; 2], max: [Real; 2], cell: Real) -> Self {
        Grid {
            origin: min,
            origin_z: 0.0,
            cell,
            nx: cells_along(max[0] - min[0], cell),
            ny: cells_along(max[1] - min[1], cell),
            nz: 1,
        }
    }

    /// This grid made three-dimensional over `z0..z1`, with cubic cells.
    pub fn with_depth(self, z0: Real, z1: Real) -> Self {
        Grid {
            origin_z: z0,
            nz: cells_along(z1 - z0, self.cell),
            ..self
        }
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.nx.saturating_mul(self.ny).saturating_mul(self.nz)
    }

    /// The cell of point `(x, y)` in the grid's first layer, or `None` outside the grid
    /// (or for NaN).
    #[inline]
    pub fn cell_of(&self, x: Real, y: Real) -> Option<usize> {
        self.cell_of_point(x, y, self.origin_z)
    }

    /// The cell of point `(x, y, z)` (`z` = 0 in 2D), or `None` outside the grid (or for
    /// NaN). Cells are numbered x fastest, then y, then z.
    #[inline]
    pub fn cell_of_point(&self, x: Real, y: Real, z: Real) -> Option<usize> {
        let fx = (x - self.origin[0]) / self.cell;
        let fy = (y - self.origin[1]) / self.cell;
        let fz = (z - self.origin_z) / self.cell;
        if !(fx >= 0.0 && fy >= 0.0 && fz >= 0.0) {
            return None;
        }
        let cx = crate::real::floor(fx) as usize;
        let cy = crate::real::floor(fy) as usize;
        let cz = crate::real::floor(fz) as usize;
        if cx < self.nx && cy < self.ny && cz < self.nz {
            Some((cz * self.ny + cy) * self.nx + cx)
        } else {
            None
        }
    }

    /// Calls `f(cell)` for cell `c` of the point `p` and each cell around it inside the
    /// grid (3 x 3 in 2D, 3 x 3 x 3 in 3D), x fastest, then y, then z: the fixed order
    /// of every neighbour list. Cells whose nearest point lies beyond `radius` of `p`
    /// (with a margin of 1e-6 of a cell, far above rounding) are left out: they hold no
    /// particle within `radius`, so a list built over the rest is the same list. With
    /// cells as wide as the radius this leaves out about a quarter of the 27 cells in
    /// 3D (a tenth of the 9 in 2D).
    #[inline]
    pub fn for_each_cell_within(&self, c: usize, p: Vec3, radius: Real, mut f: impl FnMut(usize)) {
        let (nx, ny, nz) = (self.nx as isize, self.ny as isize, self.nz as isize);
        let (cx, cy) = ((c % self.nx) as isize, (c / self.nx % self.ny) as isize);
        let cz = (c / (self.nx * self.ny)) as isize;
        let lo = [
            self.origin[0] + cx as Real * self.cell,
            self.origin[1] + cy as Real * self.cell,
            self.origin_z + cz as Real * self.cell,
        ];
        // The gap from p to the next cell down (index 0) and up (index 2) each axis.
        let gaps = |a: usize| {
            let below = p[a] - lo[a];
            let above = lo[a] + self.cell - p[a];
            [below * below, 0.0, above * above].map(|g| if g > 0.0 { g } else { 0.0 })
        };
        let (gx, gy) = (gaps(0), gaps(1));
        let gz = if self.nz > 1 { gaps(2) } else { [0.0; 3] };
        let reach = radius + 1e-6 * self.cell;
        let reach2 = reach * reach;
        for z in (cz - 1).max(0)..=(cz + 1).min(nz - 1) {
            let dz = gz[(z - cz + 1) as usize];
            for y in (cy - 1).max(0)..=(cy + 1).min(ny - 1) {
                let dyz = dz + gy[(y - cy + 1) as usize];
                for x in (cx - 1).max(0)..=(cx + 1).min(nx - 1) {
                    if dyz + gx[(x - cx + 1) as usize] <= reach2 {
                        f(((z * ny + y) * nx + x) as usize);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cells `for_each_cell_within` visits are the 27 around the point's cell in
    /// x-fastest order, less exactly the cells whose box lies beyond the radius.
    #[test]
    fn cells_within_are_the_cells_around_that_reach_the_radius() {
        let grid = Grid::new([0.0, 0.0], [1.0, 1.0], 0.1).with_depth(0.0, 1.0);
        let radius = 0.1;
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as Real / (1u64 << 53) as Real
        };
        let mut skipped = 0;
        for _ in 0..2000 {
            // Inside the cells 1..=8 of each axis, so all 27 cells around exist.
            let p = [0.1 + 0.8 * next(), 0.1 + 0.8 * next(), 0.1 + 0.8 * next()];
            let c = grid.cell_of_point(p[0], p[1], p[2]).unwrap();
            let ijk = [c % grid.nx, c / grid.nx % grid.ny, c / (grid.nx * grid.ny)];
            let mut around = ([0usize; 27], 0);
            for k in 0..27 {
                let [x, y, z] = [
                    ijk[0] + k % 3 - 1,
                    ijk[1] + k / 3 % 3 - 1,
                    ijk[2] + k / 9 - 1,
                ];
                around.0[k] = (z * grid.ny + y) * grid.nx + x;
            }
            around.1 = 27;
            let mut within = ([0usize; 27], 0);
            grid.for_each_cell_within(c, p, radius, |k| {
                within.0[within.1] = k;
                within.1 += 1;
            });
            let nearest2 = |k: usize| {
                let ijk = [k % grid.nx, k / grid.nx % grid.ny, k / (grid.nx * grid.ny)];
                let mut sum = 0.0;
                for a in 0..3 {
                    let lo = ijk[a] as Real * grid.cell;
                    let gap = (lo - p[a]).max(p[a] - lo - grid.cell).max(0.0);
                    sum += gap * gap;
                }
                sum
            };
            let mut expected = ([0usize; 27], 0);
            for &k in &around.0[..around.1] {
                if nearest2(k) <= radius * radius * (1.0 + crate::real::slack(1e-9)) {
                    expected.0[expected.1] = k;
                    expected.1 += 1;
                }
            }
            assert_eq!(
                within.0[..within.1],
                expected.0[..expected.1],
                "point {p:?}"
            );
            skipped += 27 - within.1;
        }
        // About a quarter of the 27 cells (6.4 expected for uniform points).
        assert!((5000..20000).contains(&skipped), "{skipped} of 54000");
    }
}
