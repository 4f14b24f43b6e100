//! Particle number density, eq. (5): `n_i = sum_{j != i} w(|r_j - r_i|)`.

use crate::index::Index;
use crate::real::Real;
use crate::boundary::mirror::Walls;
use crate::models::kernel::weight;
use crate::neighbours::NeighbourLists;
use crate::particles::flags::walls_of;
use crate::particles::{dot, offset, Points, View, FLUID, RETIRED, WALL};

/// Number density of particle `i` with kernel radius `re`, summed over its neighbour list
/// (every kind but retired particles counts: dummies exist to fill it near walls).
#[inline]
pub fn at<const D: usize>(i: usize, re: Real, pts: &Points<D>, lists: &NeighbourLists) -> Real {
    let mut n = 0.0;
    for &j in lists.within(i, re) {
        let j = j as usize;
        if pts.kind[j] == RETIRED {
            continue;
        }
        let d = pts.offset(i, j);
        n += weight(crate::real::sqrt(dot::<D>(&d, &d)), re);
    }
    n
}

/// The mirror ghosts' part of the number density of `i`, eq. (5) with the ghosts of
/// eq. (16) as neighbours, summed on its own (the caller adds it to [`at`]).
pub fn ghosts<const D: usize>(
    i: usize,
    re: Real,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Real {
    let xi = view.points().at(i);
    let mut n = 0.0;
    walls.for_each_ghost(i, re, view, lists, |_, g, _| {
        let d = offset::<D>(&g, &xi);
        n += weight(crate::real::sqrt(dot::<D>(&d, &d)), re);
    });
    n
}

/// `n*` of particle `i` as the step uses it: [`at`] for fluid and wall particles (0 for
/// the others, which need none), plus the [`ghosts`] of the walls a fluid particle sees.
#[inline]
pub fn of_particle<const D: usize>(
    i: usize,
    re: Real,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Real {
    let k = view.kind[i];
    if k != FLUID && k != WALL {
        return 0.0;
    }
    let n = at(i, re, &view.points(), lists);
    if walls_of(view.flags[i]) != 0 {
        n + ghosts(i, re, walls, view, lists)
    } else {
        n
    }
}

/// Number of neighbours of particle `i` strictly within `re` (the same set as [`at`]:
/// every kind but retired particles): the count of the free-surface count test,
/// [`crate::pressure::surface::keep_crowded_interior`].
#[inline]
pub fn count_within<const D: usize>(
    i: usize,
    re: Real,
    pts: &Points<D>,
    lists: &NeighbourLists,
) -> u32 {
    count_kinds_within(i, re, pts, lists, |kind| kind != RETIRED)
}

/// The number of fluid particles within `re` of particle `i` (itself not counted): the
/// spray test of [`crate::pressure::surface::flag_spray`].
pub fn fluid_count_within<const D: usize>(
    i: usize,
    re: Real,
    pts: &Points<D>,
    lists: &NeighbourLists,
) -> u32 {
    count_kinds_within(i, re, pts, lists, |kind| kind == FLUID)
}

/// The number of particles within `re` of particle `i` (itself not counted) whose kind
/// code passes `counted`.
fn count_kinds_within<const D: usize>(
    i: usize,
    re: Real,
    pts: &Points<D>,
    lists: &NeighbourLists,
    counted: impl Fn(Index) -> bool,
) -> u32 {
    let re2 = re * re;
    let mut count = 0;
    for &j in lists.within(i, re) {
        let j = j as usize;
        if !counted(pts.kind[j]) {
            continue;
        }
        let d = pts.offset(i, j);
        let r2 = dot::<D>(&d, &d);
        if r2 > 0.0 && r2 < re2 {
            count += 1;
        }
    }
    count
}

/// The rate of change of eq. (5) along the motion: `Dn_i/Dt = sum_j w'(r_ij) (r_ij .
/// u_ij) / r_ij = -sum_j re (r_ij . u_ij) / r_ij^3` (with `w = re/r - 1`,
/// `r_ij = r_j - r_i`, `u_ij = u_j - u_i`), over every neighbour but retired ones within
/// `re` (wall and dummy particles with their wall velocity): the exact time derivative of
/// the discrete number density, the operator of the higher-order source of Khayyer &
/// Gotoh (2009).
#[inline]
pub fn rate_at<const D: usize>(i: usize, re: Real, view: &View<D>, lists: &NeighbourLists) -> Real {
    let re2 = re * re;
    let mut s = 0.0;
    for &j in lists.within(i, re) {
        let j = j as usize;
        if view.kind[j] == RETIRED {
            continue;
        }
        let d = view.offset(i, j);
        let r2 = dot::<D>(&d, &d);
        if r2 >= re2 || r2 == 0.0 {
            continue;
        }
        let du = view.relative_velocity(i, j);
        s += re * dot::<D>(&du, &d) / (r2 * crate::real::sqrt(r2));
    }
    -s
}

/// The mirror ghosts' part of [`rate_at`], summed on its own.
pub fn rate_ghosts<const D: usize>(
    i: usize,
    re: Real,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Real {
    let (xi, ui) = (view.points().at(i), view.velocity(i));
    let re2 = re * re;
    let mut s = 0.0;
    walls.for_each_ghost(i, re, view, lists, |_, g, gu| {
        let (d, du) = (offset::<D>(&g, &xi), offset::<D>(&gu, &ui));
        let r2 = dot::<D>(&d, &d);
        if r2 < re2 && r2 > 0.0 {
            s += re * dot::<D>(&du, &d) / (r2 * crate::real::sqrt(r2));
        }
    });
    -s
}

/// [`rate_at`] plus the [`rate_ghosts`] of the walls particle `i` sees.
#[inline]
pub fn rate_of_particle<const D: usize>(
    i: usize,
    re: Real,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Real {
    let rate = rate_at(i, re, view, lists);
    if walls_of(view.flags[i]) != 0 {
        rate + rate_ghosts(i, re, walls, view, lists)
    } else {
        rate
    }
}

/// [`at`] of particle `i` plus the [`ghosts`] of the walls it sees, at radius `re` (any
/// kind; the density of eq. 5 at another radius than the step's `n*`).
#[inline]
pub fn with_ghosts<const D: usize>(
    i: usize,
    re: Real,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Real {
    let n = at(i, re, &view.points(), lists);
    if walls_of(view.flags[i]) != 0 {
        n + ghosts(i, re, walls, view, lists)
    } else {
        n
    }
}
