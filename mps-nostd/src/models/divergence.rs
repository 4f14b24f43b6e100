//! Divergence model of a velocity field (Koshizuka & Oka 1996), the companion of the
//! gradient model eq. (4):
//! `<div u>_i = d/n0 * sum_{j != i} (u_j - u_i) . r_ij / |r_ij|^2 * w(|r_ij|)`,
//! over every neighbour but retired ones (wall and dummy particles carry the wall
//! velocity) and, separately, the mirror ghosts of eq. (16) with their velocity.

use crate::real::Real;
use crate::boundary::mirror::Walls;
use crate::models::kernel::{weight, KernelConstants};
use crate::neighbours::NeighbourLists;
use crate::particles::{dot, offset, Vec3, View, FLUID, RETIRED};

/// Divergence of `(view.u, view.v)` at particle `i` over its real neighbours (the
/// lattice tests' entry; the solver calls [`at_with`]).
#[cfg(feature = "internals")]
#[inline]
pub fn at<const D: usize>(
    i: usize,
    k: &KernelConstants,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Real {
    at_with(i, k, (None, false), view, lists)
}

/// [`at`], with the relative velocity of every pair of a fluid and a solid particle
/// taken along `normal` (the wall normal at `i`) when it is given: a wall's motion along
/// its own face, and the fluid's along it, move no volume. With `push_only`, such a pair
/// whose solid moves away from the fluid along the pair (`u_s . (r_s - r_f) > 0`) enters
/// with the solid at rest: a moving wall pushes the water and never pulls it (the gate
/// lifting from the water beneath its edge opens a gap there, it does not stretch it).
#[inline]
pub fn at_with<const D: usize>(
    i: usize,
    k: &KernelConstants,
    (normal, push_only): (Option<Vec3>, bool),
    view: &View<D>,
    lists: &NeighbourLists,
) -> Real {
    let fluid_i = view.kind[i] == FLUID;
    let re2 = k.re * k.re;
    let mut s = 0.0;
    for &j in lists.within(i, k.re) {
        let j = j as usize;
        if view.kind[j] == RETIRED {
            continue;
        }
        let mixed = (view.kind[j] == FLUID) != fluid_i;
        let mut du = view.relative_velocity(i, j);
        if push_only && mixed {
            du = without_pull(i, j, fluid_i, view).unwrap_or(du);
        }
        if let Some(n) = normal {
            if mixed {
                let a = dot::<D>(&du, &n);
                du = [a * n[0], a * n[1], a * n[2]];
            }
        }
        if du == [0.0; 3] {
            // A term of +-0 (two walls at rest): the sum, never -0, keeps its bits.
            continue;
        }
        let d = view.offset(i, j);
        let r2 = dot::<D>(&d, &d);
        if r2 >= re2 || r2 == 0.0 {
            continue;
        }
        let w = weight(crate::real::sqrt(r2), k.re);
        s += dot::<D>(&du, &d) * w / r2;
    }
    k.gradient_coefficient() * s
}

/// The relative velocity `u_j - u_i` of a fluid-solid pair with the solid at rest, when
/// the solid moves away from the fluid along the pair; `None` otherwise (a solid at rest,
/// or one moving toward the fluid or across the pair).
#[inline]
fn without_pull<const D: usize>(i: usize, j: usize, fluid_i: bool, view: &View<D>) -> Option<Vec3> {
    let (fluid, solid) = if fluid_i { (i, j) } else { (j, i) };
    let us = view.velocity(solid);
    if us == [0.0; 3] {
        return None;
    }
    let away = view.offset(fluid, solid);
    if dot::<D>(&us, &away) <= 0.0 {
        return None;
    }
    let uf = view.velocity(fluid);
    Some(if fluid_i {
        [-uf[0], -uf[1], -uf[2]]
    } else {
        uf
    })
}

/// The mirror ghosts' part of the divergence at `i`, summed on its own.
pub fn ghosts<const D: usize>(
    i: usize,
    k: &KernelConstants,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Real {
    let (xi, ui) = (view.points().at(i), view.velocity(i));
    let re2 = k.re * k.re;
    let mut s = 0.0;
    walls.for_each_ghost(i, k.re, view, lists, |_, g, gu| {
        let (d, du) = (offset::<D>(&g, &xi), offset::<D>(&gu, &ui));
        let r2 = dot::<D>(&d, &d);
        if r2 < re2 && r2 > 0.0 {
            let wt = weight(crate::real::sqrt(r2), k.re);
            s += dot::<D>(&du, &d) * wt / r2;
        }
    });
    k.gradient_coefficient() * s
}
