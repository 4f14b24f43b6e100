//! Fixed memory: the capacities of a run and the exact arena sizes they need.
//!
//! The caller hands the solver two arenas, `&mut [Real]` and `&mut [Index]` (smoltcp
//! style: statics on a microcontroller, `Vec`s sized once on a host). The solver splits
//! them into its fields and never asks for more. With `N` particle slots, `K` neighbour
//! slots per particle, `C` grid cells and, with the deflation's coarse space, `S` coarse
//! slots per particle (9 in 2D, 27 in 3D; 0 without it) the sizes are
//!
//! ```text
//! Real words = N * (F + S) + ceil(N K / 2) + [coarse] (B(C) + C + 1)
//! index words = N * (U + K + S) + ceil(N K / 2) + W (N + 1) + C + 1 + [coarse] C
//! bytes       = R * Real words + I * index words
//! ```
//!
//! with `F` = [`F64_PER_PARTICLE`] (2D) or [`F64_PER_PARTICLE_3D`], `U` =
//! [`INDEX_PER_PARTICLE`], and the band `B(C)` = `C (isqrt(C) + 2)` in 2D and `C
//! (isqrt(C q) + q + 2)`, `q = icbrt(C)`, in 3D ([`deflation::band_words`],
//! [`deflation::band_words_3d`]), `R` the bytes of a [`Real`] (8, or 4 with the
//! `f32` feature) and `I` those of an [`crate::Index`] (4, or 2 with the `u16` feature),
//! `W = 4 / I` the index words of a PPE row start ([`crate::index::START_WORDS`]). The Real terms are the particle fields, CG vectors and
//! the coarse values `AZ`, the values of the compressed PPE (its upper triangle holds
//! at most half of all neighbour slots), then the banded coarse matrix of the
//! deflation ([`crate::linalg::deflation`]) and its coarse vector. The index terms are
//! kinds, flags, grid sort, lists and the coarse neighbours, then the columns and row
//! starts of the compressed PPE ([`crate::pressure::assembly::assemble_upper`]), then
//! the cell starts and the active-cell numbering.
//!
//! `carve` (in `memory/carve.rs`) is the one place that splits the arenas.

use crate::error::{Error, Resource};
use crate::index::{INDEX_BYTES, INDEX_MAX, RESERVED};
use crate::real::Real;

/// Bytes of a [`Real`].
pub const REAL_BYTES: usize = core::mem::size_of::<Real>();
use crate::linalg::cg::Preconditioner;
use crate::linalg::deflation;
use crate::params::Params;

mod carve;

pub(crate) use carve::{carve, Fields, PpeBuffers, Sort, Vectors};

/// `Real` words per particle slot in 2D besides the neighbour row and the coarse slots:
/// x, y, u, v, p, n, the CG vectors (b, r, z, d, q, the inverse diagonal, the
/// solution) and the PPE diagonal.
pub const F64_PER_PARTICLE: usize = 14;
/// Index words per particle slot besides the neighbour row and the coarse slots: kind,
/// flags, cell, sorted index, neighbour count, near-neighbour count, unknown list and
/// two work lists of the cluster search.
pub const INDEX_PER_PARTICLE: usize = 9;
/// `Real` words per particle slot in 3D: those of 2D with `z` and `w`.
pub const F64_PER_PARTICLE_3D: usize = F64_PER_PARTICLE + 2;

/// The bytes of [`Capacity::bytes`] by what they hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryTerms {
    /// Particle fields, CG vectors, coarse slots and per-particle lists:
    /// `N (R (F + S) + I (U + S) + 4) + 4 + I` (a PPE row start takes 4 bytes).
    pub particles: usize,
    /// Neighbour rows and the compressed PPE (columns and values of the upper
    /// triangle): `I N K + (I + R) ceil(N K / 2)`.
    pub neighbour_lists: usize,
    /// The banded coarse matrix of the deflation: `R B(C)`, which grows as `C^1.5` with
    /// a 2D grid and `C^(5/3)` with a 3D one (0 without the coarse space).
    pub coarse_band: usize,
    /// Cell starts, and with the coarse space the active-cell numbering and the coarse
    /// vector: `I C` or `(2 I + R) C + R`.
    pub grid: usize,
}

impl MemoryTerms {
    /// The sum, [`Capacity::bytes`].
    pub fn total(&self) -> usize {
        self.particles + self.neighbour_lists + self.coarse_band + self.grid
    }

