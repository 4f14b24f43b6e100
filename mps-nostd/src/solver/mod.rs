//! The MPS solver on fixed buffers: its state, set-up and accessors. The time step of
//! Fig. 4 is [`Solver::step`], a list of phases, each phase in the file named for it.

use crate::boundary::mirror::Walls;
use crate::digest::Fnv1a;
use crate::error::{Error, Resource, StateError};
use crate::index::Index;
use crate::linalg::deflation::{CoarseBuffers, CoarseFailure, CoarseShape};
use crate::memory::{self, Capacity, PpeBuffers, Sort, Vectors};
use crate::models::kernel::KernelConstants;
use crate::neighbours::{Grid, NeighbourLists};
use crate::params::Params;
use crate::particles::flags::{group_bits, SURFACE};
use crate::particles::{Kind, Vec3};
use crate::real::Real;
use state::State;

mod checkpoint;
mod checks;
mod correction;
mod explicit;
mod neighbours;
mod pressure;
mod state;
mod step;
mod walls;

pub use checkpoint::{stream_capacity, MAGIC as CHECKPOINT_MAGIC, VERSION as CHECKPOINT_VERSION};
pub use step::Phase;

/// The borrowed [`crate::particles::View`] of the first `$n` particles of a
/// [`crate::memory::Fields`], borrowing each field on its own (so the phase may write the others);
/// `z` and `w` are empty in 2D.
macro_rules! view {
    ($f:expr, $n:expr) => {
        $crate::particles::View::<D> {
            x: &$f.x[..$n],
            y: &$f.y[..$n],
            z: &$f.z[..$n.min($f.z.len())],
            u: &$f.u[..$n],
            v: &$f.v[..$n],
            w: &$f.w[..$n.min($f.w.len())],
            p: &$f.p[..$n],
            kind: &$f.kind[..$n],
            flags: &$f.flags[..$n],
        }
    };
}
pub(crate) use view;

/// The borrowed [`crate::particles::Points`] (positions and kinds) of the first `$n`
/// particles of a [`crate::memory::Fields`], for phases that write the flag words beside them.
macro_rules! points {
    ($f:expr, $n:expr) => {
        $crate::particles::Points::<D> {
            x: &$f.x[..$n],
            y: &$f.y[..$n],
            z: &$f.z[..$n.min($f.z.len())],
            kind: &$f.kind[..$n],
        }
    };
}
pub(crate) use points;

/// What one step did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    /// CG iterations of the PPE.
    pub cg_iterations: usize,
    /// Final relative CG residual.
    pub cg_residual: Real,
    /// PPE unknowns.
    pub unknowns: usize,
    /// Free-surface particles (eq. 17), including pinned ones.
    pub surface: usize,
    /// Fluid groups without a free-surface particle that were pinned (see
    /// [`crate::pressure::pinning`]).
    pub pinned: usize,
    /// Neighbour-list rebuilds during the step.
    pub list_builds: usize,
    /// Rows those rebuilds kept as they were: wall particles in no motion whose rows
    /// held no moving particle and that none has come within the list radius of, so a
    /// full build would give the same rows.
    pub rows_kept: usize,
    /// Coarse unknowns of the deflation (0 with Jacobi, or when it could not be built).
    pub coarse: usize,
    /// Why the deflation could not be built this step, when it could not: CG then ran
    /// with Jacobi alone.
    pub coarse_fallback: Option<CoarseFailure>,
    /// Courant number at the start of the step.
    pub courant: Real,
    /// Time step used (the case's, or smaller with `adaptive_dt`).
    pub dt: Real,
    /// Fluid particles put back across a mirror wall they had crossed (eq. 16 walls;
    /// see [`crate::boundary::put_back::keep_inside`]).
    pub put_back: usize,
    /// Fluid unknowns solved below `-rho |g| l0` (the hydrostatic pressure of one
    /// particle layer) and set to 0 by `clamp_negative_pressure`: the step's holes that
    /// are suction rather than rounding about `P = 0`.
    pub suction: usize,
}

/// The MPS solver working inside caller-provided arenas, in `D` = 2 (the default) or 3
/// space dimensions: the dimension is a constant of the compiled code, so the 2D solver
/// runs exactly the 2D operations. Gravity acts along y in both; in 3D, z is the
/// horizontal axis across the tank.
pub struct Solver<'a, const D: usize = 2> {
    params: Params,
    capacity: Capacity,
    grid: Grid,
    small: KernelConstants,
    large: KernelConstants,
    /// What a checkpoint saves.
    state: State<'a>,
    /// The rows in the lists are those of a completed build (or of the build a restored
    /// checkpoint saved), so the next build may keep the rows of still particles
    /// (`Solver::ensure_lists`); clear before the first build and during a build.
    rows_known: bool,
    /// The mirror walls of eq. (16) at the current step.
    walls: Walls,
    /// The deflation factorised this step, if it could be.
    coarse_shape: Option<CoarseShape>,
    vec: Vectors<'a>,
    ppe: PpeBuffers<'a>,
    coarse: CoarseBuffers<'a>,
    sort: Sort<'a>,
}

