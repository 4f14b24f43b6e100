//! The explicit phases: viscosity and gravity give the temporary velocity `u*` and
//! position `r*` (eq. 11), then the collision model (Koshizuka et al. 1998) acts on them.

use super::{view, Solver};
use crate::boundary::mirror::update_masks;
use crate::memory::Fields;
use crate::models::collision::{self, Collision};
use crate::models::{laplacian, turbulence};
use crate::parallel::{each_vector, Executor};
use crate::particles::FLUID;
use crate::real::Real;

impl<const D: usize> Solver<'_, D> {
    /// `u* = u + dt (nu lap u + g)` with the viscous Laplacian of eq. (9) (and its mirror
    /// ghosts), then `r* = r + dt u*` (eq. 11), for every fluid particle; with an SPS
    /// constant, `nu + nu_t,i` for `nu` ([`turbulence`]).
    pub(super) fn viscosity_and_gravity(&mut self, dt: Real, exec: &dyn Executor) {
        let (n, prm) = (self.state.n, self.params);
        let f = &mut self.state.f;
        update_masks::<D>(&self.walls, [f.x, f.y, f.z], &f.kind[..n], f.flags);
        let view = view!(self.state.f, n);
        let out = self.vec.components().map(|c| &mut c[..n]);
        let (small, walls, lists) = (&self.small, &self.walls, &self.state.lists);
        each_vector::<D>(exec, out, |i| {
            (view.kind[i] == FLUID).then(|| {
                let lap = laplacian::viscous_at(i, small, prm.wall, walls, &view, lists);
                let nu = match prm.smagorinsky {
                    None => prm.viscosity,
                    Some(cs) => {
                        let s = turbulence::strain_rate_at(i, small, prm.wall, &view, lists);
                        prm.viscosity + turbulence::eddy_viscosity(cs, prm.l0, s)
                    }
                };
                [
                    view.u[i] + dt * (nu * lap[0] + prm.gravity[0]),
                    view.v[i] + dt * (nu * lap[1] + prm.gravity[1]),
                    if D == 3 {
                        view.w[i] + dt * (nu * lap[2])
                    } else {
                        0.0
                    },
                ]
            })
        });
        let us = self.vec.components().map(|c| &*c);
        let step_move2 = take_velocity::<D>(&mut self.state.f, n, dt, us);
        self.state.moved += dt * crate::real::sqrt(step_move2);
    }

    /// The collision model on `u*`, `r*`: every fluid particle's velocity after its
    /// collisions is computed from the velocities before any of them (gathered in the
    /// [`crate::memory::Vectors::components`] lease), so the result does not depend on
    /// the particle order; positions move
    /// by `dt` times the velocity change.
    pub(super) fn collide(&mut self, c: Collision, dt: Real, exec: &dyn Executor) {
        let n = self.state.n;
        let l0 = self.params.l0;
        let inner = collision::pair_reach::<D>(c.wall_distance_ratio) * l0;
        let distances = [c.distance_ratio * l0, c.wall_distance_ratio * l0, inner];
        let normal_radius = self.large.re;
        let f = &mut self.state.f;
        update_masks::<D>(&self.walls, [f.x, f.y, f.z], &f.kind[..n], f.flags);
        let view = view!(self.state.f, n);
        let out = self.vec.components().map(|c| &mut c[..n]);
        let (walls, lists) = (&self.walls, &self.state.lists);
        each_vector::<D>(exec, out, |i| {
            (view.kind[i] == FLUID).then(|| {
                collision::velocity_after(
                    i,
                    (distances, c.wall_contact, normal_radius),
                    c.restitution,
                    walls,
                    &view,
                    lists,
                )
            })
        });
        let after = self.vec.components().map(|c| &*c);
        let moved2 = change_velocity::<D>(&mut self.state.f, n, dt, after);
        self.state.moved += dt * crate::real::sqrt(moved2);
    }
}

/// `u = u*`, `r* = r + dt u*` for every fluid particle (eq. 11), `u*` in components
/// `us`; returns the largest `|u*|^2`.
fn take_velocity<const D: usize>(f: &mut Fields, n: usize, dt: Real, us: [&[Real]; 3]) -> Real {
    let [us, vs, ws] = us;
    let mut most: Real = 0.0;
    for i in 0..n {
        if f.kind[i] != FLUID {
            continue;
        }
        f.u[i] = us[i];
        f.v[i] = vs[i];
        f.x[i] += dt * f.u[i];
        f.y[i] += dt * f.v[i];
        let mut m2 = f.u[i] * f.u[i] + f.v[i] * f.v[i];
        if D == 3 {
            f.w[i] = ws[i];
            f.z[i] += dt * f.w[i];
            m2 += f.w[i] * f.w[i];
        }
        if m2 > most {
            most = m2;
        }
    }
    most
}

/// The collided velocities `after` replace every fluid particle's, which moves by `dt`
/// times the change; returns the largest squared change.
fn change_velocity<const D: usize>(
    f: &mut Fields,
    n: usize,
    dt: Real,
    after: [&[Real]; 3],
) -> Real {
    let [cu, cv, cw] = after;
    let mut most: Real = 0.0;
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
        let mut m2 = du * du + dv * dv;
        if D == 3 {
            let dw = cw[i] - f.w[i];
            f.z[i] += dt * dw;
            f.w[i] = cw[i];
            m2 += dw * dw;
        }
        if m2 > most {
            most = m2;
        }
    }
    most
}
