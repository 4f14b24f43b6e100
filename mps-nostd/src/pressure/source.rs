//! The source term of the pressure Poisson equation.
//!
//! Eq. (12) drives the number density back to `n0` in one step:
//! `b_i = rho/dt^2 (n*_i - n0)/n0`. The mixed source of Tanaka & Masunaga (2010,
//! J. Comput. Phys. 229:4279) asks for a divergence-free velocity instead and keeps a
//! small share `gamma` of the density term against drift:
//! `b_i = -rho/dt div(u*)_i + gamma rho/dt^2 (n*_i - n0)/n0`.
//!
//! The higher-order source (HS) of Khayyer & Gotoh (2009) asks for a constant number
//! density instead, through the exact time derivative of eq. (5)
//! ([`crate::models::number_density::rate_at`]): `b_i = rho/(n0 dt) (Dn/Dt)*_i`. Their
//! error-compensating source (ECS, 2011) adds two terms weighted by the instantaneous
//! errors of the state at the start of the step, `alpha = |n^k - n0| / n0` and
//! `beta = |dt (Dn/Dt)^k| / n0`: `alpha rho/(n0 dt) (Dn/Dt)^k + beta rho/dt^2
//! (n^k - n0)/n0`, both zero for a fluid at rest on its lattice and both pushing apart
//! where the fluid is compressed or compressing.
//!
//! The velocity sources are projections: they remove `div u` (or `Dn/Dt`) after
//! `u = u* - dt/rho G P` only as far as the PPE's Laplacian `L` matches `D G`. So with
//! them the divergence `D` and the correction's gradient `G` use the PPE's radius
//! (`re_large`), not `re_small`; number density, free surface and viscosity keep
//! `re_small`. With mismatched radii the hydrostatic tank leaves the Courant limit
//! within a second (measured; `docs/wall-loads.md`). On a perfect lattice HS's
//! `-(1/n0) Dn/Dt` is 1.12-1.17 times the divergence model at 4.0 l0 (1.42 at 2.1 l0;
//! at 4.0 l0 lattice points sit on the cut-off, where `w' = -1/re` does not vanish), so
//! with HS the projection over-corrects by that much and converges.

use crate::index::Index;

use crate::real::Real;
use crate::boundary::mirror::Walls;
use crate::models::kernel::KernelConstants;
use crate::models::{divergence, number_density};
use crate::neighbours::NeighbourLists;
use crate::parallel::{each_block, each_block2, Executor};
use crate::particles::flags::walls_of;
use crate::particles::View;

/// The weight of the density term in the mixed source that Tanaka & Masunaga use.
pub const DEFAULT_GAMMA: Real = 0.01;

/// The source term of the pressure Poisson equation. Each variant holds exactly the
/// settings it reads, so a setting of one source cannot ride along with another.
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PpeSource {
    /// Eq. (12) as printed, `rho/dt^2 (n* - n0)/n0`, times `relaxation` (1 = as
    /// printed; `model.source_relaxation`).
    NumberDensity {
        /// Factor on the source, in (0, 1].
        relaxation: Real,
    },
    /// The mixed source of Tanaka & Masunaga (2010):
    /// `-rho/dt div(u*) + w rho/dt^2 (n* - n0)/n0`, the weight `w` of its density part
    /// from [`DensityWeight`].
    Mixed {
        /// How the density part is weighed.
        density: DensityWeight,
    },
    /// The higher-order source of Khayyer & Gotoh (2009), `rho/(n0 dt) (Dn/Dt)*`, with
    /// their error-compensating terms (2011) when `ecs` is set.
    HigherOrder {
        /// Add the error-compensating source (ECS).
        ecs: bool,
    },
}