    /// The largest term, named.
    pub fn largest(&self) -> (&'static str, usize) {
        let all = [
            ("particle data", self.particles),
            ("neighbour lists and PPE", self.neighbour_lists),
            ("coarse band of the deflation", self.coarse_band),
            ("grid", self.grid),
        ];
        let mut best = all[0];
        for t in all {
            if t.1 > best.1 {
                best = t;
            }
        }
        best
    }
}

/// The fixed capacities of one solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capacity {
    /// Particle slots (fluid, wall and dummy).
    pub particles: usize,
    /// Neighbour slots per particle (within the list radius).
    pub neighbours: usize,
    /// Cells of the neighbour grid.
    pub cells: usize,
    /// Space dimensions, 2 or 3 (the `D` of the [`crate::Solver`] the arenas are for).
    pub dimension: usize,
    /// Whether the arenas hold the deflation's coarse space (the
    /// [`crate::Preconditioner::Deflation`] needs it; Jacobi does not).
    pub coarse: bool,
}

impl Capacity {
    /// Whether the arenas hold a 3D solver.
    pub(crate) const fn three_d(&self) -> bool {
        self.dimension == 3
    }

    /// `Real` and index words per particle slot besides the neighbour row and the coarse
    /// slots.
    const fn per_particle(&self) -> (usize, usize) {
        if self.three_d() {
            (F64_PER_PARTICLE_3D, INDEX_PER_PARTICLE)
        } else {
            (F64_PER_PARTICLE, INDEX_PER_PARTICLE)
        }
    }

    /// Coarse slots per particle: [`deflation::slots`] of the dimension with the coarse
    /// space, 0 without.
    pub const fn coarse_slots(&self) -> usize {
        if self.coarse {
            deflation::slots(self.dimension)
        } else {
            0
        }
    }

    /// Words of the coarse space's band (saturating: [`Capacity::terms`] is the checked
    /// count).
    const fn band_words(&self) -> usize {
        if !self.coarse {
            0
        } else if self.three_d() {
            match deflation::band_words_3d(self.cells) {
                Some(b) => b,
                None => usize::MAX,
            }
        } else {
            deflation::band_words(self.cells)
        }
    }

    /// Words of the coarse space's `Real` band and vector.
    pub(crate) const fn coarse_f64_words(&self) -> usize {
        if self.coarse {
            self.band_words().saturating_add(self.cells + 1)
        } else {
            0
        }
    }

    /// Words of the `Real` arena.
    pub const fn f64_words(&self) -> usize {
        let per = self.per_particle().0 + self.coarse_slots();
        self.particles * per + self.ppe_columns() + self.coarse_f64_words()
    }

    /// Column slots of the compressed PPE: half of all neighbour slots, rounded up.
    pub const fn ppe_columns(&self) -> usize {
        (self.particles * self.neighbours).div_ceil(2)
    }

    /// Words of the index arena.
    pub const fn index_words(&self) -> usize {
        self.index_words_in(INDEX_BYTES)
    }

    /// Words of the index arena in a build whose [`crate::Index`] takes `index_bytes`
    /// (4, or 2): the row starts take `4 / index_bytes` words each.
    pub const fn index_words_in(&self, index_bytes: usize) -> usize {
        let active = if self.coarse { self.cells } else { 0 };
        self.particles * (self.per_particle().1 + self.neighbours + self.coarse_slots())
            + self.ppe_columns()
            + (self.particles + 1) * (4 / index_bytes)
            + self.cells
            + active
            + 1
    }

    /// Exact bytes of both arenas in this build's precision and index width.
    pub const fn bytes(&self) -> usize {
        self.bytes_in(REAL_BYTES, INDEX_BYTES)
    }

    /// Exact bytes of both arenas in a build whose [`Real`] takes `real_bytes` (8 for
    /// `f64`, 4 for `f32`) and whose [`crate::Index`] takes `index_bytes` (4, or 2): what
    /// another build would need.
    pub const fn bytes_in(&self, real_bytes: usize, index_bytes: usize) -> usize {
        real_bytes * self.f64_words() + index_bytes * self.index_words_in(index_bytes)
    }

    /// The bytes of both arenas by what they hold, or `None` when the sum does not fit
    /// a `usize` (a forged or absurd capacity): checked arithmetic, never an overflow.
    pub fn terms(&self) -> Option<MemoryTerms> {
        self.terms_in(REAL_BYTES, INDEX_BYTES)
    }

