//! The walls' phase: prescribed wall motion (the gate of section 4.1) and the mirror
//! walls of eq. (16) at the end of the step.

use super::Solver;
use crate::boundary::mirror::Walls;
use crate::models::laplacian::WallCondition;
use crate::particles::flags::group_of;
use crate::particles::RETIRED;
use crate::real::Real;

impl<const D: usize> Solver<'_, D> {
    /// Moves the walls over the step `[t, t + dt]`: the wall and dummy particles of
    /// every motion, then the mirror walls to `t + dt`.
    pub(super) fn move_walls(&mut self, dt: Real) {
        self.apply_motions(dt);
        if self.params.planes.iter().any(Option::is_some) {
            self.update_walls(self.state.time + dt, dt);
        }
    }

    /// The mirror walls at time `t` (wall velocity over the step of length `dt` ending
    /// at `t`).
    pub(super) fn update_walls(&mut self, t: Real, dt: Real) {
        let p = &self.params;
        let hydro = p.rho_g();
        let no_slip = p.wall == WallCondition::NoSlip;
        self.walls = Walls::at(&p.planes, &p.motions, t, dt, p.re_large(), hydro, no_slip);
    }

    /// Moves the wall and dummy particles of every motion over `[t, t + dt]` (velocity:
    /// displacement / dt) and retires those whose motion removes them.
    fn apply_motions(&mut self, dt: Real) {
        let (t0, t1) = (self.state.time, self.state.time + dt);
        if self.params.motions.iter().all(Option::is_none) {
            return;
        }
        let f = &mut self.state.f;
        let mut most: Real = 0.0;
        for i in 0..self.state.n {
            let Some(g) = group_of(f.flags[i]) else {
                continue;
            };
            let Some(m) = self.params.motions[g] else {
                continue;
            };
            if f.kind[i] == RETIRED {
                continue;
            }
            if m.removed_at(t1) {
                f.kind[i] = RETIRED;
                f.u[i] = 0.0;
                f.v[i] = 0.0;
                if D == 3 {
                    f.w[i] = 0.0;
                }
                f.p[i] = 0.0;
                self.state.walls_removed += 1;
                continue;
            }
            let d = m.displacement(t0, t1);
            f.x[i] += d[0];
            f.y[i] += d[1];
            f.u[i] = d[0] / dt;
            f.v[i] = d[1] / dt;
            let m2 = d[0] * d[0] + d[1] * d[1];
            if m2 > most {
                most = m2;
            }
        }
        self.state.moved += crate::real::sqrt(most);
    }
}
