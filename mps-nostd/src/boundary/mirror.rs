//! The mirror ("moving boundary") wall condition of eq. (16), the paper's Case02.
//!
//! A wall is a straight segment with a normal pointing into the fluid ([`Plane`]); in
//! 3D a plane of constant z ([`Across`]: a narrow tank's side walls, or a plane of
//! symmetry). For a fluid particle `j` near it, eq. (16) places a ghost ("dummy") at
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
//! each particle's flag word). A plane across the depth mirrors the whole domain: wall
//! and dummy particles near it see it too and are sources of ghosts, which each model
//! takes as it takes a real neighbour of the source's kind, so the floor and end walls
//! that stop at the plane continue beyond it. Since the mirror image is farther from
//! `i` than `j` itself, `j` is already in `i`'s neighbour list: a model sums its real
//! neighbours, then the ghosts of `i` itself and of its neighbours in list order
//! ([`Walls::for_each_ghost`]), so the order of every sum is fixed by the neighbour
//! lists, and the memory is that of the particles (no ghost slots at all, so no
//! capacity can overflow). At a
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
//! spacing) is put back by reflection ([`super::put_back::keep_inside`]); the solver
//! counts these.

use crate::index::Index;

use crate::real::Real;
use super::motion::{Motion, MAX_MOTIONS};
use crate::neighbours::NeighbourLists;
use crate::particles::flags::{walls_of, with_walls};
use crate::particles::{dot, Vec3, View, FLUID, RETIRED};

/// Largest number of mirror walls (the width of the wall set in the flag word).
pub const MAX_PLANES: usize = 8;

/// A straight mirror wall of eq. (16): in 2D the segment from `a` to `b` (its extent),
/// with a unit `normal` pointing into the fluid, optionally following a motion; in 3D
/// a plane of constant z ([`Across`]).
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// One end of the wall segment at t = 0 (m).
    pub a: [Real; 2],
    /// The other end (m).
    pub b: [Real; 2],
    /// Unit normal into the fluid.
    pub normal: [Real; 2],
    /// Index into [`crate::Params::motions`] of the motion the wall follows.
    pub motion: Option<usize>,
    /// In 3D, the plane across the depth this wall is (`a`, `b` and `normal` unused).
    pub across: Option<Across>,
}

/// A 3D mirror wall: the still plane `z = z`, spanning the whole domain, with the
/// normal `(0, 0, normal_z)` into the fluid (`normal_z` = 1 or -1): the side walls of
/// a narrow tank, or a plane of symmetry.
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Across {
    /// z of the plane (m).
    pub z: Real,
    /// z component of the unit normal into the fluid, 1 or -1.
    pub normal_z: Real,
}

/// A mirror wall at one time: position, normal and wall velocity `u_surf` of eq. (16),
/// third components 0 in 2D.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlaneState {
    /// Segment start (a point of the plane in 3D).
    pub a: Vec3,
    /// Segment end.
    pub b: Vec3,
    /// Unit normal into the fluid.
    pub n: Vec3,
    /// Wall velocity.
    pub velocity: Vec3,
    /// No-slip variant: the tangential velocity is mirrored too, `u_dum.t = 2 u_surf.t
    /// - u.t` (eq. 16 as printed, `false`, keeps `u_dum.t = u.t`: free slip).
    pub no_slip: bool,
    /// Whether the wall ends at `a` and `b` (2D segments); 3D planes span everything.
    pub bounded: bool,
}

/// `(p - a) . n` over the first `D` components, in component order.
#[inline(always)]
fn along<const D: usize>(p: &Vec3, a: &Vec3, n: &Vec3) -> Real {
    let s = (p[0] - a[0]) * n[0] + (p[1] - a[1]) * n[1];
    if D == 3 {
        s + (p[2] - a[2]) * n[2]
    } else {
        s
    }
}