/// The weight of the mixed source's density part.
///
/// With `gamma` fixed the density term removes the share `gamma` of a number-density
/// error per step, so its rate `gamma / dt` (and its stiffness against the velocity
/// part, which scales as `1/dt`) grows as the step shrinks: halving the step is then a
/// different scheme, not a finer one. `dt / T` removes the error over the time `T`
/// whatever the step, the adaptive one included.
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DensityWeight {
    /// The share `gamma` per step (`model.gamma`, Tanaka & Masunaga's 0.01 by default).
    Gamma(Real),
    /// `dt / T` with the relaxation time `T` in seconds
    /// (`model.density_relaxation_time`).
    RelaxationTime(Real),
}

impl PpeSource {
    /// Eq. (12) as printed (relaxation 1).
    pub const NUMBER_DENSITY: PpeSource = PpeSource::NumberDensity { relaxation: 1.0 };

    /// The mixed source with the fixed weight `gamma`.
    pub const fn mixed(gamma: Real) -> PpeSource {
        PpeSource::Mixed {
            density: DensityWeight::Gamma(gamma),
        }
    }
}

/// The state at the start of the step that the error-compensating source reads: the
/// number density `n^k` and its rate `(Dn/Dt)^k` at the PPE's radius, per particle.
#[derive(Clone, Copy, Debug)]
pub struct StartOfStep<'a> {
    /// `n^k`.
    pub n: &'a [Real],
    /// `(Dn/Dt)^k`.
    pub rate: &'a [Real],
}

impl PpeSource {
    /// The factor on `rho/dt^2 (n* - n0)/n0` at step `dt`: the relaxation of eq. (12),
    /// or the mixed source's [`DensityWeight`] (`gamma`, or `dt / T`); 0 for HS.
    pub fn density_weight(self, dt: Real) -> Real {
        match self {
            PpeSource::NumberDensity { relaxation } => relaxation,
            PpeSource::Mixed {
                density: DensityWeight::Gamma(gamma),
            } => gamma,
            PpeSource::Mixed {
                density: DensityWeight::RelaxationTime(t),
            } => dt / t,
            PpeSource::HigherOrder { .. } => 0.0,
        }
    }

    /// Whether the error-compensating source needs the [`StartOfStep`] state.
    pub fn needs_start_of_step(self) -> bool {
        self == PpeSource::HigherOrder { ecs: true }
    }

    /// The kernel of the projection, the correction's gradient (eq. 4) and the
    /// divergence: `small` for eq. (12), the PPE's `large` for the mixed source.
    pub fn projection_kernel(
        self,
        small: &KernelConstants,
        large: &KernelConstants,
    ) -> KernelConstants {
        match self {
            PpeSource::NumberDensity { .. } => *small,
            PpeSource::Mixed { .. } | PpeSource::HigherOrder { .. } => *large,
        }
    }

    /// Adds the velocity part of the source to the right-hand side `b` (`b[k]` belongs
    /// to particle `unknowns[k]`): for the mixed source `-rho/dt div(u*)`, the real
    /// neighbours' divergence first, then the mirror ghosts'; for HS
    /// `rho/(n0 dt) (Dn/Dt)*` and, with ECS, its two terms from `start`. Nothing for
    /// eq. (12).
    #[allow(clippy::too_many_arguments)]
    pub fn add_velocity_part<const D: usize>(
        self,
        density: Real,
        dt: Real,
        large: &KernelConstants,
        walls: &Walls,
        view: &View<D>,
        lists: &NeighbourLists,
        unknowns: &[Index],
        start: Option<StartOfStep>,
        (b, exec): (&mut [Real], &dyn Executor),
    ) {
        let b = &mut b[..unknowns.len()];
        match self {
            PpeSource::NumberDensity { .. } => {}
            PpeSource::Mixed { .. } => {
                let div = Divergence {
                    rho_dt: density / dt,
                    large,
                    walls,
                    view,
                    lists,
                    wall_normal: false,
                    push_only: false,
                };
                each_block(exec, 0, b, &|first, b| {
                    div.subtract_from(&unknowns[first..first + b.len()], b)
                })
            }
            PpeSource::HigherOrder { ecs } => each_block(exec, 0, b, &|first, b| {
                let (n0, to_b) = (large.n0, density / (large.n0 * dt));
                for (b, &i) in b.iter_mut().zip(&unknowns[first..]) {
                    let i = i as usize;
                    *b += to_b * number_density::rate_of_particle(i, large.re, walls, view, lists);
                    if let (true, Some(s)) = (ecs, start) {
                        let alpha = crate::real::fabs(s.n[i] - n0) / n0;
                        let beta = crate::real::fabs(dt * s.rate[i]) / n0;
                        *b += alpha * to_b * s.rate[i];
                        *b += beta * density / (dt * dt) * (s.n[i] - n0) / n0;
                    }
                }
            }),
        }
    }
}

