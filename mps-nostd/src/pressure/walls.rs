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
//! ([`crate::models::wall_side::WallSide::jump`]); the pair adds `c w (P_w - P_i)` to the right-hand side of row
//! `i` and nothing to the matrix (a Neumann wall; the matrix stays symmetric), and the
//! gradient of `i` reads the same `P_w`, never below 0 (as a mirror wall's own ghost,
//! eq. 16). After
//! the solve every wall and dummy particle gets, for the probes and wall loads, the
//! weighted mean of that value over its fluid neighbours (as Adami, Hu & Adams 2012 do
//! with the hydrostatic part): consistent with the fluid next to it, it cannot pull.

use crate::real::Real;
use crate::models::kernel::weight;
use crate::models::wall_side::WallSide;
use crate::neighbours::NeighbourLists;
use crate::particles::{View, DUMMY, FLUID, WALL};

/// Where the pressure of wall and dummy particles comes from.
///
/// `model.wall_pressure` in a case file: `"solved"` or `"extrapolated"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize, serde::Serialize),
    serde(rename_all = "kebab-case")
)]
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

    /// Whether walls take their pressure from the fluid: Neumann walls in the PPE, the
    /// wall condition in the gradient ([`crate::models::wall_side::WallSide`]), and
    /// after the solve the extrapolated value the probes read ([`extrapolate`]).
    pub fn from_fluid(self) -> bool {
        self == WallPressure::Extrapolated
    }
}

/// The pressure of every wall and dummy particle: the weighted mean, over the fluid
/// particles `f` that list it within `re`, of `p_f + `[`WallSide::jump`] (0 with no
/// fluid in reach, and never below 0). `work = (num, den)` are work vectors of one slot
/// per particle; the sums run in fluid index and list order, so the result is the same bits
/// everywhere.
pub fn extrapolate<const D: usize>(
    re: Real,
    rho_dt: Real,
    rho_g: [Real; 2],
    view: &View<D>,
    lists: &NeighbourLists,
    p: &mut [Real],
    (num, den): (&mut [Real], &mut [Real]),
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
            let wt = weight(crate::real::sqrt(r2), re);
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