impl<'a, const D: usize> Solver<'a, D> {
    /// A solver with `capacity` inside the arenas `f64s` and `indices`, which must hold
    /// at least [`Capacity::f64_words`] and [`Capacity::index_words`] words. The
    /// parameters and the capacity must be of dimension `D` ([`Error::Dimension`]), and
    /// the capacity's numbers must fit an [`Index`] ([`Capacity::check_index_range`]).
    pub fn new(
        params: Params,
        capacity: Capacity,
        f64s: &'a mut [Real],
        indices: &'a mut [Index],
    ) -> Result<Self, Error> {
        const { assert!(D == 2 || D == 3, "a solver is 2D or 3D") };
        for dimension in [params.dimension(), capacity.dimension] {
            if dimension != D {
                return Err(Error::Dimension {
                    params: dimension,
                    solver: D,
                });
            }
        }
        params.validate()?;
        capacity.check_index_range()?;
        capacity.check_arenas(f64s.len(), indices.len())?;
        capacity.check_preconditioner::<D>(&params)?;
        let grid = params.grid();
        if grid.cells() > capacity.cells {
            return Err(Error::Capacity {
                what: Resource::Cells,
                need: grid.cells(),
                capacity: capacity.cells,
            });
        }
        // Whatever the arenas held before must not reach the results: the CG products
        // read (with zero coefficients) vector entries of particles that are not
        // unknowns, and 0 * NaN would be NaN. Zeroing once makes a run depend only on
        // its inputs.
        f64s.fill(0.0);
        indices.fill(0);
        let b = memory::carve(&capacity, &grid, params.near_radius(), f64s, indices);
        Ok(Solver {
            params,
            capacity,
            grid,
            small: KernelConstants::on_lattice::<D>(params.re_small(), params.l0),
            large: KernelConstants::on_lattice::<D>(params.re_large(), params.l0),
            state: State::empty(b.fields, b.lists, b.cell_of),
            rows_known: false,
            walls: Walls::default(),
            coarse_shape: None,
            vec: b.vectors,
            ppe: b.ppe,
            coarse: b.coarse,
            sort: b.sort,
        })
    }

    /// Adds a particle at `pos` with velocity `vel` (third components ignored in 2D).
    /// Fails when the particle slots are full, when called after [`Solver::prepare`], or
    /// when the point lies outside the grid domain.
    pub fn add_at(&mut self, kind: Kind, pos: Vec3, vel: Vec3) -> Result<(), Error> {
        if self.state.prepared {
            return Err(Error::State(StateError::AddAfterPrepare));
        }
        if self.state.n >= self.capacity.particles {
            return Err(Error::Capacity {
                what: Resource::Particles,
                need: self.state.n + 1,
                capacity: self.capacity.particles,
            });
        }
        let z = if D == 3 { pos[2] } else { self.grid.origin_z };
        if self.grid.cell_of_point(pos[0], pos[1], z).is_none() || kind == Kind::Retired {
            return Err(Error::OutsideDomain {
                particle: self.state.n,
            });
        }
        let (i, f) = (self.state.n, &mut self.state.f);
        (f.x[i], f.y[i], f.u[i], f.v[i]) = (pos[0], pos[1], vel[0], vel[1]);
        if D == 3 {
            (f.z[i], f.w[i]) = (pos[2], vel[2]);
        }
        (f.p[i], f.nd[i]) = (0.0, 0.0);
        (f.kind[i], f.flags[i]) = (kind.code() as Index, 0);
        self.state.n += 1;
        Ok(())
    }

    /// Adds a wall or dummy particle at `pos` that follows `Params::motions[motion]`
    /// (the moving gate of section 4.1). Fails like [`Solver::add_at`], and with
    /// [`Error::State`] for a fluid particle or an undefined motion.
    pub fn add_in_motion_at(&mut self, kind: Kind, pos: Vec3, motion: usize) -> Result<(), Error> {
        if kind != Kind::Wall && kind != Kind::Dummy {
            return Err(Error::State(StateError::FluidInMotion));
        }
        let defined = self.params.motions.get(motion).is_some_and(Option::is_some);
        if !defined {
            return Err(Error::State(StateError::UndefinedMotion));
        }
        self.add_at(kind, pos, [0.0; 3])?;
        self.state.f.flags[self.state.n - 1] = group_bits(motion);
        Ok(())
    }

    /// Ends the set-up: builds the neighbour lists and the initial number density.
    pub fn prepare(&mut self) -> Result<(), Error> {
        if self.state.prepared {
            return Err(Error::State(StateError::PreparedTwice));
        }
        self.state.prepared = true;
        self.ensure_lists(&crate::parallel::Sequential)?;
        self.update_walls(0.0, self.params.dt);
        self.update_number_density(&crate::parallel::Sequential);
        Ok(())
    }

