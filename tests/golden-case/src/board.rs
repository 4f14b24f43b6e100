//! The board case: a 2D dam break sized for a microcontroller with 256 KB of SRAM, run
//! by `tests/firmware/src/bin/board.rs` in single precision with `u16` indices.
//!
//! The dam break of Koshizuka & Oka (1996) and Park, Lee & Jung (Fig. 6) at a tenth of
//! the bundled `dam_break_dry`'s particles: a column `L` = 0.1 m wide and `2L` high
//! against the left wall of a tank `4L` long and 0.25 m high, at `l0 = 0.01 m` (200 fluid
//! and 392 wall and dummy particles), [`STEPS`] steps of 0.5 ms (shortened where the
//! Courant number would pass 0.2), which takes the surge across the floor and into the far
//! wall (`T = t sqrt(2g/L)` past 4). The bundled scheme (mixed source, gradient
//! correction, collisions) with radii 2.1 `l0` and 3.1 `l0` (MPS-Basic's Laplacian
//! radius, where the paper's is 4.0: a row of 36 lattice neighbours instead of 60) and
//! Jacobi CG (no coarse space to store). [`CAPACITY`] is
//! [`Capacity::compact_for_particles`]: 45 neighbour slots, of which the most crowded
//! step uses 39.
//!
//! [`probes`] reads what an engineer would put sensors on: the surge front, the
//! pressure on the far wall's foot and on the floor under the column.
//!
//! The expected digests live in `golden_digest_board.txt` (`f64`) and
//! `golden_digest_board_f32.txt` beside this crate's manifest.

use mps_nostd::geometry::{self, TankLayers};
use mps_nostd::{Capacity, Error, Index, Kind, Params, PpeSource, Preconditioner, Real, Solver};

/// Initial particle spacing (m).
pub const L0: Real = 0.01;
/// Time step (s), shortened by the Courant limit where needed.
pub const DT: Real = 5e-4;
/// Width `L` and height `2L` of the water column (m).
pub const COLUMN: [Real; 2] = [0.1, 0.2];
/// Inner width and height of the tank (m).
pub const TANK: [Real; 2] = [0.4, 0.25];
/// Steps of the run.
pub const STEPS: u64 = 600;
/// The larger kernel radius, in `l0`.
const RE_LARGE: Real = 3.1;
/// Height of the wall sensors (m): three wall particles of the first layer.
pub const SENSOR: Real = 3.0 * L0;

/// The capacity as a constant, for static arenas: [`capacity`], the same in either
/// precision (the grid's height, 0.35 m, is 10.3 cells: no extent sits on a whole
/// number of cells, where the two precisions could round to different counts). The
/// host test checks it against [`capacity`].
pub const CAPACITY: Capacity = Capacity {
    particles: 592,
    neighbours: 45,
    cells: 165,
    dimension: 2,
    coarse: false,
};
/// Words of the floating-point arena.
pub const F64_WORDS: usize = CAPACITY.f64_words();
/// Words of the index arena.
pub const INDEX_WORDS: usize = CAPACITY.index_words();

/// The digest every `f64` build must produce, from `golden_digest_board.txt`.
#[cfg(not(feature = "f32"))]
pub const GOLDEN_DIGEST: u64 = crate::parse_hex(include_str!("../golden_digest_board.txt"));
/// The digest every `f32` build must produce, from `golden_digest_board_f32.txt`.
#[cfg(feature = "f32")]
pub const GOLDEN_DIGEST: u64 = crate::parse_hex(include_str!("../golden_digest_board_f32.txt"));

/// Wall and dummy layers: two wall layers, dummies out to the larger radius.
pub fn layers() -> TankLayers {
    TankLayers::filling(2, RE_LARGE * L0, L0)
}

