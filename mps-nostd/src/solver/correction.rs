//! The correction phase: the pressure gradient of eq. (4) corrects the velocity and the
//! position (eqs. 13-15); particles that crossed a mirror wall are put back.

use super::step::StepContext;
use super::{view, Solver};
use crate::boundary::put_back::keep_inside;
use crate::memory::Fields;
use crate::models::gradient::{self, GradientModel};
use crate::models::stabilization;
use crate::parallel::{each_vector, Executor};
use crate::particles::FLUID;
use crate::real::Real;

impl<const D: usize> Solver<'_, D> {
    /// `u' = -dt/rho grad P` (eq. 4 with the projection's radius, see
    /// [`crate::pressure::source`]), `u = u* + u'`, `r = r* + dt u'` for every fluid
    /// particle; returns how many fluid particles were put back across a mirror wall.
    pub(super) fn correct(&mut self, ctx: &StepContext, exec: &dyn Executor) -> usize {
        let (n, prm, dt) = (self.state.n, self.params, ctx.dt);
        let gk = prm.source.projection_kernel(&self.small, &self.large);
        let model = GradientModel {
            variant: prm.gradient,
            corrected: prm.gradient_correction,
            reflect_solids: (prm.wall_pressure.from_fluid()).then_some((ctx.rho_dt, ctx.rho_g)),
            corrected_surface: prm.gc_surface,
        };
        let view = view!(self.state.f, n);
        let out = self.vec.components().map(|c| &mut c[..n]);
        let (walls, lists) = (&self.walls, &self.state.lists);
        each_vector::<D>(exec, out, |i| {
            (view.kind[i] == FLUID).then(|| {
                gradient::at(i, &gk, model, walls, &view, lists).map(|g| -dt / prm.density * g)
            })
        });
        let corr = self.vec.components().map(|c| &*c);
        let corr2 = add_scaled::<D>(&mut self.state.f, n, (1.0, dt), corr);
        self.state.moved += dt * crate::real::sqrt(corr2);
        if let Some(s) = prm.stabilization {
            let view = view!(self.state.f, n);
            let lists = &self.state.lists;
            let out = self.vec.components().map(|c| &mut c[..n]);
            let d = s * prm.l0;
            each_vector::<D>(exec, out, |i| {
                (view.kind[i] == FLUID).then(|| stabilization::displacement(i, d, &view, lists))
            });
            let shift = self.vec.components().map(|c| &*c);
            let moved2 = add_scaled::<D>(&mut self.state.f, n, (1.0 / dt, 1.0), shift);
            self.state.moved += crate::real::sqrt(moved2);
        }
        let f = &mut self.state.f;
        if let Some(d) = prm.damping.filter(|d| self.state.time < d.until) {
            let factor = crate::real::exp(-dt / d.time_constant);
            for i in 0..n {
                if f.kind[i] == FLUID {
                    f.u[i] *= factor;
                    f.v[i] *= factor;
                    if D == 3 {
                        f.w[i] *= factor;
                    }
                }
            }
        }
        let (count, shift) = keep_inside::<D>(
            &self.walls,
            0.5 * prm.l0,
            [f.x, f.y, f.z],
            [f.u, f.v, f.w],
            &f.kind[..n],
        );
        self.state.put_back += count;
        self.state.moved += shift;
        count
    }
}

/// `u += a c`, `r += b c` for every fluid particle, `c` in components `c`; returns the
/// largest `|c|^2`. The correction (eqs. 13-15) is `(a, b) = (1, dt)` with `c = u'`; the
/// stabilisation's shift is `(1 / dt, 1)` with `c` the displacement. A factor of 1 is
/// exact, so both keep the bits of adding `c` itself.
fn add_scaled<const D: usize>(
    f: &mut Fields,
    n: usize,
    (a, b): (Real, Real),
    c: [&[Real]; 3],
) -> Real {
    let [cx, cy, cz] = c;
    let mut most: Real = 0.0;
    for i in 0..n {
        if f.kind[i] != FLUID {
            continue;
        }
        f.u[i] += a * cx[i];
        f.v[i] += a * cy[i];
        f.x[i] += b * cx[i];
        f.y[i] += b * cy[i];
        let mut c2 = cx[i] * cx[i] + cy[i] * cy[i];
        if D == 3 {
            f.w[i] += a * cz[i];
            f.z[i] += b * cz[i];
            c2 += cz[i] * cz[i];
        }
        if c2 > most {
            most = c2;
        }
    }
    most
}
