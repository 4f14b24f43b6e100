//! In-place preconditioned conjugate gradient for the PPE.
//!
//! The matrix lives in the fixed-width rows of the neighbour lists ([`FixedRows`]); the
//! vectors are indexed by particle and only the entries of the unknowns are touched.
//! The preconditioner is Jacobi (the inverse diagonal). Every reduction is a plain
//! sequential sum in unknown order, so the result is the same bits everywhere.

/// A symmetric matrix stored in fixed-width rows.
pub struct FixedRows<'a> {
    /// Slots per row.
    pub width: usize,
    /// Used slots of each row.
    pub count: &'a [u32],
    /// Column (particle index) of each slot.
    pub index: &'a [u32],
    /// Value of each slot.
    pub coef: &'a [f64],
    /// Diagonal.
    pub diag: &'a [f64],
}

impl FixedRows<'_> {
    /// `y_i = (A x)_i` for every unknown `i`.
    #[inline]
    pub fn apply(&self, unknowns: &[u32], x: &[f64], y: &mut [f64]) {
        for &i in unknowns {
            let i = i as usize;
            let base = i * self.width;
            let n = self.count[i] as usize;
            let mut s = self.diag[i] * x[i];
            for slot in base..base + n {
                s += self.coef[slot] * x[self.index[slot] as usize];
            }
            y[i] = s;
        }
    }
}

/// Work vectors of CG, one slot per particle each.
pub struct Work<'a> {
    /// Residual.
    pub r: &'a mut [f64],
    /// Preconditioned residual.
    pub z: &'a mut [f64],
    /// Search direction.
    pub d: &'a mut [f64],
    /// `A d`.
    pub q: &'a mut [f64],
    /// Inverse diagonal (the Jacobi preconditioner).
    pub inv_diag: &'a mut [f64],
}

/// What one solve did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Report {
    /// Iterations done.
    pub iterations: usize,
    /// Final relative residual `|b - A x| / |b|` (the recurrence residual).
    pub residual: f64,
    /// Whether the tolerance was met.
    pub converged: bool,
}

#[inline]
fn dot(unknowns: &[u32], a: &[f64], b: &[f64]) -> f64 {
    let mut s = 0.0;
    for &i in unknowns {
        let i = i as usize;
        s += a[i] * b[i];
    }
    s
}

/// Solves `A x = b` over `unknowns`, starting from the given `x` (warm start), to a
/// relative residual `tol`, in at most `max_iter` iterations.
pub fn solve(
    a: &FixedRows,
    unknowns: &[u32],
    b: &[f64],
    x: &mut [f64],
    w: &mut Work,
    tol: f64,
    max_iter: usize,
) -> Report {
    let bnorm = libm::sqrt(dot(unknowns, b, b));
    if unknowns.is_empty() || bnorm == 0.0 {
        for &i in unknowns {
            x[i as usize] = 0.0;
        }
        return Report {
            iterations: 0,
            residual: 0.0,
            converged: true,
        };
    }
    for &i in unknowns {
        let i = i as usize;
        w.inv_diag[i] = if a.diag[i] > 0.0 {
            1.0 / a.diag[i]
        } else {
            1.0
        };
    }
    a.apply(unknowns, x, w.q);
    for &i in unknowns {
        let i = i as usize;
        w.r[i] = b[i] - w.q[i];
        w.z[i] = w.inv_diag[i] * w.r[i];
        w.d[i] = w.z[i];
    }
    let mut rz = dot(unknowns, w.r, w.z);
    let mut residual = libm::sqrt(dot(unknowns, w.r, w.r)) / bnorm;
    let mut iterations = 0;
    while residual > tol && iterations < max_iter {
        a.apply(unknowns, w.d, w.q);
        let dq = dot(unknowns, w.d, w.q);
        if dq.is_nan() || dq <= 0.0 {
            break;
        }
        let alpha = rz / dq;
        let mut rr = 0.0;
        for &i in unknowns {
            let i = i as usize;
            x[i] += alpha * w.d[i];
            w.r[i] -= alpha * w.q[i];
            w.z[i] = w.inv_diag[i] * w.r[i];
            rr += w.r[i] * w.r[i];
        }
        let rz_new = dot(unknowns, w.r, w.z);
        let beta = rz_new / rz;
        rz = rz_new;
        for &i in unknowns {
            let i = i as usize;
            w.d[i] = w.z[i] + beta * w.d[i];
        }
        iterations += 1;
        residual = libm::sqrt(rr) / bnorm;
    }
    Report {
        iterations,
        residual,
        converged: residual <= tol,
    }
}
