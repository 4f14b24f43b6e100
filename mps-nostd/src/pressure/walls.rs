//! The pressure of wall and dummy particles (Case01).
//!
//! As the paper has it ([`WallPressure::Solved`]), wall particles are PPE unknowns with
//! a source of their own and dummies carry no pressure. A wall particle's number
//! density then only moves when fluid crowds it, so under a thin flow or an impact it
//! reads the negative source of an expanded neighbourhood: clamped to 0, or flagged as
//! surface, it pulls the fluid towards the wall instead of holding it off.
//!
//! [`WallPressure::Extrapolated`] takes walls out of the unknowns and gives them the
//! wall condition of the projection itself. The correction `u = u* - dt/rho grad P`
//! stops the normal velocity relative to the wall exactly when
//! `dP/dn = rho/dt (u* - u_w) . n`; at rest `u* = g dt` and this is hydrostatics, in an
//! impact it is the pressure that stops the fluid. Along the wall only hydrostatics is
//! known. So for a fluid particle `i` with wall normal `n` (estimated from its wall and
//! dummy neighbours) each wall or dummy neighbour `w` at `d = r_w - r_i` carries
//! `P_w = P_i + rho/dt ((u*_i - u_w) . n)(d . n) + rho g . (d - (d . n) n)`
//! ([`WallSide::jump`]); the pair adds `c w (P_w - P_i)` to the right-hand side of row
//! `i` and nothing to the matrix (a Neumann wall; the matrix stays symmetric), and the
//! gradient of `i` reads the same `P_w`, never below 0 (as a mirror wall's own ghost,
//! eq. 16). After
//! the solve every wall and dummy particle gets, for the probes and wall loads, the
//! weighted mean of that value over its fluid neighbours (as Adami, Hu & Adams 2012 do
//! with the hydrostatic part): consistent with the fluid next to it, it cannot pull.

use crate::models::kernel::weight;
use crate::neighbours::NeighbourLists;
use crate::particles::{dot, Points, Vec3, View, DUMMY, FLUID, WALL};

/// Where the pressure of wall and dummy particles comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WallPressure {
    /// Wall particles are PPE unknowns with their own source (the paper).
    Solved,
    /// Walls are Neumann boundaries of the PPE and take the fluid's pressure,
    /// extrapolated hydrostatically (see the module notes).
    Extrapolated,
}

impl WallPressure {
    /// Whether wall particles are PPE unknowns.
    pub fn walls_are_unknowns(self) -> bool {
        self == WallPressure::Solved
    }
}

/// The Neumann wall of fluid particle `i`: the unit normal of the walls it sees, into
/// the fluid, and what the wall condition needs (`rho / dt`, gravity, the velocities
/// `u*` after the explicit step).
#[derive(Clone, Copy, Debug)]
pub struct WallSide {
    /// Unit normal into the fluid: the weighted mean direction from `i`'s wall and dummy
    /// neighbours to `i`.
    pub normal: [f64; 2],
    /// `rho / dt`.
    pub rho_dt: f64,
    /// `rho g`.
    pub rho_g: [f64; 2],
}

/// The unit normal of the walls at particle `i`, pointing away from them: the mean
/// direction from its wall and dummy neighbours within `re` to `i`, weighted by the
/// kernel `w(r)` of eq. (3) at that radius; `None` when it has none, or when they
/// surround it evenly.
pub fn wall_normal<const D: usize>(
    i: usize,
    re: f64,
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
            let r = libm::sqrt(r2);
            let w = weight(r, re) / r;
            for (nk, dk) in n.iter_mut().zip(d).take(D) {
                *nk -= w * dk;
            }
        }
    }
    let len = libm::sqrt(dot::<D>(&n, &n));
    (len > 1e-9).then(|| n.map(|c| c / len))
}

impl WallSide {
    /// The wall side of particle `i`: the [`wall_normal`] of its wall and dummy
    /// neighbours within `re` (`None` when it has none, or when they surround it
    /// evenly). Two-dimensional: [`crate::Params::validate`] refuses extrapolated walls
    /// in 3D.
    pub fn of<const D: usize>(
        i: usize,
        re: f64,
        rho_dt: f64,
        rho_g: [f64; 2],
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
    pub fn jump(&self, du: [f64; 2], dx: f64, dy: f64) -> f64 {
        let n = self.normal;
        let dn = dx * n[0] + dy * n[1];
        let un = du[0] * n[0] + du[1] * n[1];
        let (tx, ty) = (dx - dn * n[0], dy - dn * n[1]);
        self.rho_dt * un * dn + self.rho_g[0] * tx + self.rho_g[1] * ty
    }
}

/// The pressure of every wall and dummy particle: the weighted mean, over the fluid
/// particles `f` that list it within `re`, of `p_f + `[`WallSide::jump`] (0 with no
/// fluid in reach, and never below 0). `work = (num, den)` are work vectors of one slot
/// per particle; the sums run in fluid index and list order, so the result is the same bits
/// everywhere.
pub fn extrapolate<const D: usize>(
    re: f64,
    rho_dt: f64,
    rho_g: [f64; 2],
    view: &View<D>,
    lists: &NeighbourLists,
    p: &mut [f64],
    (num, den): (&mut [f64], &mut [f64]),
) {
    let View {
        x, y, u, v, kind, ..
    } = *view;
    let n = kind.len();
    num[..n].fill(0.0);
    den[..n].fill(0.0);
    let re2 = re * re;
    for f in 0..n {
        if kind[f] != FLUID {
            continue;
        }
        let Some(side) = WallSide::of(f, re, rho_dt, rho_g, &view.points(), lists) else {
            continue;
        };
        for &w in lists.within(f, re) {
            let w = w as usize;
            if kind[w] != WALL && kind[w] != DUMMY {
                continue;
            }
            let (dx, dy) = (x[w] - x[f], y[w] - y[f]);
            let r2 = dx * dx + dy * dy;
            if r2 >= re2 || r2 == 0.0 {
                continue;
            }
            let wt = weight(libm::sqrt(r2), re);
            let du = [u[f] - u[w], v[f] - v[w]];
            num[w] += wt * (p[f] + side.jump(du, dx, dy));
            den[w] += wt;
        }
    }
    for w in 0..n {
        if kind[w] == WALL || kind[w] == DUMMY {
            let pw = if den[w] > 0.0 { num[w] / den[w] } else { 0.0 };
            p[w] = if pw > 0.0 { pw } else { 0.0 };
        }
    }
}
