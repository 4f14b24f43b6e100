//! # mps-golden-case: one small run whose digest must be the same everywhere
//!
//! A dry dam break small enough for an emulated Cortex-M4 (software `f64`, a few
//! Mflop/s): a water column 0.06 m x 0.12 m in a 0.24 m x 0.16 m tank at `l0 = 0.01 m`
//! (72 fluid and 256 wall/dummy particles), [`STEPS`] steps of 1 ms.
//!
//! The host test (`tests/tests/integration/golden.rs`) and the firmware
//! (`tests/firmware`) both call [`run`], so the case is written once. The expected
//! digest lives in `golden_digest.txt` (16 hex digits) beside this crate's manifest;
//! after a deliberate change of the numerics, write the new digest there.
//!
//! [`three_d`] is its 3D counterpart, checked the same way; [`board`] a larger 2D dam
//! break sized for a 256 KB microcontroller.
//!
//! Only the public API of `mps-nostd` is used: this is also the shortest complete
//! example of driving the core from fixed buffers.
#![no_std]

pub mod board;
pub mod three_d;

use mps_nostd::geometry::{self, TankLayers};
use mps_nostd::{Capacity, Error, Index, Kind, Params, Real, Solver};

/// Initial particle spacing (m).
pub const L0: Real = 0.01;
/// Time step (s).
pub const DT: Real = 1e-3;
/// Width and height of the water column (m).
pub const COLUMN: [Real; 2] = [0.06, 0.12];
/// Inner width and height of the tank (m).
pub const TANK: [Real; 2] = [0.24, 0.16];
/// Steps of the run.
pub const STEPS: u64 = 40;

/// The capacity as a constant: `Capacity::for_particles` is not a `const fn`, so the
/// counts are written out; the host test checks this equals [`capacity`].
pub const CAPACITY: Capacity = Capacity {
    particles: 328,
    neighbours: 96,
    cells: 48,
    dimension: 2,
    coarse: true,
};
/// Words of the `f64` arena the case needs, as a constant so that firmware can reserve
/// it in a `static`.
pub const F64_WORDS: usize = CAPACITY.f64_words();
/// Words of the index arena (see [`F64_WORDS`]).
pub const INDEX_WORDS: usize = CAPACITY.index_words();

/// The digest every build must produce, from `golden_digest.txt`.
#[cfg(not(feature = "f32"))]
pub const GOLDEN_DIGEST: u64 = parse_hex(include_str!("../golden_digest.txt"));
/// The digest every `f32` build must produce, from `golden_digest_f32.txt`.
#[cfg(feature = "f32")]
pub const GOLDEN_DIGEST: u64 = parse_hex(include_str!("../golden_digest_f32.txt"));

/// Parses 1 to 16 hex digits with optional `0x` and surrounding whitespace, at compile
/// time: a malformed `golden_digest.txt` is a build error, not a test failure.
pub(crate) const fn parse_hex(s: &str) -> u64 {
    let b = s.as_bytes();
    let mut start = 0;
    let mut end = b.len();
    while start < end && b[start].is_ascii_whitespace() {
        start += 1;
    }
    while end > start && b[end - 1].is_ascii_whitespace() {
        end -= 1;
    }
    if end - start > 2 && b[start] == b'0' && (b[start + 1] == b'x' || b[start + 1] == b'X') {
        start += 2;
    }
    assert!(
        end > start && end - start <= 16,
        "golden_digest.txt: expected 1 to 16 hex digits"
    );
    let mut value: u64 = 0;
    let mut i = start;
    while i < end {
        let digit = match b[i] {
            c @ b'0'..=b'9' => c - b'0',
            c @ b'a'..=b'f' => c - b'a' + 10,
            c @ b'A'..=b'F' => c - b'A' + 10,
            _ => panic!("golden_digest.txt: not a hex digit"),
        };
        value = (value << 4) | digit as u64;
        i += 1;
    }
    value
}

/// Wall and dummy layers: two wall layers, dummies out to the larger radius `4 l0`.
pub fn layers() -> TankLayers {
    TankLayers::filling(2, 4.0 * L0, L0)
}

/// The run parameters: the paper's water settings, with a grid domain one lattice
/// spacing beyond the outermost wall layer at the sides and bottom and `4 l0` above the
/// tank's rim.
pub fn params() -> Params {
    let margin = (layers().total() + 1) as Real * L0;
    Params::water(
        L0,
        DT,
        [-margin, -margin],
        [TANK[0] + margin, TANK[1] + 4.0 * L0],
    )
}

/// Feeds every particle of the case to `sink` (fluid first, then the tank).
pub fn build(sink: &mut impl FnMut(Kind, Real, Real) -> Result<(), Error>) -> Result<(), Error> {
    geometry::dam_break(COLUMN[0], COLUMN[1], TANK[0], TANK[1], L0, layers(), sink)
}

/// Number of particles of the case (counted by running the builder into a counter).
pub fn particles() -> usize {
    count(|tick| build(&mut |_, _, _| tick()))
}

/// The particles a case's builder feeds: `feed` runs the builder with a sink that calls
/// `tick` once a particle.
pub(crate) fn count(
    feed: impl FnOnce(&mut dyn FnMut() -> Result<(), Error>) -> Result<(), Error>,
) -> usize {
    let mut n = 0;
    let counted = feed(&mut || {
        n += 1;
        Ok(())
    });
    // The counting sink never fails, so neither does the builder.
    debug_assert!(counted.is_ok());
    n
}

/// The capacities the case needs.
pub fn capacity() -> Capacity {
    Capacity::for_particles(particles(), &params())
}

/// Runs the case inside the arenas `f64s` and `indices` (at least
/// [`Capacity::f64_words`] and [`Capacity::index_words`] of [`capacity`]) and returns the digest of the state after
/// [`STEPS`] steps.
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
    let mut solver = Solver::<2>::new(params(), capacity(), f64s, indices)?;
    build(&mut |kind, x, y| solver.add(kind, x, y))?;
    steps_timed(&mut solver, STEPS, clock)
}

/// Prepares `solver`, steps it `steps` times reading `clock` around each step, and
/// returns its digest and the count the steps took ([`run_timed`] of either case).
pub(crate) fn steps_timed<const D: usize>(
    solver: &mut Solver<'_, D>,
    steps: u64,
    clock: &mut dyn FnMut() -> u64,
) -> Result<(u64, u64), Error> {
    solver.prepare()?;
    let mut spent = 0;
    for _ in 0..steps {
        let before = clock();
        solver.step()?;
        spent += clock() - before;
    }
    Ok((solver.digest(), spent))
}
