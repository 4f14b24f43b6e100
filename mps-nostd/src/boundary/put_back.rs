//! Putting back the fluid particles that crossed a mirror wall of eq. (16)
//! ([`super::mirror`]): by less than half a spacing, within the wall's extent.

use crate::index::Index;

use crate::real::Real;
use super::mirror::Walls;
use crate::particles::{dot, FLUID};

/// Puts back every fluid particle that has crossed a wall within the wall's extent by
/// less than `depth`: its position is reflected to the fluid side (at least `1e-6
/// depth` from the wall) and its normal velocity relative to the wall reversed.
/// `pos` and `vel` are the x, y and z components (z empty in 2D). Returns the number of
/// particles put back and the largest displacement.
pub fn keep_inside<const D: usize>(
    w: &Walls,
    depth: Real,
    pos: [&mut [Real]; 3],
    vel: [&mut [Real]; 3],
    kind: &[Index],
) -> (usize, Real) {
    if !w.any() {
        return (0, 0.0);
    }
    let ([x, y, z], [u, v, wz]) = (pos, vel);
    let mut count = 0;
    let mut largest: Real = 0.0;
    for i in 0..kind.len() {
        if kind[i] != FLUID {
            continue;
        }
        for k in 0..w.count {
            let p = &w.planes[k];
            let at = [x[i], y[i], if D == 3 { z[i] } else { 0.0 }];
            let d = p.distance::<D>(&at);
            if d > 0.0 || d <= -depth || !p.within(&at) {
                continue;
            }
            let target = if -d > 1e-6 * depth { -d } else { 1e-6 * depth };
            let shift = target - d;
            x[i] += shift * p.n[0];
            y[i] += shift * p.n[1];
            if D == 3 {
                z[i] += shift * p.n[2];
            }
            let ui = [u[i], v[i], if D == 3 { wz[i] } else { 0.0 }];
            let (un, sn) = (dot::<D>(&ui, &p.n), dot::<D>(&p.velocity, &p.n));
            if un < sn {
                let dk = 2.0 * (sn - un);
                u[i] += dk * p.n[0];
                v[i] += dk * p.n[1];
                if D == 3 {
                    wz[i] += dk * p.n[2];
                }
            }
            if shift > largest {
                largest = shift;
            }
            count += 1;
        }
    }
    (count, largest)
}
