//! The checks of a step: the Courant number (and the adaptive time step), non-finite
//! values, and the unknown a failed CG solve left furthest from its equation.

use super::{Solver, StepStats};
use crate::error::{Error, Quantity};
use crate::particles::FLUID;
use crate::real::Real;

impl<const D: usize> Solver<'_, D> {
    /// The time step of this step: the case's `dt`, or with `adaptive_dt` the step that
    /// meets `courant_max` exactly when `dt` would exceed it; any other excess of the
    /// Courant number `dt |u|max / l0` is an [`Error::Courant`] naming the fastest
    /// particle.
    pub(super) fn time_step(&self, stats: &mut StepStats) -> Result<Real, Error> {
        let prm = &self.params;
        let (fluid, who) = self.fastest();
        let wall = self.fastest_wall();
        let vmax = if wall > fluid { wall } else { fluid };
        let mut dt = prm.dt;
        if prm.adaptive_dt && dt * vmax > prm.courant_max * prm.l0 {
            dt = prm.courant_max * prm.l0 / vmax;
        }
        stats.dt = dt;
        stats.courant = dt * vmax / prm.l0;
        if stats.courant > prm.courant_max * (1.0 + crate::real::slack(1e-12)) {
            return Err(Error::Courant {
                step: self.state.steps,
                particle: who,
                moving_wall: wall > fluid,
                courant: stats.courant,
                limit: prm.courant_max,
            });
        }
        Ok(dt)
    }

    /// The speed of the fastest wall motion under way at the start of the step (the
    /// gate), 0 when none moves.
    fn fastest_wall(&self) -> Real {
        let t = self.state.time;
        let mut v2: Real = 0.0;
        for m in self.params.motions.iter().flatten() {
            if t >= m.start && t < m.end {
                let s = m.velocity[0] * m.velocity[0] + m.velocity[1] * m.velocity[1];
                if s > v2 {
                    v2 = s;
                }
            }
        }
        crate::real::sqrt(v2)
    }

    /// Largest fluid speed and the particle that has it.
    fn fastest(&self) -> (Real, usize) {
        let f = &self.state.f;
        let mut vmax2 = 0.0;
        let mut who = 0;
        for i in 0..self.state.n {
            if f.kind[i] == FLUID {
                let mut s = f.u[i] * f.u[i] + f.v[i] * f.v[i];
                if D == 3 {
                    s += f.w[i] * f.w[i];
                }
                if s > vmax2 {
                    vmax2 = s;
                    who = i;
                }
            }
        }
        (crate::real::sqrt(vmax2), who)
    }

    /// The PPE unknown with the largest CG residual `|r_i|` (valid right after a solve;
    /// the CG vectors are dense over the `m` unknowns), for the error message. NaN
    /// counts as largest.
    pub(super) fn largest_residual(&self, m: usize) -> usize {
        let (mut who, mut worst) = (0, -1.0);
        for (k, &i) in self.ppe.unknowns[..m].iter().enumerate() {
            let r = crate::real::fabs(self.vec.r[k]);
            if r.is_nan() {
                return i as usize;
            }
            if r > worst {
                (who, worst) = (i as usize, r);
            }
        }
        who
    }

    /// An [`Error::NonFinite`] for the first fluid particle with a non-finite position,
    /// velocity, pressure or number density.
    pub(super) fn check_finite(&self) -> Result<(), Error> {
        let f = &self.state.f;
        for i in 0..self.state.n {
            if f.kind[i] != FLUID {
                continue;
            }
            let z_ok = D == 2 || f.z[i].is_finite();
            let w_ok = D == 2 || f.w[i].is_finite();
            let q = if !(f.x[i].is_finite() && f.y[i].is_finite() && z_ok) {
                Some(Quantity::Position)
            } else if !(f.u[i].is_finite() && f.v[i].is_finite() && w_ok) {
                Some(Quantity::Velocity)
            } else if !f.p[i].is_finite() {
                Some(Quantity::Pressure)
            } else if !f.nd[i].is_finite() {
                Some(Quantity::NumberDensity)
            } else {
                None
            };
            if let Some(quantity) = q {
                return Err(Error::NonFinite {
                    step: self.state.steps,
                    particle: i,
                    quantity,
                });
            }
        }
        Ok(())
    }
}
