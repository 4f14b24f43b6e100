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
//!
//! A wall or dummy particle in contact acts either as a particle ([`WallContact::Pairs`],
//! the model as published) or as a piece of the wall's surface
//! ([`WallContact::Normal`]). Pair by pair, a particle sliding along a 3D wall within
//! the contact distance meets the wall particles beside it along oblique lines of
//! centres, and each takes off part of its velocity along the wall: a friction the
//! fluid does not have. Along the wall normal the contact stops the approach to the
//! wall and leaves the motion along it alone; but one normal cannot hold a particle at
//! a convex edge (a tank's rim, where the normal tilts out of both faces), so closer
//! than [`pair_reach`] the contact stays pair by pair.

use crate::real::Real;
use crate::boundary::mirror::Walls;
use crate::models::wall_side::wall_normal;
use crate::neighbours::NeighbourLists;
use crate::particles::{dot, offset, Vec3, View, FLUID, RETIRED};

/// The collision model's parameters.
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collision {
    /// Collision distance between fluid particles as a multiple of `l0` (textbook
    /// value 0.5).
    pub distance_ratio: Real,
    /// Collision distance of a fluid particle from a wall or dummy particle, a multiple
    /// of `l0`. In 2D the wall's pressure turns a spray particle back at 0.5; in 3D a
    /// spray particle aimed at a gap passes the wall below 0.85, the host's 3D default.
    pub wall_distance_ratio: Real,
    /// How contact with wall and dummy particles acts.
    pub wall_contact: WallContact,
    /// Coefficient of restitution (textbook value 0.2).
    pub restitution: Real,
}

/// How a fluid particle collides with wall and dummy particles (see the module notes).
///
/// `model.wall_contact` in a case file: `"pairs"` or `"normal"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize, serde::Serialize),
    serde(rename_all = "kebab-case")
)]
pub enum WallContact {
    /// Each wall or dummy particle within the wall distance that `i` approaches takes
    /// `(1 + e)/2` of the approach speed off `i` along their line of centres, as a fluid
    /// particle does (Koshizuka et al. 1998).
    Pairs,
    /// Pair by pair with the wall and dummy particles closer than [`pair_reach`]; when
    /// there are none, one contact along the wall normal `n` at `i` ([`wall_normal`]
    /// over the PPE's radius, which tilts it by less than 2 degrees over a flat wall
    /// lattice) if a wall or dummy particle lies within the wall distance: if `i`
    /// approaches the wall, relative to the nearest of them, `(1 + e)` of the approach
    /// speed along `n` is taken off (a rigid wall's bounce with restitution `e`), and
    /// the velocity along the wall is left alone.
    Normal,
}

/// The distance (a multiple of `l0`, at most `wall_distance_ratio`) within which
/// [`WallContact::Normal`] collides pair by pair: 0.05 beyond the radius of the gaps of
/// a wall lattice's face, `sqrt(D - 1) / 2` (0.5 in 2D, 0.71 in 3D), so that a particle
/// crossing a face, at a gap or at an edge the normal does not hold, meets a wall
/// particle there, while fluid sliding along a flat wall (0.8-1 l0 from its first row)
/// keeps clear of it.
pub fn pair_reach<const D: usize>(wall_distance_ratio: Real) -> Real {
    let gap = if D == 3 {
        crate::real::consts::FRAC_1_SQRT_2
    } else {
        0.5
    };
    (gap + 0.05).min(wall_distance_ratio)
}

