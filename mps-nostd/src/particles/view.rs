//! The particle fields a model reads, borrowed together, in `D` = 2 or 3 dimensions.
//!
//! In 2D the `z` and `w` slices are empty and never read: every use of them sits behind
//! `D == 3`, a constant of the monomorphised code, so the 2D operations are exactly
//! those of a 2D-only solver (the same bits) and the hot loops carry no run-time
//! dimension test.

use crate::index::Index;

use crate::real::Real;
/// A point or vector with up to three components; the third is 0 in 2D.
pub type Vec3 = [Real; 3];

/// `a . b` over the first `D` components, summed in component order.
#[inline(always)]
pub fn dot<const D: usize>(a: &Vec3, b: &Vec3) -> Real {
    let s = a[0] * b[0] + a[1] * b[1];
    if D == 3 {
        s + a[2] * b[2]
    } else {
        s
    }
}

/// `a - b` over the first `D` components (third component 0 in 2D).
#[inline(always)]
pub fn offset<const D: usize>(a: &Vec3, b: &Vec3) -> Vec3 {
    let z = if D == 3 { a[2] - b[2] } else { 0.0 };
    [a[0] - b[0], a[1] - b[1], z]
}

/// Positions and kind codes: all that the geometry-only models (number density, the
/// neighbour count) read, and all that a phase rewriting the flag words borrows beside
/// them.
#[derive(Clone, Copy, Debug)]
pub struct Points<'a, const D: usize = 2> {
    /// x positions (m).
    pub x: &'a [Real],
    /// y positions (m), the vertical (gravity acts along y).
    pub y: &'a [Real],
    /// z positions (m) in 3D; empty in 2D.
    pub z: &'a [Real],
    /// Kind codes ([`crate::Kind::code`]).
    pub kind: &'a [Index],
}

impl<const D: usize> Points<'_, D> {
    /// `r_j - r_i` (third component 0 in 2D).
    #[inline(always)]
    pub fn offset(&self, i: usize, j: usize) -> Vec3 {
        let dz = if D == 3 { self.z[j] - self.z[i] } else { 0.0 };
        [self.x[j] - self.x[i], self.y[j] - self.y[i], dz]
    }

    /// `r_j - ri` for a position `ri` read once before a loop over `j` (third
    /// component 0 in 2D); the same bits as [`Points::offset`] from `ri = at(i)`.
    #[inline(always)]
    pub fn offset_from(&self, ri: &Vec3, j: usize) -> Vec3 {
        let dz = if D == 3 { self.z[j] - ri[2] } else { 0.0 };
        [self.x[j] - ri[0], self.y[j] - ri[1], dz]
    }

    /// The position of particle `i` (third component 0 in 2D).
    #[inline(always)]
    pub fn at(&self, i: usize) -> Vec3 {
        let z = if D == 3 { self.z[i] } else { 0.0 };
        [self.x[i], self.y[i], z]
    }
}

/// Borrowed particle fields: positions, velocities, pressures, kind codes and flag
/// words, all of the same length (the particle count; `z` and `w` empty in 2D). Models
/// take one `View` instead of nine slices; they copy the slices they need into locals
/// before their loops.
#[derive(Clone, Copy, Debug)]
pub struct View<'a, const D: usize = 2> {
    /// x positions (m).
    pub x: &'a [Real],
    /// y positions (m).
    pub y: &'a [Real],
    /// z positions (m) in 3D; empty in 2D.
    pub z: &'a [Real],
    /// x velocities (m/s).
    pub u: &'a [Real],
    /// y velocities (m/s).
    pub v: &'a [Real],
    /// z velocities (m/s) in 3D; empty in 2D.
    pub w: &'a [Real],
    /// Pressures (Pa), or any scalar field a gradient is taken of.
    pub p: &'a [Real],
    /// Kind codes ([`crate::Kind::code`]).
    pub kind: &'a [Index],
    /// Flag words ([`crate::particles::flags`]).
    pub flags: &'a [Index],
}

impl<'a, const D: usize> View<'a, D> {
    /// The positions and kinds of this view.
    #[inline]
    pub fn points(&self) -> Points<'a, D> {
        Points {
            x: self.x,
            y: self.y,
            z: self.z,
            kind: self.kind,
        }
    }

    /// `r_j - r_i` (third component 0 in 2D).
    #[inline(always)]
    pub fn offset(&self, i: usize, j: usize) -> Vec3 {
        self.points().offset(i, j)
    }

    /// `u_j - u_i` (third component 0 in 2D).
    #[inline(always)]
    pub fn relative_velocity(&self, i: usize, j: usize) -> Vec3 {
        let dw = if D == 3 { self.w[j] - self.w[i] } else { 0.0 };
        [self.u[j] - self.u[i], self.v[j] - self.v[i], dw]
    }

    /// The velocity of particle `i` (third component 0 in 2D).
    #[inline(always)]
    pub fn velocity(&self, i: usize) -> Vec3 {
        let w = if D == 3 { self.w[i] } else { 0.0 };
        [self.u[i], self.v[i], w]
    }
}
