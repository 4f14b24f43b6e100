//! The collision (anti-clustering) model of Koshizuka et al. (1998): two particles
//! closer than a collision distance that approach each other exchange momentum along
//! the line of centres, with a coefficient of restitution. All particles have equal
//! mass; wall and dummy particles, and the mirror ghosts of eq. (16), carry their wall
//! velocity, so a fluid particle bounces off them.
//!
//! Against wall and dummy particles the distance is its own: a face of a wall lattice
//! has gaps of radius `l0 sqrt(D - 1) / 2` between its particles (0.5 l0 in 2D, 0.71 l0
//! in 3D), and a free-surface particle (P = 0, so no pressure pushes it back) that
//! reaches a gap at a distance below that passes the wall row.

use crate::boundary::mirror::Walls;
use crate::neighbours::NeighbourLists;
use crate::particles::{dot, Vec3, View, FLUID, RETIRED};

/// The collision model's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collision {
    /// Collision distance between fluid particles as a multiple of `l0` (textbook
    /// value 0.5).
    pub distance_ratio: f64,
    /// Collision distance of a fluid particle from a wall or dummy particle, a multiple
    /// of `l0`. In 2D the wall's pressure turns a spray particle back at 0.5; in 3D a
    /// spray particle aimed at a gap passes the wall below 0.85, the host's 3D default.
    pub wall_distance_ratio: f64,
    /// Coefficient of restitution (textbook value 0.2).
    pub restitution: f64,
}

/// The velocity of fluid particle `i` after its collisions: starting from
/// `(u_i, v_i)`, every ghost and then every real neighbour that approaches, closer than
/// `distances[0]` (fluid, ghosts) or `distances[1]` (wall and dummy particles), takes
/// `(1 + e)/2` of the approach speed off `i` along the line of centres. The
/// neighbours' velocities are those before any collision of this step.
#[inline]
pub fn velocity_after<const D: usize>(
    i: usize,
    distances: [f64; 2],
    restitution: f64,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Vec3 {
    let [fluid, wall] = distances;
    let (d2, wall_d2) = (fluid * fluid, wall * wall);
    let vel = view.velocity(i);
    let (ui, vi) = ghosts(i, d2, restitution, walls, view, lists, (vel[0], vel[1]));
    let mut out = [ui, vi, vel[2]];
    for &j in lists.within(i, fluid.max(wall)) {
        let j = j as usize;
        if view.kind[j] == RETIRED {
            continue;
        }
        let d = view.offset(i, j);
        let r2 = dot::<D>(&d, &d);
        let reach2 = if view.kind[j] == FLUID { d2 } else { wall_d2 };
        if r2 >= reach2 || r2 == 0.0 {
            continue;
        }
        let r = libm::sqrt(r2);
        let vj = view.velocity(j);
        let closing = [vel[0] - vj[0], vel[1] - vj[1], vel[2] - vj[2]];
        let approach = dot::<D>(&closing, &d) / r;
        if approach > 0.0 {
            // Equal masses: the impulse per unit mass is (1+e)/2 of the approach.
            let dv = 0.5 * (1.0 + restitution) * approach;
            out[0] -= dv * d[0] / r;
            out[1] -= dv * d[1] / r;
            if D == 3 {
                out[2] -= dv * d[2] / r;
            }
        }
    }
    out
}

/// The mirror ghosts' part: each ghost closer than `sqrt(d2)` that approaches with its
/// eq. (16) velocity takes `(1 + e)/2` of the approach speed off `velocity`, as a wall
/// particle does.
fn ghosts<const D: usize>(
    i: usize,
    d2: f64,
    restitution: f64,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
    velocity: (f64, f64),
) -> (f64, f64) {
    let View { x, y, u, v, .. } = *view;
    let (mut ui, mut vi) = velocity;
    let (xi, yi) = (x[i], y[i]);
    walls.for_each_ghost(i, libm::sqrt(d2), view, lists, |_, gx, gy, gu, gv| {
        let dx = gx - xi;
        let dy = gy - yi;
        let r2 = dx * dx + dy * dy;
        if r2 >= d2 || r2 == 0.0 {
            return;
        }
        let r = libm::sqrt(r2);
        let approach = ((u[i] - gu) * dx + (v[i] - gv) * dy) / r;
        if approach > 0.0 {
            let dv = 0.5 * (1.0 + restitution) * approach;
            ui -= dv * dx / r;
            vi -= dv * dy / r;
        }
    });
    (ui, vi)
}
