//! The correction phase: the pressure gradient of eq. (4) corrects the velocity and the
//! position (eqs. 13-15); particles that crossed a mirror wall are put back.

use super::{view, Solver};
use crate::boundary::mirror::keep_inside;
use crate::models::gradient::{self, GradientModel};
use crate::parallel::{each_particle2, Executor};
use crate::particles::FLUID;
use crate::pressure::walls::WallPressure;

impl Solver<'_> {
    /// `u' = -dt/rho grad P` (eq. 4 with the projection's radius, see
    /// [`crate::pressure::source`]), `u = u* + u'`, `r = r* + dt u'` for every fluid
    /// particle; returns how many fluid particles were put back across a mirror wall.
    pub(super) fn correct(&mut self, dt: f64, exec: &dyn Executor) -> usize {
        let (n, prm) = (self.n, self.params);
        let gk = prm.source.projection_kernel(&self.small, &self.large);
        let model = GradientModel {
            variant: prm.gradient,
            corrected: prm.gradient_correction,
            reflect_solids: (prm.wall_pressure == WallPressure::Extrapolated).then_some((
                prm.density / dt,
                [prm.density * prm.gravity[0], prm.density * prm.gravity[1]],
            )),
        };
        let view = view!(self.f, n);
        let (cu, cv) = (&mut self.vec.b[..n], &mut self.vec.r[..n]);
        let (walls, lists) = (&self.walls, &self.lists);
        each_particle2(exec, cu, cv, |i, cu, cv| {
            if view.kind[i] == FLUID {
                let g = gradient::at(i, &gk, model, walls, &view, lists);
                *cu = -dt / prm.density * g[0];
                *cv = -dt / prm.density * g[1];
            }
        });
        let (cu, cv) = (&*self.vec.b, &*self.vec.r);
        let f = &mut self.f;
        let mut corr2: f64 = 0.0;
        for i in 0..n {
            if f.kind[i] != FLUID {
                continue;
            }
            f.u[i] += cu[i];
            f.v[i] += cv[i];
            f.x[i] += dt * cu[i];
            f.y[i] += dt * cv[i];
            let c2 = cu[i] * cu[i] + cv[i] * cv[i];
            if c2 > corr2 {
                corr2 = c2;
            }
        }
        self.moved += dt * libm::sqrt(corr2);
        if let Some(d) = prm.damping.filter(|d| self.time < d.until) {
            let factor = libm::exp(-dt / d.time_constant);
            for i in 0..n {
                if f.kind[i] == FLUID {
                    f.u[i] *= factor;
                    f.v[i] *= factor;
                }
            }
        }
        let (count, shift) =
            keep_inside(&self.walls, 0.5 * prm.l0, f.x, f.y, f.u, f.v, &f.kind[..n]);
        self.put_back += count;
        self.moved += shift;
        count
    }
}
