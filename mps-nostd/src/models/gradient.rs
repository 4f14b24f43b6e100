//! Gradient model, eq. (4):
//! `<grad P>_i = d/n0 * sum_{j != i} (P_j - P_i) / |r_ij|^2 * r_ij * w(|r_ij|)`,
//! or with `P_min,i` in place of `P_i` (Koshizuka & Oka 1996), over the neighbours that
//! carry pressure (fluid and wall particles) and the mirror ghosts of eq. (16), which
//! carry `P_dum = P_j + rho g h`. When wall and dummy particles are Neumann walls of the
//! PPE ([`crate::pressure::walls::WallPressure::Extrapolated`]) each enters the gradient
//! of fluid particle `i` with the pressure the PPE's row `i` gave it,
//! `P_i + rho/dt (u*_i - u_w) . (r_w - r_i)` ([`crate::models::wall_side::WallSide::jump`]).
//!
//! With the gradient correction of Khayyer & Gotoh (2011) the factor `d/n0` becomes the
//! corrective matrix `C_i = [(1/n0) sum_j w_ij r_ij (x) r_ij / r_ij^2]^{-1}` over the same
//! neighbours: on a perfect lattice `C_i = d I` (the model is unchanged), and for any
//! arrangement the plain form is exact for linear fields. It is applied to particles off
//! the free surface whose matrix is well conditioned; the others keep `d/n0`.

use crate::index::Index;

use crate::real::Real;
use crate::boundary::mirror::Walls;
use crate::models::kernel::{weight, KernelConstants};
use crate::models::wall_side::WallSide;
use crate::neighbours::NeighbourLists;
use crate::particles::flags::SURFACE;
use crate::particles::{dot, offset, Vec3, View, DUMMY, FLUID, WALL};

/// Which form of the gradient model, eq. (4), the pressure correction uses.
///
/// `model.gradient` in a case file: `"koshizuka-oka"` or `"plain"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize, serde::Serialize),
    serde(rename_all = "kebab-case")
)]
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
    pub reflect_solids: Option<(Real, [Real; 2])>,
    /// Apply the correction on the free surface too.
    pub corrected_surface: bool,
}

impl GradientModel {
    /// Eq. (4) of `variant`, uncorrected, over fluid and wall particles (the lattice
    /// tests' entry; the solver builds its model from the parameters).
    #[cfg(feature = "internals")]
    pub const fn of(variant: GradientVariant) -> Self {
        GradientModel {
            variant,
            corrected: false,
            reflect_solids: None,
            corrected_surface: false,
        }
    }

    #[inline]
    fn carries(&self, kind: Index) -> bool {
        kind == FLUID || kind == WALL || (self.reflect_solids.is_some() && kind == DUMMY)
    }

