//! The PPE matrix as CG reads it: a symmetric matrix stored as its diagonal and the
//! compressed upper triangle (built by [`crate::pressure::assembly::assemble_upper`]).
//! One product streams each stored coupling once and uses it twice (`y_k += a x_j`,
//! `y_j += a x_k`), half the memory traffic of full rows.

use crate::index::Index;

use crate::real::Real;
/// A symmetric matrix of `m` unknowns: the diagonal and, for each row `k`, the entries
/// `(k, j)` with `j > k`.
pub struct Upper<'a> {
    /// Diagonal, `m` entries.
    pub diag: &'a [Real],
    /// Row `k` owns entries `start[k]..start[k + 1]`; `m + 1` entries.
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
        self.start[self.len()] as usize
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
            let (lo, hi) = (self.start[k] as usize, self.start[k + 1] as usize);
            for (&j, &a) in self.col[lo..hi].iter().zip(&self.val[lo..hi]) {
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
        let start: [Index; 6] = [0, 2, 3, 4, 5, 5];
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
            (start[r]..start[r + 1])
                .find(|&e| col[e as usize] as usize == c)
                .map_or(0.0, |e| val[e as usize])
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
