//! The side of the walls a fluid particle sees: their unit normal, the kernel-weighted
//! mean direction from its wall and dummy neighbours (used by the collision model's
//! wall contact, the wall-normal divergence and the extrapolated walls), and the
//! pressure jump of the wall condition to a wall neighbour
//! ([`crate::pressure::walls`] has the condition and where it enters the PPE).

use crate::real::Real;
use crate::models::kernel::weight;
use crate::neighbours::NeighbourLists;
use crate::particles::{dot, Points, Vec3, DUMMY, WALL};

/// The Neumann wall of fluid particle `i`: the unit normal of the walls it sees, into
/// the fluid, and what the wall condition needs (`rho / dt`, gravity, the velocities
/// `u*` after the explicit step).
#[derive(Clone, Copy, Debug)]
pub struct WallSide {
    /// Unit normal into the fluid: the weighted mean direction from `i`'s wall and dummy
    /// neighbours to `i`.
    pub normal: [Real; 2],
    /// `rho / dt`.
    pub rho_dt: Real,
    /// `rho g`.
    pub rho_g: [Real; 2],
}

/// The unit normal of the walls at particle `i`, pointing away from them: the mean
/// direction from its wall and dummy neighbours within `re` to `i`, weighted by the
/// kernel `w(r)` of eq. (3) at that radius; `None` when it has none, or when they
/// surround it evenly.
pub fn wall_normal<const D: usize>(
    i: usize,
    re: Real,
    pts: &Points<D>,
    lists: &NeighbourLists,
) -> Option<Vec3> {
    let re2 = re * re;
    let mut n = [0.0; 3];
    for &j in lists.within(i, re) {
        let j = j as usize;
        if pts.kind[j] != WALL && pts.kind[j] != DUMMY {
            continue;
        }
        let d = pts.offset(i, j);
        let r2 = dot::<D>(&d, &d);
        if r2 < re2 && r2 > 0.0 {
            let r = crate::real::sqrt(r2);
            let w = weight(r, re) / r;
            for (nk, dk) in n.iter_mut().zip(d).take(D) {
                *nk -= w * dk;
            }
        }
    }
    let len = crate::real::sqrt(dot::<D>(&n, &n));
    (len > 1e-9).then(|| n.map(|c| c / len))
}

impl WallSide {
    /// The wall side of particle `i`: the [`wall_normal`] of its wall and dummy
    /// neighbours within `re` (`None` when it has none, or when they surround it
    /// evenly). Two-dimensional: [`crate::Params::validate`] refuses extrapolated walls
    /// in 3D.
    pub fn of<const D: usize>(
        i: usize,
        re: Real,
        rho_dt: Real,
        rho_g: [Real; 2],
        pts: &Points<D>,
        lists: &NeighbourLists,
    ) -> Option<Self> {
        wall_normal(i, re, pts, lists).map(|n| WallSide {
            normal: [n[0], n[1]],
            rho_dt,
            rho_g,
        })
    }

    /// `P_w - P_i` for a wall neighbour at offset `d = r_w - r_i` moving `du = u*_i - u_w`
    /// relative to `i`: `rho/dt (du . n)(d . n) + rho g . (d - (d . n) n)`. The normal
    /// part is the projection's condition (it stops the approach to the wall), the
    /// tangential part hydrostatics; at rest (`du = g dt`) it is `rho g . d`.
    #[inline]
    pub fn jump(&self, du: [Real; 2], dx: Real, dy: Real) -> Real {
        let n = self.normal;
        let dn = dx * n[0] + dy * n[1];
        let un = du[0] * n[0] + du[1] * n[1];
        let (tx, ty) = (dx - dn * n[0], dy - dn * n[1]);
        self.rho_dt * un * dn + self.rho_g[0] * tx + self.rho_g[1] * ty
    }
}
