//! The PPE matrix as CG reads it: a symmetric matrix stored as its diagonal and the
//! compressed upper triangle (built by [`crate::pressure::assembly::assemble_upper`]).
//! One product streams each stored coupling once and uses it twice (`y_k += a x_j`,
//! `y_j += a x_k`), half the memory traffic of full rows.

use crate::index::{row_start, Index};

use crate::real::Real;
/// A symmetric matrix of `m` unknowns: the diagonal and, for each row `k`, the entries
/// `(k, j)` with `j > k`.
pub struct Upper<'a> {
    /// Diagonal, `m` entries.
    pub diag: &'a [Real],
    /// Row starts, `m + 1` of them ([`crate::index::row_start`]): row `k` owns entries
    /// `start(k)..start(k + 1)`.
    pub start: &'a [Index],
    /// Column of each entry.
    pub col: &'a [Index],
    /// Value of each entry.
    pub val: &'a [Real],
}

impl Upper<'_> {
    /// Number of unknowns `m`.
    pub fn len(&self) -> usize {
        self.diag.len()
    }

    /// True for an empty system.
    pub fn is_empty(&self) -> bool {
        self.diag.is_empty()
    }

    /// Stored off-diagonal entries (half the off-diagonal nonzeros).
    pub fn stored(&self) -> usize {
        row_start(self.start, self.len())
    }

    /// The entries of row `k`.
    #[inline]
    pub fn row(&self, k: usize) -> core::ops::Range<usize> {
        row_start(self.start, k)..row_start(self.start, k + 1)
    }

    /// `y = A x` over the `m` unknowns.
    #[inline]
    pub fn apply(&self, x: &[Real], y: &mut [Real]) {
        self.apply_dot(x, y);
    }

    /// `y = A x` over the `m` unknowns; returns `x . y`, summed in unknown order as
    /// each row's `y_k` is complete (row `k` is the last to add to `y_k`), the same
    /// bits as a dot product after the product.
    #[inline]
    pub fn apply_dot(&self, x: &[Real], y: &mut [Real]) -> Real {
        let m = self.len();
        let (x, y) = (&x[..m], &mut y[..m]);
        y.fill(0.0);
        let mut xy = 0.0;
        for k in 0..m {
            let xk = x[k];
            let mut s = y[k] + self.diag[k] * xk;
            let r = self.row(k);
            for (&j, &a) in self.col[r.clone()].iter().zip(&self.val[r]) {
                let j = j as usize;
                s += a * x[j];
                y[j] += a * xk;
            }
            y[k] = s;
            xy += xk * s;
        }
        xy
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_product_s_dot_is_the_dot_product_after_it() {
        // A 5 x 5 chain with a long coupling: rows 0-4, entries (k, k + 1) and (0, 4).
        let diag = [4.0, 4.5, 5.0, 4.25, 3.75];
        let mut start = [0; 6 * crate::index::START_WORDS];
        for (k, e) in [0, 2, 3, 4, 5, 5].into_iter().enumerate() {
            crate::index::set_row_start(&mut start, k, e);
        }
        let col: [Index; 5] = [1, 4, 2, 3, 4];
        let val = [-1.1, -0.3, -0.7, -1.3, -0.9];
        let a = Upper {
            diag: &diag,
            start: &start,
            col: &col,
            val: &val,
        };
        let x = [0.3, -1.7, 2.9, 0.11, -0.05];
        let mut y = [0.0; 5];
        let xy = a.apply_dot(&x, &mut y);
        let mut dot = 0.0;
        for (xk, yk) in x.iter().zip(&y) {
            dot += xk * yk;
        }
        assert_eq!(xy.to_bits(), dot.to_bits());
        // y = A x by rows of the full matrix.
        let full = |i: usize, j: usize| {
            if i == j {
                return diag[i];
            }
            let (r, c) = (i.min(j), i.max(j));
            a.row(r)
                .find(|&e| col[e] as usize == c)
                .map_or(0.0, |e| val[e])
        };
        for (i, yi) in y.iter().enumerate() {
            let want: Real = (0..5).map(|j| full(i, j) * x[j]).sum();
            assert!(
                crate::real::fabs(yi - want) < 1e-14,
                "row {i}: {yi} against {want}"
            );
        }
    }
}