/// What the mixed source's velocity part, `rho/dt div(u*)`, reads: `rho/dt`, the PPE's
/// kernel, the mirror walls, the particles after the explicit step and their lists.
#[derive(Clone, Copy)]
pub struct Divergence<'a, const D: usize> {
    /// `rho / dt`.
    pub rho_dt: Real,
    /// The PPE's kernel (the projection's radius).
    pub large: &'a KernelConstants,
    /// The mirror walls.
    pub walls: &'a Walls,
    /// The particles, velocities `u*`.
    pub view: &'a View<'a, D>,
    /// The neighbour lists.
    pub lists: &'a NeighbourLists<'a>,
    /// Take fluid-solid pairs along the wall normal ([`divergence::at_with`]).
    pub wall_normal: bool,
    /// A moving solid pushes and never pulls ([`divergence::at_with`]).
    pub push_only: bool,
}

impl<const D: usize> Divergence<'_, D> {
    /// `rho/dt div(u*)_i` over the real neighbours and over the mirror ghosts (`+0`
    /// without walls: subtracting it leaves every value as it is).
    fn term(&self, i: usize) -> (Real, Real) {
        let Divergence {
            rho_dt,
            large,
            walls,
            view,
            lists,
            wall_normal,
            push_only,
        } = *self;
        let normal = if wall_normal {
            crate::models::wall_side::wall_normal(i, large.re, &view.points(), lists)
        } else {
            None
        };
        let real = rho_dt * divergence::at_with(i, large, (normal, push_only), view, lists);
        if walls_of(view.flags[i]) == 0 {
            return (real, 0.0);
        }
        (
            real,
            rho_dt * divergence::ghosts(i, large, walls, view, lists),
        )
    }

    /// Subtracts the velocity part from `b` (`b[k]` of particle `unknowns[k]`), the
    /// real neighbours' divergence first, then the mirror ghosts'.
    fn subtract_from(&self, unknowns: &[Index], b: &mut [Real]) {
        for (b, &i) in b.iter_mut().zip(unknowns) {
            let (real, ghosts) = self.term(i as usize);
            *b -= real;
            *b -= ghosts;
        }
    }

    /// The velocity part apart from `b`: `real[k]` and `ghosts[k]` of unknown `k` as
    /// [`PpeSource::add_velocity_part`] subtracts them, on `exec`'s blocks, so that it
    /// can run while the matrix is assembled into `b`; [`subtract_divergence`] then
    /// gives `b` the same bits.
    pub fn terms(
        &self,
        unknowns: &[Index],
        (real, ghosts): (&mut [Real], &mut [Real]),
        exec: &dyn Executor,
    ) {
        let m = unknowns.len();
        each_block2(
            exec,
            0,
            &mut real[..m],
            &mut ghosts[..m],
            &|first, real, ghosts| {
                let rows = &unknowns[first..first + real.len()];
                for ((r, g), &i) in real.iter_mut().zip(ghosts.iter_mut()).zip(rows) {
                    (*r, *g) = self.term(i as usize);
                }
            },
        );
    }
}

/// `b[k] -= real[k]`, then `b[k] -= ghosts[k]`: the mixed source's velocity part from
/// [`Divergence::terms`].
pub fn subtract_divergence(b: &mut [Real], real: &[Real], ghosts: &[Real]) {
    for ((b, &r), &g) in b.iter_mut().zip(real).zip(ghosts) {
        *b -= r;
        *b -= g;
    }
}
