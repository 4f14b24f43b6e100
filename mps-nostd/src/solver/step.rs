//! The semi-implicit time step of Fig. 4 as a list of named phases.

use super::{Solver, StepStats};
use crate::error::{Error, StateError};
use crate::parallel::{Executor, Sequential};
use crate::params::Params;
use crate::real::Real;

/// The phases of a step, in the order of Fig. 4 (reported by [`Solver::step_observed_on`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Neighbour-grid sort and list build (when the lists are stale).
    Neighbours,
    /// Viscosity and gravity, u* and r* (eq. 11).
    Explicit,
    /// Collision model.
    Collision,
    /// Number density n* (eq. 5) and free surface (eq. 17).
    NumberDensity,
    /// PPE assembly (eq. 12), the isolated-group check and the compression.
    Assembly,
    /// Coarse space of the deflation: `AZ`, `E` and its Cholesky factor.
    Coarse,
    /// Conjugate gradient.
    Cg,
    /// Pressure gradient and correction (eqs. 4, 13-15).
    Correction,
    /// End of the step.
    Done,
}

impl Phase {
    /// Every phase but `Done`, in order.
    pub const ALL: [Phase; 8] = [
        Phase::Neighbours,
        Phase::Explicit,
        Phase::Collision,
        Phase::NumberDensity,
        Phase::Assembly,
        Phase::Coarse,
        Phase::Cg,
        Phase::Correction,
    ];

    /// Lower-case name.
    pub const fn name(self) -> &'static str {
        match self {
            Phase::Neighbours => "neighbours",
            Phase::Explicit => "viscosity+gravity",
            Phase::Collision => "collision",
            Phase::NumberDensity => "number density",
            Phase::Assembly => "PPE assembly",
            Phase::Coarse => "coarse setup",
            Phase::Cg => "CG",
            Phase::Correction => "correction",
            Phase::Done => "done",
        }
    }
}

impl<const D: usize> Solver<'_, D> {
    /// One time step of Fig. 4: explicit viscosity and gravity (u*, r*, eq. 11),
    /// collision, number density n*, free surface (eq. 17), PPE (eq. 12) by CG, and the
    /// pressure correction (eqs. 13-15).
    pub fn step(&mut self) -> Result<StepStats, Error> {
        self.step_observed_on(&Sequential, &mut |_| {})
    }

    /// [`Solver::step`] with the per-particle phases run by `exec` (a host's thread
    /// pool): the same bits as `step` for any executor ([`crate::parallel`]).
    pub fn step_on(&mut self, exec: &dyn Executor) -> Result<StepStats, Error> {
        self.step_observed_on(exec, &mut |_| {})
    }

    /// [`Solver::step_on`], calling `observe(phase)` as each phase begins (and
    /// `observe(Phase::Done)` at the end), so a host can time the phases (on one thread:
    /// pass [`Sequential`]). The observer cannot change the state: the results are the
    /// same bits as `step`.
    pub fn step_observed_on(
        &mut self,
        exec: &dyn Executor,
        observe: &mut impl FnMut(Phase),
    ) -> Result<StepStats, Error> {
        if !self.state.prepared {
            return Err(Error::State(StateError::StepBeforePrepare));
        }
        let mut stats = StepStats::default();
        let dt = self.time_step(&mut stats)?;
        let ctx = StepContext::new(&self.params, dt);
        self.move_walls(dt);

        observe(Phase::Neighbours);
        self.refresh_lists(exec, &mut stats)?;
        self.start_of_step(exec);
        observe(Phase::Explicit);
        self.viscosity_and_gravity(dt, exec);
        observe(Phase::Neighbours);
        self.refresh_lists(exec, &mut stats)?;
        if let Some(collision) = self.params.collision {
            observe(Phase::Collision);
            self.collide(collision, dt, exec);
            observe(Phase::Neighbours);
            self.refresh_lists(exec, &mut stats)?;
        }

        observe(Phase::NumberDensity);
        self.update_number_density(exec);
        stats.surface = self.free_surface();
        observe(Phase::Assembly);
        let m = self.assemble_pressure_equation(&ctx, &mut stats, exec)?;
        observe(Phase::Coarse);
        self.factor_coarse_space(m, &mut stats);
        observe(Phase::Cg);
        self.solve_pressure(m, &mut stats)?;

        observe(Phase::Correction);
        self.extrapolate_wall_pressure(&ctx);
        stats.put_back = self.correct(&ctx, exec);
        self.check_finite()?;
        self.state.steps += 1;
        self.state.time += dt;
        observe(Phase::Done);
        Ok(stats)
    }
}

/// What the pressure phases of one step read of it: the step `dt` and the two factors
/// built from it, `rho / dt` (the divergence source and the wall condition) and `rho g`
/// (the wall condition and the mirror ghosts), computed once per step
/// ([`Params::rho_over_dt`], [`Params::rho_g`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct StepContext {
    /// The step (s).
    pub dt: Real,
    /// `rho / dt`.
    pub rho_dt: Real,
    /// `rho g`, per component.
    pub rho_g: [Real; 2],
}

impl StepContext {
    /// The context of a step `dt` under `params`.
    fn new(params: &Params, dt: Real) -> Self {
        StepContext {
            dt,
            rho_dt: params.rho_over_dt(dt),
            rho_g: params.rho_g(),
        }
    }
}
