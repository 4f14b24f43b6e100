//! Sub-particle-scale (SPS) turbulence: the Smagorinsky eddy viscosity of Gotoh,
//! Shibahara & Sakai (2001) for MPS, added to the viscosity of eq. (2).
//!
//! ```text
//! nu_t,i = (C_s l0)^2 |S_i|,    |S| = sqrt(2 S:S),    S = (grad u + grad u^T) / 2
//! ```
//!
//! with the velocity gradient of the gradient model, eq. (4), applied to each velocity
//! component at the small radius, `grad u_i = d/n0 sum_j (u_j - u_i) (x) r_ij / r^2
//! w(r)`, over the neighbours the viscous Laplacian takes (with no-slip walls their wall
//! velocity, so the fluid next to a wall shears against it). The step's viscous term
//! becomes `(nu + nu_t,i) lap u_i`: the divergence of the SPS stress `2 nu_t S` for an
//! eddy viscosity that varies slowly, the form Gotoh et al. use (the term `2 grad nu_t .
//! S` is left out, and with `nu_t` of the particle, not of the pair, the viscous
//! exchange between two particles is no longer exactly equal and opposite). Next to a
//! no-slip wall the eddy viscosity of a layer sliding at `u` is about `C_s^2 l0 u`, so
//! the wall shear stress is about `rho C_s^2 u^2` at every spacing: a bed friction.

use crate::real::Real;
use crate::models::kernel::{weight, KernelConstants};
use crate::models::laplacian::{self, WallCondition};
use crate::neighbours::NeighbourLists;
use crate::particles::{dot, View};

/// `|S| = sqrt(2 S:S)` at particle `i` from the velocity gradient of eq. (4) over the
/// neighbours within `k.re` (with `FreeSlip` fluid ones only).
#[inline]
pub fn strain_rate_at<const D: usize>(
    i: usize,
    k: &KernelConstants,
    wall: WallCondition,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Real {
    let re2 = k.re * k.re;
    // g[a][b] = d u_a / d x_b, before the factor d / n0.
    let mut g = [[0.0; 3]; 3];
    for &j in lists.within(i, k.re) {
        let j = j as usize;
        let d = view.offset(i, j);
        let r2 = dot::<D>(&d, &d);
        if !laplacian::takes(wall, view.kind[j]) || r2 >= re2 || r2 == 0.0 {
            continue;
        }
        let f = weight(crate::real::sqrt(r2), k.re) / r2;
        let du = view.relative_velocity(i, j);
        for (ga, dua) in g.iter_mut().zip(du).take(D) {
            for (gab, db) in ga.iter_mut().zip(d).take(D) {
                *gab += f * dua * db;
            }
        }
    }
    let c = k.gradient_coefficient();
    let mut ss = 0.0;
    for (a, ga) in g.iter().enumerate().take(D) {
        for (b, gab) in ga.iter().enumerate().take(D) {
            let s = 0.5 * c * (gab + g[b][a]);
            ss += s * s;
        }
    }
    crate::real::sqrt(2.0 * ss)
}

/// The eddy viscosity `(C_s l0)^2 |S|` (m^2/s) of Smagorinsky constant `cs` at spacing
/// `l0` for the strain rate `strain` (1/s).
#[inline]
pub fn eddy_viscosity(cs: Real, l0: Real, strain: Real) -> Real {
    let delta = cs * l0;
    delta * delta * strain
}