    /// [`Capacity::terms`] for a build whose [`Real`] takes `real_bytes` and whose
    /// [`crate::Index`] takes `index_bytes`.
    pub fn terms_in(&self, real_bytes: usize, index_bytes: usize) -> Option<MemoryTerms> {
        let ib = index_bytes;
        let (p, k, c) = (self.particles, self.neighbours, self.cells);
        let (f, u) = self.per_particle();
        let s = self.coarse_slots();
        let pk = p.checked_mul(k)?;
        let per_particle = p
            .checked_mul(real_bytes * (f + s) + ib * (u + s) + 4)?
            .checked_add(4 + ib)?;
        let lists = pk
            .checked_mul(ib)?
            .checked_add(pk.div_ceil(2).checked_mul(ib + real_bytes)?)?;
        let (band, grid) = match (self.coarse, self.three_d()) {
            (false, _) => (0, c.checked_mul(ib)?),
            (true, three_d) => {
                let words = if three_d {
                    deflation::band_words_3d(c)?
                } else {
                    c.checked_mul(deflation::isqrt(c).checked_add(2)?)?
                };
                let grid = c.checked_mul(2 * ib + real_bytes)?.checked_add(real_bytes)?;
                (words.checked_mul(real_bytes)?, grid)
            }
        };
        let t = MemoryTerms {
            particles: per_particle,
            neighbour_lists: lists,
            coarse_band: band,
            grid,
        };
        t.particles
            .checked_add(t.neighbour_lists)?
            .checked_add(t.coarse_band)?
            .checked_add(t.grid)?;
        Some(t)
    }

    /// A capacity for `particles` particles under `params`: the neighbour slots are
    /// 1.5 times the lattice count inside the list radius (the disc's area or the
    /// sphere's volume in `l0` units) plus 8 (room for compression and splashes), the
    /// cells cover the grid domain, the dimension is the parameters', and the coarse
    /// space is there for the deflation.
    pub fn for_particles(particles: usize, params: &Params) -> Self {
        let r = params.list_radius() / params.l0;
        let dimension = params.dimension();
        let lattice = if dimension == 3 {
            4.0 / 3.0 * crate::real::consts::PI * r * r * r
        } else {
            crate::real::consts::PI * r * r
        };
        let neighbours = crate::real::ceil(1.5 * lattice) as usize + 8;
        let cells = params.grid().cells();
        Capacity {
            particles,
            neighbours,
            cells,
            dimension,
            coarse: params.preconditioner == Preconditioner::Deflation,
        }
    }

    /// A capacity for a small chip: [`Capacity::for_particles`] with neighbour slots of
    /// the lattice count inside the list radius ([`lattice_neighbours`]) plus a quarter,
    /// instead of one and a half times the disc's area plus 8. The board case of
    /// `tests/golden-case` (radius 3.4 `l0`: 36 lattice neighbours, 45 slots) needs 39
    /// at its most crowded step; a row that overflows stops the run with
    /// [`Resource::NeighboursPerParticle`] and the count it needed, never truncated.
    pub fn compact_for_particles(particles: usize, params: &Params) -> Self {
        let lattice = lattice_neighbours(params);
        Capacity {
            neighbours: lattice + lattice.div_ceil(4),
            ..Self::for_particles(particles, params)
        }
    }

    /// Checks that every number the index arena stores fits an [`crate::Index`] of this build:
    /// particle and cell numbers (below `INDEX_MAX - 3`, the markers above them),
    /// neighbour counts, and the PPE's entry positions (row starts, up to
    /// [`Capacity::ppe_columns`], 32 bits in either build). Always true with `u32`
    /// indices for any capacity whose arenas can exist; with the `u16` feature the limit
    /// is 65 532 particles and cells.
    pub fn check_index_range(&self) -> Result<(), Error> {
        self.check_index_range_of(INDEX_MAX)
    }

    /// [`Capacity::check_index_range`] for a build whose [`crate::Index`] holds up to
    /// `index_max` (`u16::MAX` with the `u16` feature): whether another build could
    /// hold this capacity.
    pub fn check_index_range_of(&self, index_max: usize) -> Result<(), Error> {
        let numbers = index_max.saturating_sub(RESERVED);
        let limits = [
            (Resource::Particles, self.particles, numbers),
            (Resource::Cells, self.cells.saturating_add(1), numbers),
            (Resource::NeighboursPerParticle, self.neighbours, numbers),
            (Resource::IndexedColumns, self.ppe_columns(), u32::MAX as usize),
        ];
        for (what, need, capacity) in limits {
            if need > capacity {
                return Err(Error::Capacity {
                    what,
                    need,
                    capacity,
                });
            }
        }
        Ok(())
    }