    /// FNV-1a digest over the bits of every particle's kind, position, velocity and
    /// pressure, in particle order, plus the step count (in 3D each position is `x, y,
    /// z` and each velocity `u, v, w`).
    pub fn digest(&self) -> u64 {
        let mut h = Fnv1a::default();
        h.word(self.state.steps);
        let f = &self.state.f;
        for i in 0..self.state.n {
            h.word(f.kind[i] as u64);
            h.float(f.x[i]);
            h.float(f.y[i]);
            if D == 3 {
                h.float(f.z[i]);
            }
            h.float(f.u[i]);
            h.float(f.v[i]);
            if D == 3 {
                h.float(f.w[i]);
            }
            h.float(f.p[i]);
        }
        h.0
    }

    /// Parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }
    /// Capacities.
    pub fn capacity(&self) -> &Capacity {
        &self.capacity
    }
    /// Constants of the small radius (gradient, viscosity, free surface).
    pub fn small_kernel(&self) -> &KernelConstants {
        &self.small
    }
    /// Constants of the large radius (PPE).
    pub fn large_kernel(&self) -> &KernelConstants {
        &self.large
    }
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.state.n
    }
    /// True when no particle was added.
    pub fn is_empty(&self) -> bool {
        self.state.n == 0
    }
    /// Simulated time (s).
    pub fn time(&self) -> Real {
        self.state.time
    }
    /// Steps done.
    pub fn steps(&self) -> u64 {
        self.state.steps
    }
    /// Fluid particles retired after leaving the grid domain.
    pub fn retired(&self) -> usize {
        self.state.retired
    }
    /// Wall and dummy particles removed by their motion
    /// ([`crate::boundary::motion::AfterMotion::Remove`]) or by leaving the grid domain.
    pub fn walls_removed(&self) -> usize {
        self.state.walls_removed
    }
    /// Fluid particles put back across mirror walls (eq. 16) over the run.
    pub fn put_back(&self) -> usize {
        self.state.put_back
    }
    /// x positions.
    pub fn x(&self) -> &[Real] {
        &self.state.f.x[..self.state.n]
    }
    /// y positions.
    pub fn y(&self) -> &[Real] {
        &self.state.f.y[..self.state.n]
    }
    /// z positions (empty in 2D).
    pub fn z(&self) -> &[Real] {
        &self.state.f.z[..self.state.n.min(self.state.f.z.len())]
    }
    /// z velocities (empty in 2D).
    pub fn w(&self) -> &[Real] {
        &self.state.f.w[..self.state.n.min(self.state.f.w.len())]
    }
    /// x velocities.
    pub fn u(&self) -> &[Real] {
        &self.state.f.u[..self.state.n]
    }
    /// y velocities.
    pub fn v(&self) -> &[Real] {
        &self.state.f.v[..self.state.n]
    }
    /// Pressures.
    pub fn pressure(&self) -> &[Real] {
        &self.state.f.p[..self.state.n]
    }
    /// Number densities `n*` of the last step (small radius).
    pub fn number_density(&self) -> &[Real] {
        &self.state.f.nd[..self.state.n]
    }
    /// Kind of particle `i`.
    pub fn kind(&self, i: usize) -> Kind {
        Kind::from_code(crate::index::widen(self.state.f.kind[i]))
    }
    /// Whether particle `i` was on the free surface in the last step.
    pub fn is_surface(&self, i: usize) -> bool {
        self.state.f.flags[i] & SURFACE != 0
    }
    /// The neighbour lists (built at the last rebuild).
    pub fn neighbour_lists(&self) -> &NeighbourLists<'a> {
        &self.state.lists
    }
    /// The borrowed view of every particle's fields.
    pub fn view(&self) -> crate::particles::View<'_, D> {
        view!(self.state.f, self.state.n)
    }
}

impl Solver<'_, 2> {
    /// Adds a particle at rest at `(x, y)`; see [`Solver::add_at`].
    pub fn add(&mut self, kind: Kind, x: Real, y: Real) -> Result<(), Error> {
        self.add_at(kind, [x, y, 0.0], [0.0; 3])
    }

    /// Adds a wall or dummy particle at `(x, y)` that follows `Params::motions[motion]`;
    /// see [`Solver::add_in_motion_at`].
    pub fn add_in_motion(
        &mut self,
        kind: Kind,
        x: Real,
        y: Real,
        motion: usize,
    ) -> Result<(), Error> {
        self.add_in_motion_at(kind, [x, y, 0.0], motion)
    }

    /// Adds a particle at `(x, y)` with velocity `(u, v)`; see [`Solver::add_at`].
    pub fn add_moving(
        &mut self,
        kind: Kind,
        x: Real,
        y: Real,
        u: Real,
        v: Real,
    ) -> Result<(), Error> {
        self.add_at(kind, [x, y, 0.0], [u, v, 0.0])
    }
}
