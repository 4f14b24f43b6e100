//! The mirror ("moving boundary") wall condition of eq. (16), the paper's Case02.
//!
//! A wall is a straight segment with a normal pointing into the fluid ([`Plane`]). For a
//! fluid particle `j` near it, eq. (16) places a ghost ("dummy") at
//!
//! ```text
//! x_dum = 2 x_wall - x_j        (the mirror image of x_j in the wall line)
//! P_dum = P_j + rho g h         (h: how far the ghost lies below its source)
//! u_dum.n = 2 u_surf.n - u_j.n  u_dum.t = u_j.t
//! ```
//!
//! with `u_surf` the wall's own velocity (a [`crate::boundary::motion::Motion`], so the lifted gate
//! is a mirror wall too). Ghosts are not stored: particle `i` sees the ghost of `j` in
//! wall `k` exactly when both `i` and `j` are fluid particles on the fluid side of `k`,
//! within reach of it and within its extent ([`update_masks`] keeps that set as bits of
//! each particle's flag word). Since the mirror image is farther from `i` than `j`
//! itself, `j` is already in `i`'s neighbour list: a model sums its real neighbours,
//! then the ghosts of `i` itself and of its neighbours in list order
//! ([`Walls::for_each_ghost`]), so the order of every sum is fixed by the neighbour
//! lists, and the memory is that of the particles (no ghost slots at all, so no capacity
//! can overflow). At a
//! concave right-angled corner (floor and side wall) the double image, mirrored in both
//! walls, is included, so a corner particle's neighbourhood is complete.
//!
//! How ghosts enter each model (each model's file holds its part):
//! - number density, eq. (5), and the Laplacian of the velocity, eq. (9): every ghost is
//!   a neighbour with the velocity of eq. (16);
//! - PPE, eq. (12): the ghost's pressure is its source's unknown plus the constant
//!   `rho g h`, so ghost `j'` of `j` adds `c w(|r_i - r_j'|)` to `A_ii`, subtracts it
//!   from `A_ij` and moves `c w rho g h` to the right-hand side. Because a reflection is
//!   an isometry and an involution, `|r_i - r_j'| = |r_j - r_i'|`: the matrix stays
//!   symmetric. A particle's own ghost changes only the right-hand side (zero normal
//!   pressure gradient apart from hydrostatics: a Neumann wall);
//! - gradient, eq. (4) (and `P_min` of Koshizuka & Oka): ghosts carry `P_dum`;
//! - collision: a ghost approaching with the mirrored velocity bounces a particle off
//!   the wall with the restitution coefficient.
//!
//! A particle that still crosses a wall line within its extent (by less than half a
//! spacing) is put back by reflection ([`keep_inside`]); the solver counts these.

use super::motion::{Motion, MAX_MOTIONS};
use crate::neighbours::NeighbourLists;
use crate::particles::flags::{walls_of, with_walls};
use crate::particles::{View, FLUID};

/// Largest number of mirror walls (the width of the wall set in the flag word).
pub const MAX_PLANES: usize = 8;

/// A straight mirror wall of eq. (16): the segment from `a` to `b` (its extent), with a
/// unit `normal` pointing into the fluid, optionally following a motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// One end of the wall segment at t = 0 (m).
    pub a: [f64; 2],
    /// The other end (m).
    pub b: [f64; 2],
    /// Unit normal into the fluid.
    pub normal: [f64; 2],
    /// Index into [`crate::Params::motions`] of the motion the wall follows.
    pub motion: Option<usize>,
}

/// A mirror wall at one time: position, normal and wall velocity `u_surf` of eq. (16).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlaneState {
    /// Segment start.
    pub a: [f64; 2],
    /// Segment end.
    pub b: [f64; 2],
    /// Unit normal into the fluid.
    pub n: [f64; 2],
    /// Wall velocity.
    pub velocity: [f64; 2],
    /// No-slip variant: the tangential velocity is mirrored too, `u_dum.t = 2 u_surf.t
    /// - u.t` (eq. 16 as printed, `false`, keeps `u_dum.t = u.t`: free slip).
    pub no_slip: bool,
}

impl PlaneState {
    /// Signed distance of `(x, y)` from the wall line, positive on the fluid side.
    #[inline]
    pub fn distance(&self, x: f64, y: f64) -> f64 {
        (x - self.a[0]) * self.n[0] + (y - self.a[1]) * self.n[1]
    }

