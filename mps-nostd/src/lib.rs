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
#![no_std]
#![warn(clippy::too_many_lines)]

pub mod boundary;
pub mod digest;
pub mod error;
pub mod linalg;
pub mod memory;
pub mod models;
pub mod neighbours;
pub mod parallel;
pub mod params;
pub mod particles;
pub mod pressure;
pub mod solver;

pub use boundary::mirror::{Across, Plane};
pub use boundary::motion::{AfterMotion, Motion};
pub use error::{CheckpointError, Error, Param, Quantity, Resource, StateError};
pub use linalg::cg::Preconditioner;
pub use memory::Capacity;
pub use models::collision::{Collision, WallContact};
pub use models::gradient::GradientVariant;
pub use models::laplacian::WallCondition;
pub use parallel::{Executor, Sequential};
pub use params::{Damping, Params};
pub use particles::solids::{Solid, Solids};
pub use particles::{geometry, Kind};
pub use pressure::source::PpeSource;
pub use pressure::walls::WallPressure;
pub use solver::{Phase, Solver, StepStats};
