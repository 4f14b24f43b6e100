//! The 3D golden case: a dry dam break in a box, small enough for the emulated
//! Cortex-M4. A water column 0.04 x 0.06 x 0.03 m (x, y up, z across) in the corner of a
//! tank 0.10 x 0.07 x 0.03 m at `l0 = 0.01 m` (72 fluid and 1230 wall/dummy particles),
//! [`STEPS`] steps of 1 ms with the bundled scheme (mixed source, gradient correction,
//! collisions) and Jacobi CG, both radii 2.1 l0 to keep the neighbour rows short. It
//! reaches the 3D paths the 2D case cannot: the cubic lattice, the 27-cell grid, the
//! third component of every vector model and the 3 x 3 corrective matrix.
//!
//! The expected digest lives in `golden_digest_3d.txt` beside this crate's manifest.

use mps_nostd::geometry::TankLayers;
use mps_nostd::particles::{boxes, Vec3};
use mps_nostd::{Capacity, Error, Index, Kind, Params, PpeSource, Preconditioner, Real, Solver};

/// Initial particle spacing (m).
pub const L0: Real = 0.01;
/// Time step (s).
pub const DT: Real = 1e-3;
/// The water column, x, y and z (m).
pub const COLUMN: Vec3 = [0.04, 0.06, 0.03];
/// The tank's inside, x, y and z (m).
pub const TANK: Vec3 = [0.10, 0.07, 0.03];
/// Steps of the run.
pub const STEPS: u64 = 10;
/// Both kernel radii, in `l0`.
const RE: Real = 2.1;

/// The capacity as a constant (see [`crate::CAPACITY`]); the host test checks it.
pub const CAPACITY: Capacity = Capacity {
    particles: 1302,
    neighbours: 95,
    cells: 280,
    dimension: 3,
    coarse: false,
};
/// Words of the `f64` arena.
pub const F64_WORDS: usize = CAPACITY.f64_words();
/// Words of the index arena.
pub const INDEX_WORDS: usize = CAPACITY.index_words();

/// The digest every build must produce, from `golden_digest_3d.txt`.
#[cfg(not(feature = "f32"))]
pub const GOLDEN_DIGEST: u64 = crate::parse_hex(include_str!("../golden_digest_3d.txt"));
/// The digest every `f32` build must produce, from `golden_digest_3d_f32.txt`.
#[cfg(feature = "f32")]
pub const GOLDEN_DIGEST: u64 = crate::parse_hex(include_str!("../golden_digest_3d_f32.txt"));

/// Wall and dummy layers: one wall layer, dummies out to `2.1 l0`.
pub fn layers() -> TankLayers {
    TankLayers::filling(1, RE * L0, L0)
}

/// The run parameters: the paper's water with the bundled scheme, a grid domain one
/// spacing beyond the outermost layer and `4 l0` above the rim.
pub fn params() -> Params {
    let margin = (layers().total() + 1) as Real * L0;
    let mut p = Params::water(
        L0,
        DT,
        [-margin, -margin],
        [TANK[0] + margin, TANK[1] + 4.0 * L0],
    );
    p.depth = Some([-margin, TANK[2] + margin]);
    p.re_small_ratio = RE;
    p.re_large_ratio = RE;
    p.preconditioner = Preconditioner::Jacobi;
    p.source = PpeSource::mixed(0.01);
    p.gradient_correction = true;
    p
}

/// Feeds every particle of the case to `sink` (fluid first, then the tank).
pub fn build(sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>) -> Result<(), Error> {
    boxes::dam_break(COLUMN, TANK, L0, layers(), sink)
}

/// Number of particles of the case.
pub fn particles() -> usize {
    crate::count(|tick| build(&mut |_, _| tick()))
}

/// The capacities the case needs.
pub fn capacity() -> Capacity {
    Capacity::for_particles(particles(), &params())
}

/// Runs the case inside the arenas (at least the words of [`capacity`]) and returns the
/// digest of the state after [`STEPS`] steps.
pub fn run(f64s: &mut [Real], indices: &mut [Index]) -> Result<u64, Error> {
    run_timed(f64s, indices, &mut || 0).map(|(digest, _)| digest)
}

/// [`run`] with `clock()` (any count that does not go back, such as cycles) read before
/// and after every step: returns the digest and the count the steps took, set-up left
/// out (the firmware's instructions per step under qemu `-icount`).
pub fn run_timed(
    f64s: &mut [Real],
    indices: &mut [Index],
    clock: &mut dyn FnMut() -> u64,
) -> Result<(u64, u64), Error> {
    let mut solver = Solver::<3>::new(params(), capacity(), f64s, indices)?;
    build(&mut |kind, r| solver.add_at(kind, r, [0.0; 3]))?;
    crate::steps_timed(&mut solver, STEPS, clock)
}
