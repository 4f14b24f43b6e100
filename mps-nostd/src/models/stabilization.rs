//! Dynamic stabilisation (after Tsuruta, Khayyer & Gotoh 2013): pairs of particles
//! closer than a distance `d` are pushed apart to `d` along their line of centres,
//! half each between fluid particles (momentum is conserved), the whole way from a wall
//! or dummy particle. The displacement acts as a velocity over the step. It lets the
//! consistent gradient `(P_j - P_i)` run without the repulsion that `P_min` adds to
//! every pair.

use crate::real::Real;
use crate::neighbours::NeighbourLists;
use crate::particles::{dot, Vec3, View, FLUID, RETIRED};

/// The displacement of fluid particle `i` that restores the distance `d` to every
/// closer neighbour, from the positions as they are (every particle's displacement reads
/// the same positions).
#[inline]
pub fn displacement<const D: usize>(
    i: usize,
    d: Real,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Vec3 {
    let pts = view.points();
    let ri = pts.at(i);
    let mut s = [0.0; 3];
    for &j in lists.within(i, d) {
        let j = j as usize;
        let kj = view.kind[j];
        if kj == RETIRED {
            continue;
        }
        let o = pts.offset_from(&ri, j);
        let r2 = dot::<D>(&o, &o);
        if r2 >= d * d || r2 == 0.0 {
            continue;
        }
        let share = if kj == FLUID { 0.5 } else { 1.0 };
        let r = crate::real::sqrt(r2);
        let f = share * (d - r) / r;
        for (sk, ok) in s.iter_mut().zip(o).take(D) {
            *sk -= f * ok;
        }
    }
    s
}
