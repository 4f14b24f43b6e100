//! Fixed memory: the capacities of a run and the exact arena sizes they need.
//!
//! The caller hands the solver two arenas, `&mut [Real]` and `&mut [u32]` (smoltcp
//! style: statics on a microcontroller, `Vec`s sized once on a host). The solver splits
//! them into its fields and never asks for more. With `N` particle slots, `K` neighbour
//! slots per particle, `C` grid cells and, with the deflation's coarse space, `S` coarse
//! slots per particle (9 in 2D, 27 in 3D; 0 without it) the sizes are
//!
//! ```text
//! Real words = N * (F + S) + ceil(N K / 2) + [coarse] (B(C) + C + 1)
//! u32 words  = N * (U + K + S) + ceil(N K / 2) + N + 1 + C + 1 + [coarse] C
//! bytes      = R * Real words + 4 * u32 words
//! ```
//!
//! with `F` = [`F64_PER_PARTICLE`] (2D) or [`F64_PER_PARTICLE_3D`], `U` =
//! [`U32_PER_PARTICLE`], and the band `B(C)` = `C (isqrt(C) + 2)` in 2D and `C
//! (isqrt(C q) + q + 2)`, `q = icbrt(C)`, in 3D ([`deflation::band_words`],
//! [`deflation::band_words_3d`]), and `R` the bytes of a [`Real`] (8, or 4 with the
//! `f32` feature). The Real terms are the particle fields, CG vectors and
//! the coarse values `AZ`, the values of the compressed PPE (its upper triangle holds
//! at most half of all neighbour slots), then the banded coarse matrix of the
//! deflation ([`crate::linalg::deflation`]) and its coarse vector. The u32 terms are
//! kinds, flags, grid sort, lists and the coarse neighbours, then the columns and row
//! starts of the compressed PPE ([`crate::pressure::assembly::assemble_upper`]), then
//! the cell starts and the active-cell numbering.
//!
//! `carve` (in `memory/carve.rs`) is the one place that splits the arenas.

use crate::real::Real;

/// Bytes of a [`Real`].
pub const REAL_BYTES: usize = core::mem::size_of::<Real>();
use crate::error::{Error, Resource};
use crate::linalg::cg::Preconditioner;
use crate::linalg::deflation;
use crate::params::Params;

mod carve;

pub(crate) use carve::{carve, Fields, PpeBuffers, Sort, Vectors};

/// `Real` words per particle slot in 2D besides the neighbour row and the coarse slots:
/// x, y, u, v, p, n, the CG vectors (b, r, z, d, q, the inverse diagonal, the
/// solution) and the PPE diagonal.
pub const F64_PER_PARTICLE: usize = 14;
/// `u32` words per particle slot besides the neighbour row and the coarse slots: kind,
/// flags, cell, sorted index, neighbour count, near-neighbour count, unknown list and
/// two work lists of the cluster search.
pub const U32_PER_PARTICLE: usize = 9;
/// `Real` words per particle slot in 3D: those of 2D with `z` and `w`.
pub const F64_PER_PARTICLE_3D: usize = F64_PER_PARTICLE + 2;

/// The bytes of [`Capacity::bytes`] by what they hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryTerms {
    /// Particle fields, CG vectors, coarse slots and per-particle lists:
    /// `N (R (F + S) + 4 (U + S) + 4) + 8`.
    pub particles: usize,
    /// Neighbour rows and the compressed PPE (columns and values of the upper
    /// triangle): `4 N K + (4 + R) ceil(N K / 2)`.
    pub neighbour_lists: usize,
    /// The banded coarse matrix of the deflation: `R B(C)`, which grows as `C^1.5` with
    /// a 2D grid and `C^(5/3)` with a 3D one (0 without the coarse space).
    pub coarse_band: usize,
    /// Cell starts, and with the coarse space the active-cell numbering and the coarse
    /// vector: `4 C` or `(8 + R) C + R`.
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

    /// `Real` and `u32` words per particle slot besides the neighbour row and the coarse
    /// slots.
    const fn per_particle(&self) -> (usize, usize) {
        if self.three_d() {
            (F64_PER_PARTICLE_3D, U32_PER_PARTICLE)
        } else {
            (F64_PER_PARTICLE, U32_PER_PARTICLE)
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

    /// Words of the `u32` arena.
    pub const fn u32_words(&self) -> usize {
        let active = if self.coarse { self.cells } else { 0 };
        self.particles * (self.per_particle().1 + self.neighbours + self.coarse_slots())
            + self.ppe_columns()
            + self.particles
            + 1
            + self.cells
            + active
            + 1
    }

    /// Exact bytes of both arenas in this build's precision.
    pub const fn bytes(&self) -> usize {
        self.bytes_in(REAL_BYTES)
    }

    /// Exact bytes of both arenas in a build whose [`Real`] takes `real_bytes` (8 for
    /// `f64`, 4 for `f32`): what the other precision would need.
    pub const fn bytes_in(&self, real_bytes: usize) -> usize {
        real_bytes * self.f64_words() + 4 * self.u32_words()
    }

    /// The bytes of both arenas by what they hold, or `None` when the sum does not fit
    /// a `usize` (a forged or absurd capacity): checked arithmetic, never an overflow.
    pub fn terms(&self) -> Option<MemoryTerms> {
        self.terms_in(REAL_BYTES)
    }

    /// [`Capacity::terms`] for a build whose [`Real`] takes `real_bytes`.
    pub fn terms_in(&self, real_bytes: usize) -> Option<MemoryTerms> {
        let (p, k, c) = (self.particles, self.neighbours, self.cells);
        let (f, u) = self.per_particle();
        let s = self.coarse_slots();
        let pk = p.checked_mul(k)?;
        let per_particle = p
            .checked_mul(real_bytes * (f + s) + 4 * (u + s) + 4)?
            .checked_add(8)?;
        let lists = pk
            .checked_mul(4)?
            .checked_add(pk.div_ceil(2).checked_mul(4 + real_bytes)?)?;
        let (band, grid) = match (self.coarse, self.three_d()) {
            (false, _) => (0, c.checked_mul(4)?),
            (true, three_d) => {
                let words = if three_d {
                    deflation::band_words_3d(c)?
                } else {
                    c.checked_mul(deflation::isqrt(c).checked_add(2)?)?
                };
                let grid = c.checked_mul(8 + real_bytes)?.checked_add(real_bytes)?;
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

    /// Checks that arenas of `f64s` and `u32s` words are large enough.
    pub fn check_arenas(&self, f64s: usize, u32s: usize) -> Result<(), Error> {
        if f64s < self.f64_words() {
            return Err(Error::Capacity {
                what: Resource::F64Words,
                need: self.f64_words(),
                capacity: f64s,
            });
        }
        if u32s < self.u32_words() {
            return Err(Error::Capacity {
                what: Resource::U32Words,
                need: self.u32_words(),
                capacity: u32s,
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

#[cfg(test)]
mod tests {
    use super::*;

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
            assert_eq!(c.terms_in(real_bytes).unwrap().total(), c.bytes_in(real_bytes));
        }
        // The other precision moves only the floating-point words.
        assert_eq!(c.bytes_in(8) - c.bytes_in(4), 4 * c.f64_words());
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
            let extra = 5000 * (4 + REAL_BYTES) * s + REAL_BYTES * (band + 5148 + 1) + 4 * 5148;
            assert_eq!(with.bytes() - without.bytes(), extra, "{dimension}D");
            assert_eq!(without.terms().unwrap().coarse_band, 0);
        }
    }
}
