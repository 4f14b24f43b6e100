//! The correction phase: the pressure gradient of eq. (4) corrects the velocity and the
//! position (eqs. 13-15); particles that crossed a mirror wall are put back.

use super::{view, Solver};
use crate::boundary::put_back::keep_inside;
use crate::memory::Fields;
use crate::models::gradient::{self, GradientModel};
use crate::models::stabilization;
use crate::parallel::{each_vector, Executor};
use crate::particles::FLUID;
use crate::pressure::walls::WallPressure;

impl<const D: usize> Solver<'_, D> {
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
            corrected_surface: prm.gc_surface,
        };
        let view = view!(self.f, n);
        let v = &mut self.vec;
        let out = [&mut v.b[..n], &mut v.r[..n], &mut v.z[..n]];
        let (walls, lists) = (&self.walls, &self.lists);
        each_vector::<D>(exec, out, |i| {
            (view.kind[i] == FLUID).then(|| {
                gradient::at(i, &gk, model, walls, &view, lists).map(|g| -dt / prm.density * g)
            })
        });
        let corr = [&*self.vec.b, &*self.vec.r, &*self.vec.z];
        let corr2 = add_correction::<D>(&mut self.f, n, dt, corr);
        self.moved += dt * libm::sqrt(corr2);
        if let Some(s) = prm.stabilization {
            let view = view!(self.f, n);
            let lists = &self.lists;
            let v = &mut self.vec;
            let out = [&mut v.b[..n], &mut v.r[..n], &mut v.z[..n]];
            let d = s * prm.l0;
            each_vector::<D>(exec, out, |i| {
                (view.kind[i] == FLUID)
                    .then(|| stabilization::displacement(i, (d, d), &view, lists))
            });
            let shift = [&*self.vec.b, &*self.vec.r, &*self.vec.z];
            let moved2 = add_shift::<D>(&mut self.f, n, 1.0 / dt, shift);
            self.moved += libm::sqrt(moved2);
        }
        let f = &mut self.f;
        if let Some(d) = prm.damping.filter(|d| self.time < d.until) {
            let factor = libm::exp(-dt / d.time_constant);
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
        self.put_back += count;
        self.moved += shift;
        count
    }
}

/// `u += u'`, `r += dt u'` for every fluid particle (eqs. 13-15), `u'` in components
/// `corr`; returns the largest `|u'|^2`.
fn add_correction<const D: usize>(f: &mut Fields, n: usize, dt: f64, corr: [&[f64]; 3]) -> f64 {
    let [cu, cv, cw] = corr;
    let mut most: f64 = 0.0;
    for i in 0..n {
        if f.kind[i] != FLUID {
            continue;
        }
        f.u[i] += cu[i];
        f.v[i] += cv[i];
        f.x[i] += dt * cu[i];
        f.y[i] += dt * cv[i];
        let mut c2 = cu[i] * cu[i] + cv[i] * cv[i];
        if D == 3 {
            f.w[i] += cw[i];
            f.z[i] += dt * cw[i];
            c2 += cw[i] * cw[i];
        }
        if c2 > most {
            most = c2;
        }
    }
    most
}

/// `r += s`, `u += s / dt` for every fluid particle, `s` in components `shift`; returns
/// the largest `|s|^2`.
fn add_shift<const D: usize>(f: &mut Fields, n: usize, kick: f64, shift: [&[f64]; 3]) -> f64 {
    let [sx, sy, sz] = shift;
    let mut most: f64 = 0.0;
    for i in 0..n {
        if f.kind[i] != FLUID {
            continue;
        }
        f.x[i] += sx[i];
        f.y[i] += sy[i];
        f.u[i] += sx[i] * kick;
        f.v[i] += sy[i] * kick;
        let mut s2 = sx[i] * sx[i] + sy[i] * sy[i];
        if D == 3 {
            f.z[i] += sz[i];
            f.w[i] += sz[i] * kick;
            s2 += sz[i] * sz[i];
        }
        if s2 > most {
            most = s2;
        }
    }
    most
}