    /// Whether the foot of `(x, y)` on the wall line lies within the segment.
    #[inline]
    pub fn within(&self, x: f64, y: f64) -> bool {
        let tx = self.b[0] - self.a[0];
        let ty = self.b[1] - self.a[1];
        let s = (x - self.a[0]) * tx + (y - self.a[1]) * ty;
        s >= 0.0 && s <= tx * tx + ty * ty
    }

    /// `x_dum = 2 x_wall - x` of eq. (16).
    #[inline]
    pub fn reflect(&self, x: f64, y: f64) -> (f64, f64) {
        let d = self.distance(x, y);
        (x - 2.0 * d * self.n[0], y - 2.0 * d * self.n[1])
    }

    /// The ghost velocity of eq. (16): `u.n -> 2 u_surf.n - u.n`, `u.t` kept (or, with
    /// `no_slip`, `u -> 2 u_surf - u`).
    #[inline]
    pub fn reflect_velocity(&self, u: f64, v: f64) -> (f64, f64) {
        if self.no_slip {
            return (2.0 * self.velocity[0] - u, 2.0 * self.velocity[1] - v);
        }
        let un = u * self.n[0] + v * self.n[1];
        let sn = self.velocity[0] * self.n[0] + self.velocity[1] * self.n[1];
        let k = 2.0 * (sn - un);
        (u + k * self.n[0], v + k * self.n[1])
    }
}

/// The mirror walls acting during one step, in the order of [`crate::Params::planes`]
/// (walls removed by their motion left out).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Walls {
    /// Wall states; the first `count` are in use.
    pub planes: [PlaneState; MAX_PLANES],
    /// Walls in use.
    pub count: usize,
    /// Distance from a wall within which a particle sees it (the larger kernel radius).
    pub reach: f64,
    /// `rho g` (the vector), for the hydrostatic term of `P_dum`.
    pub hydro: [f64; 2],
}

impl Walls {
    /// The walls of `planes` at time `t`, with the wall velocity of the step `[t - dt, t]`
    /// (`no_slip`: see [`PlaneState::no_slip`]).
    pub fn at(
        planes: &[Option<Plane>; MAX_PLANES],
        motions: &[Option<Motion>; MAX_MOTIONS],
        t: f64,
        dt: f64,
        reach: f64,
        hydro: [f64; 2],
        no_slip: bool,
    ) -> Self {
        let mut w = Walls {
            reach,
            hydro,
            ..Walls::default()
        };
        for p in planes.iter().flatten() {
            let (mut off, mut vel) = ([0.0; 2], [0.0; 2]);
            if let Some(m) = p.motion.and_then(|k| motions[k]) {
                if m.removed_at(t) {
                    continue;
                }
                off = m.offset(t);
                let d = m.displacement(t - dt, t);
                vel = [d[0] / dt, d[1] / dt];
            }
            w.planes[w.count] = PlaneState {
                a: [p.a[0] + off[0], p.a[1] + off[1]],
                b: [p.b[0] + off[0], p.b[1] + off[1]],
                n: p.normal,
                velocity: vel,
                no_slip,
            };
            w.count += 1;
        }
        w
    }

    /// Whether there is any mirror wall.
    #[inline]
    pub fn any(&self) -> bool {
        self.count > 0
    }

    /// Calls `f(x', y', u', v')` for every image of the point `(x, y)` with velocity
    /// `(u, v)` in the walls of `mask`: the single mirror images in wall order, each
    /// followed by its double images in later perpendicular walls (concave corners).
    #[inline]
    pub fn for_each_image(
        &self,
        mask: u32,
        x: f64,
        y: f64,
        u: f64,
        v: f64,
        mut f: impl FnMut(f64, f64, f64, f64),
    ) {
        for k in 0..self.count {
            if mask & (1 << k) == 0 {
                continue;
            }
            let p = &self.planes[k];
            let (gx, gy) = p.reflect(x, y);
            let (gu, gv) = p.reflect_velocity(u, v);
            f(gx, gy, gu, gv);
            for k2 in k + 1..self.count {
                if mask & (1 << k2) == 0 {
                    continue;
                }
                let q = &self.planes[k2];
                let dot = p.n[0] * q.n[0] + p.n[1] * q.n[1];
                if libm::fabs(dot) > 1e-9 {
                    continue;
                }
                let (hx, hy) = q.reflect(gx, gy);
                let (hu, hv) = q.reflect_velocity(gu, gv);
                f(hx, hy, hu, hv);
            }
        }
    }

