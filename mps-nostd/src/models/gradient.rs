//! Gradient model, eq. (4):
//! `<grad P>_i = d/n0 * sum_{j != i} (P_j - P_i) / |r_ij|^2 * r_ij * w(|r_ij|)`,
//! or with `P_min,i` in place of `P_i` (Koshizuka & Oka 1996), over the neighbours that
//! carry pressure (fluid and wall particles) and the mirror ghosts of eq. (16), which
//! carry `P_dum = P_j + rho g h`. When wall and dummy particles are Neumann walls of the
//! PPE ([`crate::pressure::walls::WallPressure::Extrapolated`]) each enters the gradient
//! of fluid particle `i` with the pressure the PPE's row `i` gave it,
//! `P_i + rho/dt (u*_i - u_w) . (r_w - r_i)` ([`crate::pressure::walls::WallSide::jump`]).
//!
//! With the gradient correction of Khayyer & Gotoh (2011) the factor `d/n0` becomes the
//! corrective matrix `C_i = [(1/n0) sum_j w_ij r_ij (x) r_ij / r_ij^2]^{-1}` over the same
//! neighbours: on a perfect lattice `C_i = d I` (the model is unchanged), and for any
//! arrangement the plain form is exact for linear fields. It is applied to particles off
//! the free surface whose matrix is well conditioned; the others keep `d/n0`.

use crate::boundary::mirror::Walls;
use crate::models::kernel::{weight, KernelConstants};
use crate::neighbours::NeighbourLists;
use crate::particles::flags::SURFACE;
use crate::particles::{View, DUMMY, FLUID, WALL};
use crate::pressure::walls::WallSide;

/// Which form of the gradient model, eq. (4), the pressure correction uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GradientVariant {
    /// Eq. (4) as printed: `(P_j - P_i)`.
    Plain,
    /// Koshizuka & Oka (1996): `(P_j - P_min,i)` with `P_min,i` the smallest pressure among
    /// `i` and its neighbours. Every pair term is then repulsive, which keeps the particle
    /// arrangement from clustering; this is the default.
    KoshizukaOka,
}

/// The gradient model as the correction uses it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GradientModel {
    /// `P_i` or `P_min,i`.
    pub variant: GradientVariant,
    /// The corrective matrix of Khayyer & Gotoh (2011) (see the module notes).
    pub corrected: bool,
    /// `Some((rho / dt, rho g))` when wall and dummy particles are Neumann walls: they
    /// carry the pressure of the PPE's wall condition (see the module notes); `None`:
    /// wall particles carry their solved pressure, dummies none.
    pub reflect_solids: Option<(f64, [f64; 2])>,
}

impl GradientModel {
    /// Eq. (4) of `variant`, uncorrected, over fluid and wall particles.
    pub const fn of(variant: GradientVariant) -> Self {
        GradientModel {
            variant,
            corrected: false,
            reflect_solids: None,
        }
    }

    #[inline]
    fn carries(&self, kind: u32) -> bool {
        kind == FLUID || kind == WALL || (self.reflect_solids.is_some() && kind == DUMMY)
    }

    /// The pressure neighbour `j` at offset `(dx, dy)` from `i` enters with: its own,
    /// or for a Neumann wall `p_i + `[`WallSide::jump`] on `i`'s wall `side`.
    #[inline]
    fn pressure_of(
        &self,
        view: &View,
        side: Option<&WallSide>,
        i: usize,
        j: usize,
        (dx, dy): (f64, f64),
    ) -> f64 {
        match side {
            Some(side) if view.kind[j] != FLUID => {
                let du = [view.u[i] - view.u[j], view.v[i] - view.v[j]];
                let pw = view.p[i] + side.jump(du, dx, dy);
                // A wall never pulls: above the water line the jump would be negative.
                if pw > 0.0 {
                    pw
                } else {
                    0.0
                }
            }
            _ => view.p[j],
        }
    }
}

/// The smallest `det / (trace/2)^2` of the moment matrix for which the correction is
/// applied: 1 on an isotropic neighbourhood, 0 when all neighbours lie on one line.
const WELL_CONDITIONED: f64 = 0.25;

/// Gradient of the scalar `view.p` at particle `i`, eq. (4), over the real neighbours
/// with pressure and then the mirror ghosts `i` sees (into the same sums), with
/// `P_min,i` over both for the Koshizuka-Oka variant.
#[inline]
pub fn at(
    i: usize,
    k: &KernelConstants,
    model: GradientModel,
    walls: &Walls,
    view: &View,
    lists: &NeighbourLists,
) -> [f64; 2] {
    let side = model
        .reflect_solids
        .and_then(|(rho_dt, rho_g)| WallSide::of(i, k.re, rho_dt, rho_g, &view.points(), lists));
    let side = side.as_ref();
    let base = match model.variant {
        GradientVariant::Plain => view.p[i],
        GradientVariant::KoshizukaOka => {
            let pmin = neighbour_min(i, k, model, side, view, lists);
            ghost_min(i, k, walls, view, lists, pmin)
        }
    };
    let moments = model.corrected && view.flags[i] & SURFACE == 0;
    let real = sums(i, k, model, side, view, lists, (base, moments));
    let Sums { g: [gx, gy], m } = ghost_sums(i, k, walls, view, lists, real, (base, moments));
    if moments {
        if let Some(c) = corrective_matrix(m, k) {
            return [
                (c[0] * gx + c[1] * gy) / k.n0,
                (c[1] * gx + c[2] * gy) / k.n0,
            ];
        }
    }
    let c = k.gradient_coefficient();
    [c * gx, c * gy]
}