    /// Checks that both arenas fit a budget of `bytes` (a board's SRAM less its stack
    /// and other statics): [`Resource::ArenaBytes`] with the need otherwise.
    pub fn check_budget(&self, bytes: usize) -> Result<(), Error> {
        let need = self.terms().map_or(usize::MAX, |t| t.total());
        if need > bytes {
            return Err(Error::Capacity {
                what: Resource::ArenaBytes,
                need,
                capacity: bytes,
            });
        }
        Ok(())
    }

    /// Checks that arenas of `f64s` and `indices` words are large enough.
    pub fn check_arenas(&self, f64s: usize, indices: usize) -> Result<(), Error> {
        if f64s < self.f64_words() {
            return Err(Error::Capacity {
                what: Resource::F64Words,
                need: self.f64_words(),
                capacity: f64s,
            });
        }
        if indices < self.index_words() {
            return Err(Error::Capacity {
                what: Resource::IndexWords,
                need: self.index_words(),
                capacity: indices,
            });
        }
        Ok(())
    }

    /// Checks that a `D`-dimensional solver of `params` finds what its preconditioner
    /// needs: the coarse space for the deflation ([`Resource::CoarseSlots`]).
    pub fn check_preconditioner<const D: usize>(&self, params: &Params) -> Result<(), Error> {
        if params.preconditioner == Preconditioner::Deflation && !self.coarse {
            return Err(Error::Capacity {
                what: Resource::CoarseSlots,
                need: deflation::slots(D),
                capacity: 0,
            });
        }
        Ok(())
    }
}