/// The run parameters: water, the bundled scheme, the radii and CG above, a grid domain
/// one spacing beyond the outermost layer and `5 l0` above the rim.
pub fn params() -> Params {
    let margin = (layers().total() + 1) as Real * L0;
    let mut p = Params::water(
        L0,
        DT,
        [-margin, -margin],
        [TANK[0] + margin, TANK[1] + 5.0 * L0],
    );
    p.re_large_ratio = RE_LARGE;
    p.source = PpeSource::mixed(mps_nostd::DEFAULT_GAMMA);
    p.gradient_correction = true;
    p.preconditioner = Preconditioner::Jacobi;
    p.adaptive_dt = true;
    p
}

/// Feeds every particle of the case to `sink` (fluid first, then the tank).
pub fn build(sink: &mut impl FnMut(Kind, Real, Real) -> Result<(), Error>) -> Result<(), Error> {
    geometry::dam_break(COLUMN[0], COLUMN[1], TANK[0], TANK[1], L0, layers(), sink)
}

/// Number of particles of the case.
pub fn particles() -> usize {
    crate::count(|tick| build(&mut |_, _, _| tick()))
}

/// The capacities the case needs in this build's precision.
pub fn capacity() -> Capacity {
    Capacity::compact_for_particles(particles(), &params())
}

/// A prepared solver of the case inside the arenas (at least [`F64_WORDS`] and
/// [`INDEX_WORDS`]), at `t = 0`.
pub fn solver<'a>(f64s: &'a mut [Real], indices: &'a mut [Index]) -> Result<Solver<'a, 2>, Error> {
    let mut solver = Solver::<2>::new(params(), CAPACITY, f64s, indices)?;
    build(&mut |kind, x, y| solver.add(kind, x, y))?;
    solver.prepare()?;
    Ok(solver)
}

/// Runs [`STEPS`] steps inside the arenas and returns the digest of the final state.
pub fn run(f64s: &mut [Real], indices: &mut [Index]) -> Result<u64, Error> {
    let mut solver = solver(f64s, indices)?;
    for _ in 0..STEPS {
        solver.step()?;
    }
    Ok(solver.digest())
}

/// What the sensors of the case read at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probes {
    /// Dimensionless time `T = t sqrt(2g/L)`.
    pub t_star: Real,
    /// The surge front, the largest fluid `x` over `L`.
    pub front: Real,
    /// Mean pressure (Pa) of the far wall's first-layer particles below [`SENSOR`].
    pub far_wall: Real,
    /// Mean pressure (Pa) of the floor's first-layer particles under the column's first
    /// [`SENSOR`] of width (`rho g 2L` = 1962 Pa at rest).
    pub floor: Real,
}

/// Reads the [`Probes`] of a solver of this case (the public accessors only).
pub fn probes(s: &Solver<'_, 2>) -> Probes {
    let (x, y, p) = (s.x(), s.y(), s.pressure());
    // First-layer wall particles sit half a spacing behind the wall's face.
    let far_sensor = |x: Real, y: Real| x > TANK[0] && x < TANK[0] + L0 && y > 0.0 && y < SENSOR;
    let mut front: Real = 0.0;
    let (mut far, mut n_far, mut floor, mut n_floor) = (0.0, 0, 0.0, 0);
    for i in 0..s.len() {
        match s.kind(i) {
            Kind::Fluid => front = front.max(x[i]),
            Kind::Wall if far_sensor(x[i], y[i]) => {
                far += p[i];
                n_far += 1;
            }
            Kind::Wall if y[i] < 0.0 && y[i] > -L0 && x[i] > 0.0 && x[i] < SENSOR => {
                floor += p[i];
                n_floor += 1;
            }
            _ => {}
        }
    }
    let g = -params().gravity[1];
    Probes {
        t_star: s.time() * mps_nostd::real::sqrt(2.0 * g / COLUMN[0]),
        front: front / COLUMN[0],
        far_wall: far / n_far.max(1) as Real,
        floor: floor / n_floor.max(1) as Real,
    }
}