/// `P_min,i` of Koshizuka & Oka: the least of `p[i]` and the pressures of the
/// neighbours with pressure within `k.re` (Neumann walls with the pressure of `i`'s wall
/// `side`).
#[inline]
pub fn neighbour_min(
    i: usize,
    k: &KernelConstants,
    model: GradientModel,
    side: Option<&WallSide>,
    view: &View,
    lists: &NeighbourLists,
) -> f64 {
    let View { x, y, p, kind, .. } = *view;
    let (xi, yi) = (x[i], y[i]);
    let re2 = k.re * k.re;
    let mut pmin = p[i];
    for &j in lists.within(i, k.re) {
        let j = j as usize;
        if !model.carries(kind[j]) {
            continue;
        }
        let dx = x[j] - xi;
        let dy = y[j] - yi;
        let pj = model.pressure_of(view, side, i, j, (dx, dy));
        if dx * dx + dy * dy < re2 && pj < pmin {
            pmin = pj;
        }
    }
    pmin
}

/// The sums of eq. (4) before the factor `d / n0`, `g = sum (P_j - base) / r^2 * r_ij *
/// w`, and (when asked) those of the corrective matrix, `m = sum w r_ij (x) r_ij / r^2`
/// as `[xx, xy, yy]`: one pass over the same neighbours, each sum in neighbour order.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    g: [f64; 2],
    m: [f64; 3],
}

impl Sums {
    /// Adds the neighbour at `(dx, dy)`, `r2` away, whose pressure exceeds the base by
    /// `dp`; its moments too when `moments`.
    #[inline]
    fn add(&mut self, (dx, dy, r2): (f64, f64, f64), re: f64, dp: f64, moments: bool) {
        let w = weight(libm::sqrt(r2), re);
        let f = dp * w / r2;
        self.g[0] += f * dx;
        self.g[1] += f * dy;
        if moments {
            let wm = w / r2;
            self.m[0] += wm * dx * dx;
            self.m[1] += wm * dx * dy;
            self.m[2] += wm * dy * dy;
        }
    }
}

/// [`Sums`] over the real neighbours with pressure, about `base`, with the moments when
/// `moments`.
#[inline]
fn sums(
    i: usize,
    k: &KernelConstants,
    model: GradientModel,
    side: Option<&WallSide>,
    view: &View,
    lists: &NeighbourLists,
    (base, moments): (f64, bool),
) -> Sums {
    let View { x, y, kind, .. } = *view;
    let (xi, yi) = (x[i], y[i]);
    let re2 = k.re * k.re;
    let mut s = Sums::default();
    for &j in lists.within(i, k.re) {
        let j = j as usize;
        if !model.carries(kind[j]) {
            continue;
        }
        let dx = x[j] - xi;
        let dy = y[j] - yi;
        let r2 = dx * dx + dy * dy;
        if r2 >= re2 || r2 == 0.0 {
            continue;
        }
        let pj = model.pressure_of(view, side, i, j, (dx, dy));
        s.add((dx, dy, r2), k.re, pj - base, moments);
    }
    s
}

/// The mirror part of `P_min,i`: the least of `pmin` and the ghost pressures
/// `P_j + rho g h` within `k.re`.
fn ghost_min(
    i: usize,
    k: &KernelConstants,
    walls: &Walls,
    view: &View,
    lists: &NeighbourLists,
    mut pmin: f64,
) -> f64 {
    let View { x, y, p, .. } = *view;
    let (xi, yi) = (x[i], y[i]);
    let re2 = k.re * k.re;
    walls.for_each_ghost(i, k.re, view, lists, |j, gx, gy, _, _| {
        let dx = gx - xi;
        let dy = gy - yi;
        let pg = p[j] + walls.hydrostatic(gx - x[j], gy - y[j]);
        if dx * dx + dy * dy < re2 && pg < pmin {
            pmin = pg;
        }
    });
    pmin
}

/// The mirror part of the [`Sums`], added to the real neighbours' `s`: the ghosts with
/// `P_dum = P_j + rho g h`.
fn ghost_sums(
    i: usize,
    k: &KernelConstants,
    walls: &Walls,
    view: &View,
    lists: &NeighbourLists,
    mut s: Sums,
    (base, moments): (f64, bool),
) -> Sums {
    let View { x, y, p, .. } = *view;
    let (xi, yi) = (x[i], y[i]);
    let re2 = k.re * k.re;
    walls.for_each_ghost(i, k.re, view, lists, |j, hx, hy, _, _| {
        let (dx, dy) = (hx - xi, hy - yi);
        let r2 = dx * dx + dy * dy;
        if r2 >= re2 || r2 == 0.0 {
            return;
        }
        let dp = p[j] + walls.hydrostatic(hx - x[j], hy - y[j]) - base;
        s.add((dx, dy, r2), k.re, dp, moments);
    });
    s
}

/// `C_i = [(1/n0) m]^{-1}` as `[cxx, cxy, cyy]` from the moment sums `m` of [`Sums`]
/// (the real neighbours with pressure and the ghosts); `None` when the moment matrix is
/// not well conditioned ([`WELL_CONDITIONED`]).
fn corrective_matrix(m: [f64; 3], k: &KernelConstants) -> Option<[f64; 3]> {
    let [a, b, c] = [m[0] / k.n0, m[1] / k.n0, m[2] / k.n0];
    let det = a * c - b * b;
    let half_trace = 0.5 * (a + c);
    let well_conditioned = det > WELL_CONDITIONED * half_trace * half_trace;
    if !well_conditioned {
        return None;
    }
    Some([c / det, -b / det, a / det])
}
