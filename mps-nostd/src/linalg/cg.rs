//! In-place preconditioned conjugate gradient for the PPE, eq. (12).
//!
//! The matrix is the compressed upper triangle of the unknowns ([`Upper`]): unknowns are
//! numbered `0..m` and every vector is a dense slice of length `m`.
//!
//! Two preconditioners ([`Preconditioner`]):
//! - Jacobi (the inverse diagonal), the textbook choice;
//! - Jacobi plus deflation of the neighbour-grid cells ([`super::deflation`]): CG runs on
//!   the part of the error that the piecewise-constant cell functions cannot represent
//!   (Saad, Yeung, Erhel & Guyomarc'h 2000, SIAM J. Sci. Comput. 21:1909, Alg. 2.1), so
//!   the slow, smooth pressure modes of a deep column are solved exactly on the coarse
//!   grid and the iteration count hardly grows with the particle count.
//!
//! Every reduction is a plain sequential sum in unknown order, so the result is the same
//! bits everywhere.

use crate::real::Real;
use super::deflation::CoarseSpace;
use super::upper::Upper;

/// The preconditioner of the PPE's conjugate gradient.
///
/// `solver.preconditioner` in a case file: `"deflation"` or `"jacobi"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize, serde::Serialize),
    serde(rename_all = "kebab-case")
)]
pub enum Preconditioner {
    /// The inverse diagonal alone.
    Jacobi,
    /// Jacobi with the neighbour-grid cells deflated ([`super::deflation`]): the
    /// default, with an iteration count that grows far slower with the particle count.
    Deflation,
}

/// Work vectors of CG, `m` entries each (dense, unknown numbering).
pub struct Work<'a> {
    /// Residual.
    pub r: &'a mut [Real],
    /// Preconditioned residual.
    pub z: &'a mut [Real],
    /// Search direction.
    pub d: &'a mut [Real],
    /// `A d`.
    pub q: &'a mut [Real],
    /// Inverse diagonal (the Jacobi preconditioner).
    pub inv_diag: &'a mut [Real],
}

/// What one solve did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Report {
    /// Iterations done.
    pub iterations: usize,
    /// Final relative residual `|b - A x| / |b|` (the recurrence residual).
    pub residual: Real,
    /// Whether the tolerance was met.
    pub converged: bool,
    /// `|b - A x| / |b|` recomputed from `x` after the last iteration (one extra
    /// product): the check that the recurrence did not drift.
    pub true_residual: Real,
}

/// Whether the deflated CG projects its residual back onto `Z^T r = 0` every iteration
/// ([`CoarseSpace::correct`]), in `f32` only. In exact arithmetic the start's
/// correction keeps `Z^T r = 0`; in rounding it drifts. Measured: in `f32` the drift
/// breaks the deflated CG of `still_water` on its first step (the recurrence residual
/// grown to 3.0e3 after 3000 iterations; with the projection every step converges, and
/// the tolerance can be `1e-7` instead of `1e-5`), while in `f64` every recorded case
/// converges without it, whose bits it would change.
const REPROJECT: bool = cfg!(feature = "f32");

#[inline]
fn dot(a: &[Real], b: &[Real]) -> Real {
    let mut s = 0.0;
    for (x, y) in a.iter().zip(b) {
        s += x * y;
    }
    s
}

/// Solves `A x = b` (all slices of the `m` unknowns) from the given `x` (warm start) to a
/// relative residual `tol` in at most `max_iter` iterations, with the Jacobi
/// preconditioner, deflated by `coarse` (of a `D`-dimensional grid) when it is given
/// (and was set up for `a`).
pub fn solve<const D: usize>(
    a: &Upper,
    b: &[Real],
    x: &mut [Real],
    w: &mut Work,
    mut coarse: Option<&mut CoarseSpace<D>>,
    tol: Real,
    max_iter: usize,
) -> Report {
    let m = a.len();
    let (b, x) = (&b[..m], &mut x[..m]);
    let r = &mut w.r[..m];
    let z = &mut w.z[..m];
    let d = &mut w.d[..m];
    let q = &mut w.q[..m];
    let inv = &mut w.inv_diag[..m];
    let bnorm = crate::real::sqrt(dot(b, b));
    if m == 0 || bnorm == 0.0 {
        x.fill(0.0);
        return Report {
            iterations: 0,
            residual: 0.0,
            converged: true,
            true_residual: 0.0,
        };
    }
    for (v, &dk) in inv.iter_mut().zip(a.diag) {
        *v = if dk > 0.0 { 1.0 / dk } else { 1.0 };
    }
    a.apply(x, q);
    for k in 0..m {
        r[k] = b[k] - q[k];
    }
    if let Some(c) = coarse.as_deref_mut() {
        // Start from the coarse solution of the residual: Z^T r = 0 from here on.
        c.correct(r, x);
    }
    for k in 0..m {
        z[k] = inv[k] * r[k];
        d[k] = z[k];
    }
    if let Some(c) = coarse.as_deref_mut() {
        c.project(z, d);
    }
    let mut rz = dot(r, z);
    let mut residual = crate::real::sqrt(dot(r, r)) / bnorm;
    let mut iterations = 0;
    while residual > tol && iterations < max_iter {
        let dq = a.apply_dot(d, q);
        if dq.is_nan() || dq <= 0.0 {
            break;
        }
        let alpha = rz / dq;
        // `r . r` and `r . z` in one pass, each summed in unknown order.
        let (mut rr, mut rz_new) = (0.0, 0.0);
        // With the re-projection, `z` and the sums are taken after it, once.
        let reproject = REPROJECT && coarse.is_some();
        for k in 0..m {
            x[k] += alpha * d[k];
            r[k] -= alpha * q[k];
            if !reproject {
                z[k] = inv[k] * r[k];
                rr += r[k] * r[k];
                rz_new += r[k] * z[k];
            }
        }
        if let Some(c) = coarse.as_deref_mut().filter(|_| reproject) {
            c.correct(r, x);
            for k in 0..m {
                z[k] = inv[k] * r[k];
                rr += r[k] * r[k];
                rz_new += r[k] * z[k];
            }
        }
        let beta = rz_new / rz;
        rz = rz_new;
        for k in 0..m {
            d[k] = z[k] + beta * d[k];
        }
        if let Some(c) = coarse.as_deref_mut() {
            c.project(z, d);
        }
        iterations += 1;
        residual = crate::real::sqrt(rr) / bnorm;
    }
    a.apply(x, q);
    let mut t = 0.0;
    for k in 0..m {
        t += (b[k] - q[k]) * (b[k] - q[k]);
    }
    Report {
        iterations,
        residual,
        converged: residual <= tol,
        true_residual: crate::real::sqrt(t) / bnorm,
    }
}
