//! Space potential particles (Tsuruta, Khayyer & Gotoh 2015): the free surface without
//! a flag.
//!
//! Eq. (17) gives `P = 0` to every particle with `n*_i < beta n0`, a switch that flips
//! inside the water wherever the arrangement dips by a few per cent (next to walls, in a
//! stretched surge) and leaves a `P = 0` hole there. Instead, every fluid and wall
//! particle is a PPE unknown, and a particle whose number density at the PPE's radius
//! falls short of `n0` sees one virtual neighbour at `P = 0`: placed opposite the mean
//! direction of its real neighbours, at the distance `r_s` whose weight
//! `w(r_s) = re / r_s - 1` is the missing `n0 - n_i`. On a flat surface (about a third
//! of `n0` missing at 4 l0) it stands a fraction of `l0` above the particle, where the
//! water ends; inside the water, a dip of a few per cent puts it near the kernel's edge
//! with a small weight, a small pull towards `P = 0` instead of a hole.

use crate::boundary::mirror::Walls;
use crate::models::kernel::{weight, KernelConstants};
use crate::neighbours::NeighbourLists;
use crate::particles::{dot, offset, Vec3, View, RETIRED};

/// The space potential particle of a particle: its kernel weight `w_s = n0 - n_i` and
/// its offset `r_s - r_i`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpacePotential {
    /// `w(r_s) = n0 - n_i` (> 0).
    pub weight: f64,
    /// `r_s - r_i`.
    pub offset: Vec3,
}

/// The space potential particle of particle `i` at the radius of `k`: `None` when its
/// number density there (every kind but retired particles, and the mirror ghosts it
/// sees) reaches `n0`, or when its neighbours surround it exactly evenly.
pub fn of<const D: usize>(
    i: usize,
    k: &KernelConstants,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Option<SpacePotential> {
    let pts = view.points();
    let ri = pts.at(i);
    let re2 = k.re * k.re;
    let (mut n, mut g) = (0.0, [0.0; 3]);
    let mut add = |d: Vec3| {
        let r2 = dot::<D>(&d, &d);
        if r2 < re2 && r2 > 0.0 {
            let w = weight(libm::sqrt(r2), k.re);
            n += w;
            for (gk, dk) in g.iter_mut().zip(d).take(D) {
                *gk += w * dk;
            }
        }
    };
    for &j in lists.within(i, k.re) {
        let j = j as usize;
        if pts.kind[j] != RETIRED {
            add(pts.offset_from(&ri, j));
        }
    }
    walls.for_each_ghost(i, k.re, view, lists, |_, gpos, _| add(offset::<D>(&gpos, &ri)));
    let missing = k.n0 - n;
    if missing <= 0.0 {
        return None;
    }
    let len = libm::sqrt(dot::<D>(&g, &g));
    if len <= 0.0 {
        return None;
    }
    let r = k.re / (missing + 1.0);
    Some(SpacePotential {
        weight: missing,
        offset: g.map(|c| -r * c / len),
    })
}