impl PlaneState {
    /// Signed distance of `p` from the wall, positive on the fluid side.
    #[inline]
    pub fn distance<const D: usize>(&self, p: &Vec3) -> Real {
        along::<D>(p, &self.a, &self.n)
    }

    /// Whether the foot of `p` on the wall lies within the segment (always for a plane).
    #[inline]
    pub fn within(&self, p: &Vec3) -> bool {
        if !self.bounded {
            return true;
        }
        let tx = self.b[0] - self.a[0];
        let ty = self.b[1] - self.a[1];
        let s = (p[0] - self.a[0]) * tx + (p[1] - self.a[1]) * ty;
        s >= 0.0 && s <= tx * tx + ty * ty
    }

    /// `x_dum = 2 x_wall - x` of eq. (16).
    #[inline]
    pub fn reflect<const D: usize>(&self, p: &Vec3) -> Vec3 {
        let d = self.distance::<D>(p);
        let z = if D == 3 {
            p[2] - 2.0 * d * self.n[2]
        } else {
            0.0
        };
        [p[0] - 2.0 * d * self.n[0], p[1] - 2.0 * d * self.n[1], z]
    }

    /// The ghost velocity of eq. (16): `u.n -> 2 u_surf.n - u.n`, `u.t` kept (or, with
    /// `no_slip`, `u -> 2 u_surf - u`).
    #[inline]
    pub fn reflect_velocity<const D: usize>(&self, u: &Vec3) -> Vec3 {
        let s = &self.velocity;
        if self.no_slip {
            let w = if D == 3 { 2.0 * s[2] - u[2] } else { 0.0 };
            return [2.0 * s[0] - u[0], 2.0 * s[1] - u[1], w];
        }
        let (un, sn) = (dot::<D>(u, &self.n), dot::<D>(s, &self.n));
        let k = 2.0 * (sn - un);
        let w = if D == 3 { u[2] + k * self.n[2] } else { 0.0 };
        [u[0] + k * self.n[0], u[1] + k * self.n[1], w]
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
    pub reach: Real,
    /// `rho g` (the vector; gravity has no z component), for the hydrostatic term of
    /// `P_dum`.
    pub hydro: [Real; 2],
}

impl Walls {
    /// The walls of `planes` at time `t`, with the wall velocity of the step `[t - dt, t]`
    /// (`no_slip`: see [`PlaneState::no_slip`]).
    pub fn at(
        planes: &[Option<Plane>; MAX_PLANES],
        motions: &[Option<Motion>; MAX_MOTIONS],
        t: Real,
        dt: Real,
        reach: Real,
        hydro: [Real; 2],
        no_slip: bool,
    ) -> Self {
        let mut w = Walls {
            reach,
            hydro,
            ..Walls::default()
        };
        for p in planes.iter().flatten() {
            if let Some(c) = p.across {
                w.planes[w.count] = PlaneState {
                    a: [0.0, 0.0, c.z],
                    b: [0.0, 0.0, c.z],
                    n: [0.0, 0.0, c.normal_z],
                    velocity: [0.0; 3],
                    no_slip,
                    bounded: false,
                };
                w.count += 1;
                continue;
            }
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
                a: [p.a[0] + off[0], p.a[1] + off[1], 0.0],
                b: [p.b[0] + off[0], p.b[1] + off[1], 0.0],
                n: [p.normal[0], p.normal[1], 0.0],
                velocity: [vel[0], vel[1], 0.0],
                no_slip,
                bounded: true,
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

    /// Calls `f(x', u')` for every image of the point `x` with velocity `u` in the
    /// walls of `mask`: the single mirror images in wall order, each followed by its
    /// double images in later perpendicular walls (concave corners).
    #[inline]
    pub fn for_each_image<const D: usize>(
        &self,
        mask: Index,
        x: &Vec3,
        u: &Vec3,
        mut f: impl FnMut(Vec3, Vec3),
    ) {
        for k in 0..self.count {
            if mask & (1 << k) == 0 {
                continue;
            }
            let p = &self.planes[k];
            let g = p.reflect::<D>(x);
            let gu = p.reflect_velocity::<D>(u);
            f(g, gu);
            for k2 in k + 1..self.count {
                if mask & (1 << k2) == 0 {
                    continue;
                }
                let q = &self.planes[k2];
                if crate::real::fabs(dot::<D>(&p.n, &q.n)) > 1e-9 {
                    continue;
                }
                f(q.reflect::<D>(&g), q.reflect_velocity::<D>(&gu));
            }
        }
    }

    /// `rho g . (r' - r)`: the hydrostatic pressure difference between a ghost at `r'`
    /// and its source at `r` (`rho g h` of eq. 16).
    #[inline]
    pub fn hydrostatic(&self, ghost: &Vec3, source: &Vec3) -> Real {
        self.hydro[0] * (ghost[0] - source[0]) + self.hydro[1] * (ghost[1] - source[1])
    }

    /// Calls `f(j, x', u')` for every ghost that particle `i` sees within the part of
    /// its list a model of radius `re` needs: for each source `j` of
    /// [`for_each_source`] (`i` itself first), its images of [`Walls::for_each_image`]
    /// with the velocity of eq. (16). The order is fixed by the neighbour list.
    #[inline]
    pub fn for_each_ghost<const D: usize>(
        &self,
        i: usize,
        re: Real,
        view: &View<D>,
        lists: &NeighbourLists,
        mut f: impl FnMut(usize, Vec3, Vec3),
    ) {
        for_each_source(i, re, view, lists, |_, j, c| {
            let (xj, uj) = (view.points().at(j), view.velocity(j));
            self.for_each_image::<D>(c, &xj, &uj, |g, gu| f(j, g, gu));
        });
    }
}

/// Stores in each particle's flags the set of walls it sees: on the fluid side, closer
/// than the reach, and within the segment; a fluid particle sees every such wall, a
/// wall or dummy particle only the planes across the depth (the whole domain is
/// mirrored in a plane of symmetry, [`crate::Across`]), a retired one none. Without
/// walls nothing is written (no particle can have a wall set then). `z` is empty in 2D.
pub fn update_masks<const D: usize>(
    w: &Walls,
    [x, y, z]: [&[Real]; 3],
    kind: &[Index],
    flags: &mut [Index],
) {
    if !w.any() {
        return;
    }
    for i in 0..kind.len() {
        let mut m: Index = 0;
        if kind[i] != RETIRED {
            let p = [x[i], y[i], if D == 3 { z[i] } else { 0.0 }];
            for k in 0..w.count {
                let plane = &w.planes[k];
                if kind[i] != FLUID && plane.bounded {
                    continue;
                }
                let d = plane.distance::<D>(&p);
                if d > 0.0 && d < w.reach && plane.within(&p) {
                    m |= 1 << k;
                }
            }
        }
        flags[i] = with_walls(flags[i], m);
    }
}

/// Calls `f(slot, j, common)` for particle `i` itself (slot `None`) and every
/// neighbour `j` sharing walls with it (in the part of the list a model of radius `re`
/// needs), `common` the shared wall set: the sources of the ghosts `i` sees. Only fluid
/// particles see the walls of 2D segments, so their sources are fluid; a plane across
/// the depth mirrors every kind ([`update_masks`]), and each model takes a ghost as it
/// takes a real neighbour of its source's kind.
#[inline]
pub fn for_each_source<const D: usize>(
    i: usize,
    re: Real,
    view: &View<D>,
    lists: &NeighbourLists,
    mut f: impl FnMut(Option<usize>, usize, Index),
) {
    let flags = view.flags;
    let mi = walls_of(flags[i]);
    if mi == 0 {
        return;
    }
    f(None, i, mi);
    for (s, &j) in lists.within(i, re).iter().enumerate() {
        let j = j as usize;
        let c = mi & walls_of(flags[j]);
        if c != 0 {
            f(Some(s), j, c);
        }
    }
}