    /// The pressure neighbour `j` at offset `(dx, dy)` from `i` enters with: its own,
    /// or for a Neumann wall `p_i + `[`WallSide::jump`] on `i`'s wall `side`.
    #[inline]
    fn pressure_of<const D: usize>(
        &self,
        view: &View<D>,
        side: Option<&WallSide>,
        i: usize,
        j: usize,
        (dx, dy): (Real, Real),
    ) -> Real {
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
const WELL_CONDITIONED: Real = 0.25;

/// Gradient of the scalar `view.p` at particle `i`, eq. (4), over the real neighbours
/// with pressure and then the mirror ghosts `i` sees (into the same sums), with
/// `P_min,i` over both for the Koshizuka-Oka variant.
#[inline]
pub fn at<const D: usize>(
    i: usize,
    k: &KernelConstants,
    model: GradientModel,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Vec3 {
    let side = model
        .reflect_solids
        .and_then(|(rho_dt, rho_g)| WallSide::of(i, k.re, rho_dt, rho_g, &view.points(), lists));
    let side = side.as_ref();
    let base = match model.variant {
        GradientVariant::Plain => view.p[i],
        GradientVariant::KoshizukaOka => {
            let pmin = neighbour_min(i, k, model, side, view, lists);
            ghost_min(i, k, model, walls, view, lists, pmin)
        }
    };
    let moments = model.corrected && (model.corrected_surface || view.flags[i] & SURFACE == 0);
    let real = sums(i, k, model, side, view, lists, (base, moments));
    let Sums { g, m } = ghost_sums(i, k, model, walls, view, lists, real, (base, moments));
    if moments {
        let c = if D == 3 {
            corrective_matrix_3d(m, k)
        } else {
            corrective_matrix(m, k)
        };
        if let Some(c) = c {
            return if D == 3 {
                [
                    (c[0] * g[0] + c[1] * g[1] + c[3] * g[2]) / k.n0,
                    (c[1] * g[0] + c[2] * g[1] + c[4] * g[2]) / k.n0,
                    (c[3] * g[0] + c[4] * g[1] + c[5] * g[2]) / k.n0,
                ]
            } else {
                [
                    (c[0] * g[0] + c[1] * g[1]) / k.n0,
                    (c[1] * g[0] + c[2] * g[1]) / k.n0,
                    0.0,
                ]
            };
        }
    }
    let c = k.gradient_coefficient();
    [c * g[0], c * g[1], c * g[2]]
}

/// `P_min,i` of Koshizuka & Oka: the least of `p[i]` and the pressures of the
/// neighbours with pressure within `k.re` (Neumann walls with the pressure of `i`'s wall
/// `side`).
#[inline]
pub fn neighbour_min<const D: usize>(
    i: usize,
    k: &KernelConstants,
    model: GradientModel,
    side: Option<&WallSide>,
    view: &View<D>,
    lists: &NeighbourLists,
) -> Real {
    let re2 = k.re * k.re;
    let (pts, ri) = (view.points(), view.points().at(i));
    let mut pmin = view.p[i];
    for &j in lists.within(i, k.re) {
        let j = j as usize;
        if !model.carries(view.kind[j]) {
            continue;
        }
        // Without a wall side a neighbour's pressure is its own: the distance is
        // needed only for a pressure below the least so far.
        if side.is_none() && view.p[j] >= pmin {
            continue;
        }
        let d = pts.offset_from(&ri, j);
        let pj = model.pressure_of(view, side, i, j, (d[0], d[1]));
        if dot::<D>(&d, &d) < re2 && pj < pmin {
            pmin = pj;
        }
    }
    pmin
}

/// The sums of eq. (4) before the factor `d / n0`, `g = sum (P_j - base) / r^2 * r_ij *
/// w`, and (when asked) those of the corrective matrix, `m = sum w r_ij (x) r_ij / r^2`
/// as `[xx, xy, yy, xz, yz, zz]` (the last three in 3D only): one pass over the same
/// neighbours, each sum in neighbour order.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    g: Vec3,
    m: [Real; 6],
}

impl Sums {
    /// Adds the neighbour at `d`, `r2` away, whose pressure exceeds the base by `dp`;
    /// its moments too when `moments`.
    #[inline]
    fn add<const D: usize>(&mut self, (d, r2): (Vec3, Real), re: Real, dp: Real, moments: bool) {
        let w = weight(crate::real::sqrt(r2), re);
        let f = dp * w / r2;
        self.g[0] += f * d[0];
        self.g[1] += f * d[1];
        if D == 3 {
            self.g[2] += f * d[2];
        }
        if moments {
            let wm = w / r2;
            self.m[0] += wm * d[0] * d[0];
            self.m[1] += wm * d[0] * d[1];
            self.m[2] += wm * d[1] * d[1];
            if D == 3 {
                self.m[3] += wm * d[0] * d[2];
                self.m[4] += wm * d[1] * d[2];
                self.m[5] += wm * d[2] * d[2];
            }
        }
    }
}

/// [`Sums`] over the real neighbours with pressure, about `base`, with the moments when
/// `moments`.
#[inline]
fn sums<const D: usize>(
    i: usize,
    k: &KernelConstants,
    model: GradientModel,
    side: Option<&WallSide>,
    view: &View<D>,
    lists: &NeighbourLists,
    (base, moments): (Real, bool),
) -> Sums {
    let re2 = k.re * k.re;
    let (pts, ri) = (view.points(), view.points().at(i));
    let mut s = Sums::default();
    for &j in lists.within(i, k.re) {
        let j = j as usize;
        if !model.carries(view.kind[j]) {
            continue;
        }
        let d = pts.offset_from(&ri, j);
        let r2 = dot::<D>(&d, &d);
        if r2 >= re2 || r2 == 0.0 {
            continue;
        }
        let pj = model.pressure_of(view, side, i, j, (d[0], d[1]));
        s.add::<D>((d, r2), k.re, pj - base, moments);
    }
    s
}

/// The mirror part of `P_min,i`: the least of `pmin` and the ghost pressures
/// `P_j + rho g h` within `k.re` (of the sources that carry pressure).
fn ghost_min<const D: usize>(
    i: usize,
    k: &KernelConstants,
    model: GradientModel,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
    mut pmin: Real,
) -> Real {
    let (pts, p) = (view.points(), view.p);
    let xi = pts.at(i);
    let re2 = k.re * k.re;
    walls.for_each_ghost(i, k.re, view, lists, |j, g, _| {
        if !model.carries(view.kind[j]) {
            return;
        }
        let d = offset::<D>(&g, &xi);
        let pg = p[j] + walls.hydrostatic(&g, &pts.at(j));
        if dot::<D>(&d, &d) < re2 && pg < pmin {
            pmin = pg;
        }
    });
    pmin
}

/// The mirror part of the [`Sums`], added to the real neighbours' `s`: the ghosts with
/// `P_dum = P_j + rho g h` (of the sources that carry pressure).
#[allow(clippy::too_many_arguments)]
fn ghost_sums<const D: usize>(
    i: usize,
    k: &KernelConstants,
    model: GradientModel,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
    mut s: Sums,
    (base, moments): (Real, bool),
) -> Sums {
    let (pts, p) = (view.points(), view.p);
    let xi = pts.at(i);
    let re2 = k.re * k.re;
    walls.for_each_ghost(i, k.re, view, lists, |j, g, _| {
        if !model.carries(view.kind[j]) {
            return;
        }
        let d = offset::<D>(&g, &xi);
        let r2 = dot::<D>(&d, &d);
        if r2 >= re2 || r2 == 0.0 {
            return;
        }
        let dp = p[j] + walls.hydrostatic(&g, &pts.at(j)) - base;
        s.add::<D>((d, r2), k.re, dp, moments);
    });
    s
}

/// `C_i = [(1/n0) m]^{-1}` as `[cxx, cxy, cyy]` from the moment sums `m` of [`Sums`]
/// (the real neighbours with pressure and the ghosts); `None` when the moment matrix is
/// not well conditioned ([`WELL_CONDITIONED`]).
fn corrective_matrix(m: [Real; 6], k: &KernelConstants) -> Option<[Real; 6]> {
    let [a, b, c] = [m[0] / k.n0, m[1] / k.n0, m[2] / k.n0];
    let det = a * c - b * b;
    let half_trace = 0.5 * (a + c);
    let well_conditioned = det > WELL_CONDITIONED * half_trace * half_trace;
    if !well_conditioned {
        return None;
    }
    Some([c / det, -b / det, a / det, 0.0, 0.0, 0.0])
}

/// The 3D [`corrective_matrix`], `[cxx, cxy, cyy, cxz, cyz, czz]` by cofactors; `None`
/// when `det / (trace/3)^3` is below [`WELL_CONDITIONED`].
fn corrective_matrix_3d(m: [Real; 6], k: &KernelConstants) -> Option<[Real; 6]> {
    let [xx, xy, yy, xz, yz, zz] = m.map(|v| v / k.n0);
    let cxx = yy * zz - yz * yz;
    let cxy = xz * yz - xy * zz;
    let cxz = xy * yz - xz * yy;
    let det = xx * cxx + xy * cxy + xz * cxz;
    let third = (xx + yy + zz) / 3.0;
    let well_conditioned = det > WELL_CONDITIONED * third * third * third;
    if !well_conditioned {
        return None;
    }
    let cyy = xx * zz - xz * xz;
    let cyz = xy * xz - xx * yz;
    let czz = xx * yy - xy * xy;
    Some([cxx, cxy, cyy, cxz, cyz, czz].map(|c| c / det))
}