/// The velocity of fluid particle `i` after its collisions: starting from
/// `(u_i, v_i)`, every ghost and then every real neighbour that approaches, closer than
/// `distances[0]` (fluid, ghosts) or `distances[1]` (wall and dummy particles; with
/// [`WallContact::Normal`] only those closer than `distances[2]`, [`pair_reach`]), takes
/// `(1 + e)/2` of the approach speed off `i` along the line of centres; with
/// [`WallContact::Normal`] and no such wall particle the wall's one contact follows,
/// its normal from the wall and dummy particles within `normal_radius`. The
/// neighbours' velocities are those before any collision of this step.
#[inline]
pub fn velocity_after<const D: usize>(
    i: usize,
    (distances, contact, normal_radius): ([Real; 3], WallContact, Real),
    restitution: Real,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Vec3 {
    let [fluid, wall, inner] = distances;
    let (d2, wall_d2, inner2) = (fluid * fluid, wall * wall, inner * inner);
    let vel = view.velocity(i);
    let pairs_with_walls = contact == WallContact::Pairs;
    let solid_reach2 = if pairs_with_walls { wall_d2 } else { inner2 };
    let reach = (d2, solid_reach2, fluid.max(wall));
    let mut out = ghosts(i, reach, restitution, walls, view, lists, vel);
    let mut nearest_wall: Option<(Real, usize)> = None;
    let mut paired_with_wall = false;
    for &j in lists.within(i, fluid.max(wall)) {
        let j = j as usize;
        let kj = view.kind[j];
        if kj == RETIRED {
            continue;
        }
        let d = view.offset(i, j);
        let r2 = dot::<D>(&d, &d);
        let reach2 = if kj == FLUID { d2 } else { wall_d2 };
        if r2 >= reach2 || r2 == 0.0 {
            continue;
        }
        if kj != FLUID && !pairs_with_walls && r2 >= inner2 {
            if nearest_wall.is_none_or(|(q, _)| r2 < q) {
                nearest_wall = Some((r2, j));
            }
            continue;
        }
        paired_with_wall |= kj != FLUID;
        bounce_off::<D>(&mut out, vel, view.velocity(j), (d, r2), restitution);
    }
    let Some((_, nearest)) = nearest_wall.filter(|_| !paired_with_wall) else {
        return out;
    };
    let Some(n) = wall_normal(i, normal_radius, &view.points(), lists) else {
        // Walls all around evenly: no normal, so the contact is pair by pair.
        for &j in lists.within(i, wall) {
            let j = j as usize;
            let d = view.offset(i, j);
            let r2 = dot::<D>(&d, &d);
            if view.kind[j] != FLUID && view.kind[j] != RETIRED && r2 < wall_d2 && r2 > 0.0 {
                bounce_off::<D>(&mut out, vel, view.velocity(j), (d, r2), restitution);
            }
        }
        return out;
    };
    let vj = view.velocity(nearest);
    let closing = [vel[0] - vj[0], vel[1] - vj[1], vel[2] - vj[2]];
    // n points out of the wall: approaching means moving against it.
    let approach = -dot::<D>(&closing, &n);
    if approach > 0.0 {
        let dv = (1.0 + restitution) * approach;
        out[0] += dv * n[0];
        out[1] += dv * n[1];
        if D == 3 {
            out[2] += dv * n[2];
        }
    }
    out
}

/// The pair collision of Koshizuka et al. (1998) on `out`: a particle moving at `vel`
/// that approaches one at offset `d` (`r2` away) moving at `vj` loses `(1 + e)/2` of
/// the approach speed along the line of centres (equal masses).
#[inline]
fn bounce_off<const D: usize>(
    out: &mut Vec3,
    vel: Vec3,
    vj: Vec3,
    (d, r2): (Vec3, Real),
    restitution: Real,
) {
    let r = crate::real::sqrt(r2);
    let closing = [vel[0] - vj[0], vel[1] - vj[1], vel[2] - vj[2]];
    let approach = dot::<D>(&closing, &d) / r;
    if approach > 0.0 {
        let dv = 0.5 * (1.0 + restitution) * approach;
        out[0] -= dv * d[0] / r;
        out[1] -= dv * d[1] / r;
        if D == 3 {
            out[2] -= dv * d[2] / r;
        }
    }
}

/// The mirror ghosts' part: each ghost of a fluid particle closer than `sqrt(d2)`, or
/// of a wall or dummy particle (across the depth) closer than `sqrt(solid2)`, that
/// approaches with its eq. (16) velocity takes `(1 + e)/2` of the approach speed off
/// `velocity`, pair by pair; in 3D the sources are those within `radius` (the larger
/// of the two distances), in 2D (fluid sources only) within `sqrt(d2)`.
fn ghosts<const D: usize>(
    i: usize,
    (d2, solid2, radius): (Real, Real, Real),
    restitution: Real,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
    velocity: Vec3,
) -> Vec3 {
    let mut out = velocity;
    let (xi, ui) = (view.points().at(i), view.velocity(i));
    let radius = if D == 3 { radius } else { crate::real::sqrt(d2) };
    walls.for_each_ghost(i, radius, view, lists, |j, g, gu| {
        let d = offset::<D>(&g, &xi);
        let r2 = dot::<D>(&d, &d);
        let reach2 = if view.kind[j] == FLUID { d2 } else { solid2 };
        if r2 >= reach2 || r2 == 0.0 {
            return;
        }
        let r = crate::real::sqrt(r2);
        let approach = dot::<D>(&offset::<D>(&ui, &gu), &d) / r;
        if approach > 0.0 {
            let dv = 0.5 * (1.0 + restitution) * approach;
            out[0] -= dv * d[0] / r;
            out[1] -= dv * d[1] / r;
            if D == 3 {
                out[2] -= dv * d[2] / r;
            }
        }
    });
    out
}
