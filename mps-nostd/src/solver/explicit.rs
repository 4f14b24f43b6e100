//! The explicit phases: viscosity and gravity give the temporary velocity `u*` and
//! position `r*` (eq. 11), then the collision model (Koshizuka et al. 1998) acts on them.

use super::{view, Solver};
use crate::boundary::mirror::update_masks;
use crate::models::collision::{self, Collision};
use crate::models::laplacian;
use crate::parallel::{each_particle2, Executor};
use crate::particles::FLUID;

impl Solver<'_> {
    /// `u* = u + dt (nu lap u + g)` with the viscous Laplacian of eq. (9) (and its mirror
    /// ghosts), then `r* = r + dt u*` (eq. 11), for every fluid particle.
    pub(super) fn viscosity_and_gravity(&mut self, dt: f64, exec: &dyn Executor) {
        let (n, prm) = (self.n, self.params);
        let f = &mut self.f;
        update_masks(&self.walls, f.x, f.y, &f.kind[..n], f.flags);
        let view = view!(self.f, n);
        let (us, vs) = (&mut self.vec.b[..n], &mut self.vec.r[..n]);
        let (small, walls, lists) = (&self.small, &self.walls, &self.lists);
        each_particle2(exec, us, vs, |i, us, vs| {
            if view.kind[i] == FLUID {
                let lap = laplacian::viscous_at(i, small, prm.wall, walls, &view, lists);
                *us = view.u[i] + dt * (prm.viscosity * lap[0] + prm.gravity[0]);
                *vs = view.v[i] + dt * (prm.viscosity * lap[1] + prm.gravity[1]);
            }
        });
        let (us, vs) = (&*self.vec.b, &*self.vec.r);
        let f = &mut self.f;
        let mut step_move2: f64 = 0.0;
        for i in 0..n {
            if f.kind[i] != FLUID {
                continue;
            }
            f.u[i] = us[i];
            f.v[i] = vs[i];
            f.x[i] += dt * f.u[i];
            f.y[i] += dt * f.v[i];
            let m2 = f.u[i] * f.u[i] + f.v[i] * f.v[i];
            if m2 > step_move2 {
                step_move2 = m2;
            }
        }
        self.moved += dt * libm::sqrt(step_move2);
    }

    /// The collision model on `u*`, `r*`: every fluid particle's velocity after its
    /// collisions is computed from the velocities before any of them (gathered in `z`,
    /// `d`), so the result does not depend on the particle order; positions move by
    /// `dt` times the velocity change.
    pub(super) fn collide(&mut self, c: Collision, dt: f64, exec: &dyn Executor) {
        let n = self.n;
        let distance = c.distance_ratio * self.params.l0;
        let f = &mut self.f;
        update_masks(&self.walls, f.x, f.y, &f.kind[..n], f.flags);
        let view = view!(self.f, n);
        let (cu, cv) = (&mut self.vec.z[..n], &mut self.vec.d[..n]);
        let (walls, lists) = (&self.walls, &self.lists);
        each_particle2(exec, cu, cv, |i, cu, cv| {
            if view.kind[i] == FLUID {
                (*cu, *cv) =
                    collision::velocity_after(i, distance, c.restitution, walls, &view, lists);
            }
        });
        let (cu, cv) = (&*self.vec.z, &*self.vec.d);
        let f = &mut self.f;
        let mut moved2: f64 = 0.0;
        for i in 0..n {
            if f.kind[i] != FLUID {
                continue;
            }
            let du = cu[i] - f.u[i];
            let dv = cv[i] - f.v[i];
            f.x[i] += dt * du;
            f.y[i] += dt * dv;
            f.u[i] = cu[i];
            f.v[i] = cv[i];
            let m2 = du * du + dv * dv;
            if m2 > moved2 {
                moved2 = m2;
            }
        }
        self.moved += dt * libm::sqrt(moved2);
    }
}
