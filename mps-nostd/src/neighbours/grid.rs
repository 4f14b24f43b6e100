//! The uniform grid of the neighbour search, in two or three dimensions.

/// Marks a particle that is in no cell (retired, or a dummy not listed).
pub const NO_CELL: u32 = u32::MAX;

/// The geometry of the uniform grid: cells as wide as the neighbour-list radius, so every
/// neighbour of a particle lies in its own or one of the 8 (2D) or 26 (3D) surrounding
/// cells. A 2D grid is one layer deep (`nz = 1`, every point at `z = 0` in it), so the
/// same code walks both.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Lower-left corner.
    pub origin: [f64; 2],
    /// Lower z bound (0 in 2D).
    pub origin_z: f64,
    /// Cell width (the neighbour-list radius).
    pub cell: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Cells along z (1 in 2D).
    pub nz: usize,
}

/// Cells along one axis of length `extent`.
fn cells_along(extent: f64, cell: f64) -> usize {
    (libm::floor(extent / cell) as usize).saturating_add(1)
}

impl Grid {
    /// The 2D grid covering the domain `min..max` with square cells of width `cell`.
    pub fn new(min: [f64; 2], max: [f64; 2], cell: f64) -> Self {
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
    pub fn with_depth(self, z0: f64, z1: f64) -> Self {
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
    pub fn cell_of(&self, x: f64, y: f64) -> Option<usize> {
        self.cell_of_point(x, y, self.origin_z)
    }

    /// The cell of point `(x, y, z)` (`z` = 0 in 2D), or `None` outside the grid (or for
    /// NaN). Cells are numbered x fastest, then y, then z.
    #[inline]
    pub fn cell_of_point(&self, x: f64, y: f64, z: f64) -> Option<usize> {
        let fx = (x - self.origin[0]) / self.cell;
        let fy = (y - self.origin[1]) / self.cell;
        let fz = (z - self.origin_z) / self.cell;
        if !(fx >= 0.0 && fy >= 0.0 && fz >= 0.0) {
            return None;
        }
        let cx = libm::floor(fx) as usize;
        let cy = libm::floor(fy) as usize;
        let cz = libm::floor(fz) as usize;
        if cx < self.nx && cy < self.ny && cz < self.nz {
            Some((cz * self.ny + cy) * self.nx + cx)
        } else {
            None
        }
    }

    /// Calls `f(cell)` for cell `c` and each cell around it inside the grid (3 x 3 in
    /// 2D, 3 x 3 x 3 in 3D), x fastest, then y, then z: the fixed order of every
    /// neighbour list.
    #[inline]
    pub fn for_each_cell_around(&self, c: usize, mut f: impl FnMut(usize)) {
        let (nx, ny, nz) = (self.nx as isize, self.ny as isize, self.nz as isize);
        let (cx, cy) = ((c % self.nx) as isize, (c / self.nx % self.ny) as isize);
        let cz = (c / (self.nx * self.ny)) as isize;
        for z in (cz - 1).max(0)..=(cz + 1).min(nz - 1) {
            for y in (cy - 1).max(0)..=(cy + 1).min(ny - 1) {
                for x in (cx - 1).max(0)..=(cx + 1).min(nx - 1) {
                    f(((z * ny + y) * nx + x) as usize);
                }
            }
        }
    }
}