    /// `rho g . (r' - r)`: the hydrostatic pressure difference between a ghost at `r'`
    /// and its source at `r` (`rho g h` of eq. 16).
    #[inline]
    pub fn hydrostatic(&self, dx: f64, dy: f64) -> f64 {
        self.hydro[0] * dx + self.hydro[1] * dy
    }

    /// Calls `f(j, x', y', u', v')` for every ghost that particle `i` sees within the
    /// part of its list a model of radius `re` needs: for each source `j` of
    /// [`for_each_source`] (`i` itself first), its images of [`Walls::for_each_image`]
    /// with the velocity of eq. (16). The order is fixed by the neighbour list.
    #[inline]
    pub fn for_each_ghost<const D: usize>(
        &self,
        i: usize,
        re: f64,
        view: &View<D>,
        lists: &NeighbourLists,
        mut f: impl FnMut(usize, f64, f64, f64, f64),
    ) {
        let View { x, y, u, v, .. } = *view;
        for_each_source(i, re, view, lists, |_, j, c| {
            self.for_each_image(c, x[j], y[j], u[j], v[j], |gx, gy, gu, gv| {
                f(j, gx, gy, gu, gv)
            });
        });
    }
}

/// Stores in each fluid particle's flags the set of walls it sees: on the fluid side,
/// closer than the reach, and within the segment. Other particles see none. Without
/// walls nothing is written (no particle can have a wall set then).
pub fn update_masks(w: &Walls, x: &[f64], y: &[f64], kind: &[u32], flags: &mut [u32]) {
    if !w.any() {
        return;
    }
    for i in 0..kind.len() {
        let mut m = 0u32;
        if kind[i] == FLUID {
            for k in 0..w.count {
                let p = &w.planes[k];
                let d = p.distance(x[i], y[i]);
                if d > 0.0 && d < w.reach && p.within(x[i], y[i]) {
                    m |= 1 << k;
                }
            }
        }
        flags[i] = with_walls(flags[i], m);
    }
}

/// Calls `f(slot, j, common)` for particle `i` itself (slot `None`) and every fluid
/// neighbour `j` sharing walls with it (in the part of the list a model of radius `re`
/// needs), `common` the shared wall set: the sources of the ghosts `i` sees.
#[inline]
pub fn for_each_source<const D: usize>(
    i: usize,
    re: f64,
    view: &View<D>,
    lists: &NeighbourLists,
    mut f: impl FnMut(Option<usize>, usize, u32),
) {
    let View { kind, flags, .. } = *view;
    let mi = walls_of(flags[i]);
    if mi == 0 {
        return;
    }
    f(None, i, mi);
    for (s, &j) in lists.within(i, re).iter().enumerate() {
        let j = j as usize;
        if kind[j] != FLUID {
            continue;
        }
        let c = mi & walls_of(flags[j]);
        if c != 0 {
            f(Some(s), j, c);
        }
    }
}

/// Puts back every fluid particle that has crossed a wall line within the wall's extent
/// by less than `depth`: its position is reflected to the fluid side (at least
/// `1e-6 depth` from the line) and its normal velocity relative to the wall reversed.
/// Returns the number of particles put back and the largest displacement.
pub fn keep_inside(
    w: &Walls,
    depth: f64,
    x: &mut [f64],
    y: &mut [f64],
    u: &mut [f64],
    v: &mut [f64],
    kind: &[u32],
) -> (usize, f64) {
    if !w.any() {
        return (0, 0.0);
    }
    let mut count = 0;
    let mut largest: f64 = 0.0;
    for i in 0..kind.len() {
        if kind[i] != FLUID {
            continue;
        }
        for k in 0..w.count {
            let p = &w.planes[k];
            let d = p.distance(x[i], y[i]);
            if d > 0.0 || d <= -depth || !p.within(x[i], y[i]) {
                continue;
            }
            let target = if -d > 1e-6 * depth { -d } else { 1e-6 * depth };
            let shift = target - d;
            x[i] += shift * p.n[0];
            y[i] += shift * p.n[1];
            let un = u[i] * p.n[0] + v[i] * p.n[1];
            let sn = p.velocity[0] * p.n[0] + p.velocity[1] * p.n[1];
            if un < sn {
                let dk = 2.0 * (sn - un);
                u[i] += dk * p.n[0];
                v[i] += dk * p.n[1];
            }
            if shift > largest {
                largest = shift;
            }
            count += 1;
        }
    }
    (count, largest)
}