/// The neighbours of a particle of a full square (2D) or cubic (3D) lattice of spacing
/// `l0` within the list radius ([`Params::list_radius`]), itself left out.
pub fn lattice_neighbours(params: &Params) -> usize {
    let r = params.list_radius() / params.l0;
    let reach = crate::real::floor(r) as i64;
    let r2 = r * r;
    let depth = if params.dimension() == 3 { reach } else { 0 };
    let mut count = 0;
    for k in -depth..=depth {
        for j in -reach..=reach {
            for i in -reach..=reach {
                count += usize::from(((i * i + j * j + k * k) as Real) <= r2);
            }
        }
    }
    count - 1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With `u16` indices a capacity of more particles, cells or PPE entries than the
    /// width numbers is refused with the figure; within it, it passes. A budget below
    /// the arenas' bytes is refused with both.
    #[test]
    fn index_range_and_budget_are_refused_with_their_figures() {
        let c = Capacity {
            particles: 600,
            neighbours: 45,
            cells: 165,
            dimension: 2,
            coarse: false,
        };
        let u16_max = u16::MAX as usize;
        assert_eq!(c.check_index_range_of(u16_max), Ok(()));
        let refused = |c: Capacity| c.check_index_range_of(u16_max).unwrap_err();
        let many = Capacity {
            particles: 70_000,
            ..c
        };
        let wide = Capacity {
            particles: 3000,
            neighbours: 96,
            ..c
        };
        assert_eq!(wide.check_index_range_of(u16_max), Ok(()), "row starts are 32 bits");
        // Row starts are 32 bits in either build: only a capacity beyond u16's particle
        // range can outgrow them.
        let huge = Capacity {
            particles: 100_000,
            neighbours: 100_000,
            ..c
        };
        let u32_max = u32::MAX as usize;
        let columns = Error::Capacity {
            what: Resource::IndexedColumns,
            need: 5_000_000_000,
            capacity: u32_max,
        };
        assert_eq!(huge.check_index_range_of(u32_max), Err(columns));
        let grid = Capacity {
            cells: 65_532,
            ..c
        };
        for (cap, what, need, limit) in [
            (many, Resource::Particles, 70_000, 65_532),
            (grid, Resource::Cells, 65_533, 65_532),
        ] {
            let expected = Error::Capacity {
                what,
                need,
                capacity: limit,
            };
            assert_eq!(refused(cap), expected);
        }
        assert_eq!(many.check_index_range_of(u32_max), Ok(()));
        assert_eq!(c.check_budget(c.bytes()), Ok(()));
        let short = Error::Capacity {
            what: Resource::ArenaBytes,
            need: c.bytes(),
            capacity: c.bytes() - 1,
        };
        assert_eq!(c.check_budget(c.bytes() - 1), Err(short));
    }

    /// `Solver::new` refuses a capacity this build's index words cannot number before it
    /// looks at the arenas: with `u16`, 70 000 particles; with `u32` it gets to the
    /// (empty) arenas instead.
    #[test]
    fn the_solver_refuses_a_capacity_beyond_its_index_width() {
        let p = Params::water(0.01, 1e-3, [0.0, 0.0], [1.0, 1.0]);
        let c = Capacity {
            particles: 70_000,
            ..Capacity::compact_for_particles(70_000, &p)
        };
        let (mut reals, mut indices) = ([0.0; 0], [0; 0]);
        let err = crate::Solver::<2>::new(p, c, &mut reals, &mut indices).err();
        let what = match err {
            Some(Error::Capacity { what, .. }) => what,
            _ => panic!("{err:?}"),
        };
        let expected = if INDEX_MAX == u16::MAX as usize {
            Resource::Particles
        } else {
            Resource::F64Words
        };
        assert_eq!(what, expected);
    }

    /// Lattice counts by hand: within 2.4 (2.1 + the skin 0.3) the 2D lattice has the
    /// 20 points at distances 1, sqrt 2, 2 and sqrt 5; within 3.4, 36; within 4.3, 60; the 3D
    /// lattice within 2.4, 6 + 12 + 8 + 6 + 24 = 56 (distances 1, sqrt 2, sqrt 3, 2,
    /// sqrt 5).
    #[test]
    fn lattice_neighbours_count_the_points_inside_the_list_radius() {
        let mut p = Params::water(0.01, 1e-3, [0.0, 0.0], [1.0, 1.0]);
        for (re, expected) in [(2.1, 20), (3.1, 36), (4.0, 60)] {
            (p.re_small_ratio, p.re_large_ratio) = (2.1, re);
            assert_eq!(lattice_neighbours(&p), expected, "re {re}");
        }
        p.re_large_ratio = 2.1;
        p.depth = Some([0.0, 1.0]);
        assert_eq!(lattice_neighbours(&p), 56);
        let compact = Capacity::compact_for_particles(100, &p);
        assert_eq!(compact.neighbours, 56 + 14);
        assert!(compact.neighbours < Capacity::for_particles(100, &p).neighbours);
    }

    #[test]
    fn terms_add_up_to_the_arena_bytes_and_refuse_overflow() {
        let c = Capacity {
            particles: 3032,
            neighbours: 96,
            cells: 744,
            dimension: 2,
            coarse: true,
        };
        assert_eq!(c.terms().unwrap().total(), c.bytes());
        for real_bytes in [4, 8] {
            for index_bytes in [2, 4] {
                let t = c.terms_in(real_bytes, index_bytes).unwrap();
                assert_eq!(t.total(), c.bytes_in(real_bytes, index_bytes));
            }
        }
        // The other precision moves only the floating-point words.
        assert_eq!(c.bytes_in(8, 4) - c.bytes_in(4, 4), 4 * c.f64_words());
        // Half of every index word, but the row starts stay 4 bytes.
        let starts = 4 * (c.particles + 1);
        assert_eq!(
            c.bytes_in(4, 4) - c.bytes_in(4, 2),
            2 * c.index_words_in(4) - starts / 2
        );
        let absurd = Capacity {
            particles: usize::MAX / 3,
            neighbours: 96,
            cells: 744,
            dimension: 2,
            coarse: true,
        };
        assert!(absurd.terms().is_none());
        let huge_grid = Capacity {
            particles: 10,
            neighbours: 10,
            cells: 100_000_000,
            dimension: 2,
            coarse: true,
        };
        let t = huge_grid.terms().unwrap();
        assert_eq!(t.largest().0, "coarse band of the deflation");
    }

    /// In 3D the coarse space adds 27 words of each kind per particle and the band; a
    /// Jacobi capacity holds none, in either dimension.
    #[test]
    fn the_coarse_space_is_counted_only_where_it_is_held() {
        for dimension in [2, 3] {
            let with = Capacity {
                particles: 5000,
                neighbours: 255,
                cells: 5148,
                dimension,
                coarse: true,
            };
            let without = Capacity {
                coarse: false,
                ..with
            };
            for c in [with, without] {
                assert_eq!(c.terms().unwrap().total(), c.bytes(), "{c:?}");
            }
            let s = deflation::slots(dimension);
            let band = if dimension == 3 {
                deflation::band_words_3d(5148).unwrap()
            } else {
                deflation::band_words(5148)
            };
            let extra = 5000 * (INDEX_BYTES + REAL_BYTES) * s
                + REAL_BYTES * (band + 5148 + 1)
                + INDEX_BYTES * 5148;
            assert_eq!(with.bytes() - without.bytes(), extra, "{dimension}D");
            assert_eq!(without.terms().unwrap().coarse_band, 0);
        }
    }
}
