//! Laplacian model, eq. (9), applied to velocity: the viscous term of eq. (2).
//!
//! `<lap u>_i = 2d / (lambda n0) * sum_{j != i} (u_j - u_i) w(|r_j - r_i|)`, with `n0`
//! in place of `n_i` (Koshizuka & Oka 1996) and the small radius; the mirror ghosts of
//! eq. (16) add their own sum with the ghost velocity.

use crate::index::Index;

use crate::boundary::mirror::Walls;
use crate::models::kernel::{weight, KernelConstants};
use crate::neighbours::NeighbourLists;
use crate::particles::flags::walls_of;
use crate::particles::{dot, offset, Vec3, View, FLUID, RETIRED};

/// How walls act on the viscous term (the paper's Case01 treatment; with mirror walls
/// it also picks the ghost velocity, see [`crate::boundary::mirror::PlaneState`]).
///
/// `model.wall` in a case file: `"no-slip"` or `"free-slip"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize, serde::Serialize),
    serde(rename_all = "kebab-case")
)]
pub enum WallCondition {
    /// Wall and dummy particles keep their (wall) velocity and enter the viscous Laplacian:
    /// the fluid sticks to the wall.
    NoSlip,
    /// Wall and dummy particles are left out of the viscous Laplacian, so the velocity
    /// gradient towards the wall is zero (free slip); the normal velocity is still stopped
    /// by the wall pressure.
    FreeSlip,
}

/// Whether the viscous terms take a neighbour of kind `kind`: any but a retired one,
/// and with `FreeSlip` fluid ones only.
#[inline(always)]
pub fn takes(wall: WallCondition, kind: Index) -> bool {
    kind != RETIRED && (wall == WallCondition::NoSlip || kind == FLUID)
}

/// Viscous Laplacian of the velocity at particle `i` over its real neighbours; with
/// `WallCondition::FreeSlip` wall and dummy neighbours are skipped.
#[inline]
pub fn velocity_at<const D: usize>(
    i: usize,
    k: &KernelConstants,
    wall: WallCondition,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Vec3 {
    let mut l = [0.0; 3];
    for &j in lists.within(i, k.re) {
        let j = j as usize;
        if !takes(wall, view.kind[j]) {
            continue;
        }
        let d = view.offset(i, j);
        let w = weight(crate::real::sqrt(dot::<D>(&d, &d)), k.re);
        let du = view.relative_velocity(i, j);
        l[0] += du[0] * w;
        l[1] += du[1] * w;
        if D == 3 {
            l[2] += du[2] * w;
        }
    }
    let c = k.laplacian_coefficient();
    [c * l[0], c * l[1], c * l[2]]
}

/// The mirror ghosts' part of the viscous Laplacian at `i`, with the ghost velocities of
/// eq. (16), summed on its own: the ghosts of the sources the viscous terms take
/// ([`takes`]).
pub fn ghosts<const D: usize>(
    i: usize,
    k: &KernelConstants,
    wall: WallCondition,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Vec3 {
    let (xi, ui) = (view.points().at(i), view.velocity(i));
    let mut l = [0.0; 3];
    walls.for_each_ghost(i, k.re, view, lists, |j, g, gu| {
        if !takes(wall, view.kind[j]) {
            return;
        }
        let d = offset::<D>(&g, &xi);
        let wt = weight(crate::real::sqrt(dot::<D>(&d, &d)), k.re);
        l[0] += (gu[0] - ui[0]) * wt;
        l[1] += (gu[1] - ui[1]) * wt;
        if D == 3 {
            l[2] += (gu[2] - ui[2]) * wt;
        }
    });
    let c = k.laplacian_coefficient();
    [c * l[0], c * l[1], c * l[2]]
}

/// The viscous Laplacian as the step uses it: [`velocity_at`] plus the [`ghosts`] of
/// the walls particle `i` sees.
#[inline]
pub fn viscous_at<const D: usize>(
    i: usize,
    k: &KernelConstants,
    wall: WallCondition,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Vec3 {
    let lap = velocity_at(i, k, wall, view, lists);
    if walls_of(view.flags[i]) == 0 {
        return lap;
    }
    let g = ghosts(i, k, wall, walls, view, lists);
    let z = if D == 3 { lap[2] + g[2] } else { lap[2] };
    [lap[0] + g[0], lap[1] + g[1], z]
}
