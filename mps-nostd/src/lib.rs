//! # mps-nostd: the Moving Particle Semi-implicit method on fixed memory
//!
//! A `#![no_std]` implementation of the MPS method of Koshizuka & Oka (1996) as used by
//! Park, Lee & Jung for dam-break problems (equation numbers below are theirs):
//!
//! | paper | module |
//! |---|---|
//! | kernel, eq. (3); `n0`, `lambda`, eqs. (5), (10) | [`models::kernel`] |
//! | number density, eq. (5) | [`models::number_density`] |
//! | gradient model, eq. (4) | [`models::gradient`] |
//! | Laplacian model, eq. (9) (viscosity) | [`models::laplacian`] |
//! | collision (Koshizuka et al. 1998) | [`models::collision`] |
//! | PPE, eq. (12): source, free surface eq. (17), matrix | [`pressure`] |
//! | CG and its deflation | [`linalg`] |
//! | the step of Fig. 4, eqs. (11), (13)-(15) | [`solver`] |
//! | wall and dummy particles, section 3.5 (Case01) | [`particles::geometry`], [`particles::solids`] |
//! | mirror walls, eq. (16) (Case02); moving walls (section 4.1) | [`boundary`] |
//! | fixed-radius neighbour search | [`neighbours`] |
//! | per-particle phases on any number of threads, same bits | [`parallel`] |
//!
//! Memory is fixed: the caller hands in two arenas sized by [`Capacity`] and nothing is
//! allocated afterwards ([`memory`]). Every floating-point operation is a plain IEEE-754
//! operation or a call into `libm` (no platform math, no fused multiply-add, no hash
//! maps, sequential reductions), so a run gives the same bits on every build and target
//! ([`digest`]).
//!
//! A whole run, the golden case of `tests/golden-case` (a column 0.06 m x 0.12 m in a
//! tank 0.24 m x 0.16 m, `l0` = 0.01 m, 40 steps of 1 ms), whose digest every build
//! gives, the Cortex-M4 firmware's included:
//!
//! ```
//! use mps_nostd::geometry::{self, TankLayers};
//! use mps_nostd::{Capacity, Params, Solver};
//!
//! let (l0, dt) = (0.01, 1e-3);
//! let layers = TankLayers::filling(2, 4.0 * l0, l0);
//! let margin = (layers.total() + 1) as f64 * l0;
//! let params = Params::water(l0, dt, [-margin, -margin], [0.24 + margin, 0.16 + 4.0 * l0]);
//! let mut points = Vec::new();
//! geometry::dam_break(0.06, 0.12, 0.24, 0.16, l0, layers, &mut |kind, x, y| {
//!     points.push((kind, x, y));
//!     Ok(())
//! })?;
//! // Every buffer is sized before the run; nothing is allocated while stepping.
//! let capacity = Capacity::for_particles(points.len(), &params);
//! let mut f64s = vec![0.0; capacity.f64_words()];
//! let mut indices = vec![0; capacity.index_words()];
//! let mut solver = Solver::<2>::new(params, capacity, &mut f64s, &mut indices)?;
//! for (kind, x, y) in points {
//!     solver.add(kind, x, y)?;
//! }
//! solver.prepare()?;
//! for _ in 0..40 {
//!     solver.step()?;
//! }
//! assert_eq!(solver.digest(), 0xa30c_80ac_f67f_ad82);
//! # Ok::<(), mps_nostd::Error>(())
//! ```
#![no_std]
// The public items' docs name the operators they use; without `internals` those are
// crate-private and the links have no page (docs.rs builds with the feature).
#![cfg_attr(not(feature = "internals"), allow(rustdoc::private_intra_doc_links))]
#![warn(clippy::too_many_lines)]

/// Declares the operator modules: public with the `internals` feature (the lattice tests
/// in `tests/` call the operators one by one), crate-private without it, so that rustc's
/// dead-code lint sees every operator item the solver does not use. The types a caller
/// names (options, errors, the capacity) are re-exported below either way.
macro_rules! operators {
    ($($name:ident),* $(,)?) => {
        $(
            #[cfg(feature = "internals")]
            pub mod $name;
            #[cfg(not(feature = "internals"))]
            pub(crate) mod $name;
        )*
    };
}

operators!(boundary, linalg, memory, models, neighbours, pressure);
pub mod digest;
pub mod error;
pub mod index;
pub mod parallel;
pub mod params;
pub mod particles;
pub mod real;
pub mod solver;

pub use boundary::mirror::{Across, Plane};
pub use boundary::motion::{AfterMotion, Motion};
pub use error::{CheckpointError, Error, Param, Quantity, Resource, StateError};
pub use index::Index;
pub use linalg::cg::Preconditioner;
pub use memory::Capacity;
pub use models::collision::{Collision, WallContact};
pub use models::gradient::GradientVariant;
pub use models::laplacian::WallCondition;
pub use parallel::{Executor, Sequential};
pub use params::{Damping, Params};
pub use particles::solids::{Solid, Solids};
pub use particles::{geometry, Kind};
pub use pressure::source::{DensityWeight, PpeSource, DEFAULT_GAMMA};
pub use pressure::walls::WallPressure;
pub use real::Real;
pub use solver::{Phase, Solver, StepStats};
