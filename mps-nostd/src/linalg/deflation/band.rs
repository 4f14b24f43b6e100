//! The banded Cholesky factor `E = L L^T` of the coarse matrix and its two triangular
//! solves.
//!
//! Storage: row `i` of the lower band at `i (bw + 1)`, column `i - bw + t` in slot `t`,
//! so `L[i][k]` is at `i bw + bw + k` and the diagonal at `i (bw + 1) + bw`.
//!
//! Every entry is a chain of subtractions over its terms in increasing column order, as
//! the textbook loops take them. One chain at a time waits on each subtraction; the
//! factor takes [`LANES`] entries of a row side by side: their terms left of the block
//! are independent, and the terms inside the block come last in each chain's order,
//! after the entries they need. Each chain keeps its own order, so the factor is the
//! same bits as one entry at a time (the test compares them). The solves stay one row
//! at a time: the forward solve's rows already overlap in the processor (a row needs
//! the previous one only for its last term), and each row of the backward solve needs
//! the previous one for its first.

use crate::real::Real;
use super::CoarseFailure;

/// Entries of a row summed side by side.
const LANES: usize = 4;

/// `L[i][k]` for `k` in `ks`: `LANES` consecutive rows from `i`, each a slice over the
/// same columns.
fn rows(l: &[Real], bw: usize, i: usize, ks: core::ops::Range<usize>) -> [&[Real]; LANES] {
    core::array::from_fn(|q| {
        let base = (i + q) * bw + bw;
        &l[base + ks.start..base + ks.end]
    })
}

/// `s[q] -= sum_k L[i][k] x[q][k]` over `k` in `ks` in increasing `k`, `x` the rows
/// `xs` (one slice each, over the same columns).
#[inline]
fn subtract_rows(s: &mut [Real; LANES], li: &[Real], xs: [&[Real]; LANES]) {
    let [a, b, c, d] = xs;
    let terms = li.iter().zip(a).zip(b).zip(c).zip(d);
    for ((((&lik, &x0), &x1), &x2), &x3) in terms {
        s[0] -= lik * x0;
        s[1] -= lik * x1;
        s[2] -= lik * x2;
        s[3] -= lik * x3;
    }
}

/// Banded Cholesky of the `mc x mc` band of half-width `bw`, in place.
pub(super) fn cholesky(mc: usize, bw: usize, band: &mut [Real]) -> Result<(), CoarseFailure> {
    let width = bw + 1;
    for i in 0..mc {
        let j0 = i.saturating_sub(bw);
        let li = i * bw + bw;
        let mut j = j0;
        // Entries j..j + LANES of row i, none of them the diagonal.
        while j + LANES <= i {
            let mut s: [Real; LANES] = core::array::from_fn(|q| band[li + j + q]);
            subtract_rows(&mut s, &band[li + j0..li + j], rows(band, bw, j, j0..j));
            for q in 0..LANES {
                let lq = (j + q) * bw + bw;
                for p in 0..q {
                    s[q] -= band[li + j + p] * band[lq + j + p];
                }
                band[li + j + q] = s[q] / band[(j + q) * width + bw];
            }
            j += LANES;
        }
        for j in j..=i {
            let lj = j * bw + bw;
            let mut s = band[li + j];
            for k in j0..j {
                s -= band[li + k] * band[lj + k];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 || s == Real::INFINITY {
                    return Err(CoarseFailure::NotPositive);
                }
                band[li + i] = crate::real::sqrt(s);
            } else {
                band[li + j] = s / band[lj + j];
            }
        }
    }
    Ok(())
}

/// `g = E^{-1} g` with `E = L L^T` factorised by [`cholesky`]: `L y = g`, then
/// `L^T x = y`, one row at a time.
pub(super) fn solve(mc: usize, bw: usize, l: &[Real], g: &mut [Real]) {
    let width = bw + 1;
    for i in 0..mc {
        let li = i * bw + bw;
        let mut s = g[i];
        for k in i.saturating_sub(bw)..i {
            s -= l[li + k] * g[k];
        }
        g[i] = s / l[i * width + bw];
    }
    for i in (0..mc).rev() {
        let mut s = g[i];
        for k in i + 1..(i + bw + 1).min(mc) {
            s -= l[k * width + (i + bw - k)] * g[k];
        }
        g[i] = s / l[i * width + bw];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The textbook loops, one entry at a time.
    fn cholesky_one_by_one(mc: usize, bw: usize, band: &mut [Real]) {
        let width = bw + 1;
        for i in 0..mc {
            let j0 = i.saturating_sub(bw);
            for j in j0..=i {
                let mut s = band[i * width + (j + bw - i)];
                for k in j0..j {
                    s -= band[i * width + (k + bw - i)] * band[j * width + (k + bw - j)];
                }
                band[i * width + (j + bw - i)] = if i == j {
                    crate::real::sqrt(s)
                } else {
                    s / band[j * width + bw]
                };
            }
        }
    }

    /// A pseudo-random number in [-1, 1).
    fn next(state: &mut u64) -> Real {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as Real / (1u64 << 52) as Real - 1.0
    }

    #[test]
    fn side_by_side_chains_give_the_one_by_one_bits() {
        const WORDS: usize = 64 * 20;
        let mut state = 7u64;
        for mc in [1usize, 3, 4, 5, 8, 9, 13, 37, 64] {
            for bw in [0usize, 1, 2, 3, 4, 5, 7, 12, 19] {
                let width = bw + 1;
                let (mut a, mut b) = ([0.0; WORDS], [0.0; WORDS]);
                // Diagonally dominant, so positive definite.
                for i in 0..mc {
                    for t in 0..bw {
                        a[i * width + t] = if i + t >= bw { next(&mut state) } else { 0.0 };
                    }
                    a[i * width + bw] = 2.0 * (bw as Real + 1.0) + next(&mut state);
                }
                b[..mc * width].copy_from_slice(&a[..mc * width]);
                cholesky(mc, bw, &mut a).unwrap();
                cholesky_one_by_one(mc, bw, &mut b);
                for w in 0..mc * width {
                    assert_eq!(a[w].to_bits(), b[w].to_bits(), "mc {mc} bw {bw} word {w}");
                }
            }
        }
    }

    #[test]
    fn the_solve_inverts_the_band() {
        const N: usize = 13;
        const BW: usize = 5;
        // Symmetric: entry (i, j) drawn from a state seeded by the pair.
        let entry = |i: usize, j: usize| match i.abs_diff(j) {
            0 => 2.0 * (BW as Real + 1.0),
            d if d <= BW => next(&mut ((i.min(j) * N + i.max(j)) as u64 + 1)),
            _ => 0.0,
        };
        let e: [[Real; N]; N] = core::array::from_fn(|i| core::array::from_fn(|j| entry(i, j)));
        let mut state = 3u64;
        let mut band = [0.0; N * (BW + 1)];
        for (i, row) in e.iter().enumerate() {
            let j0 = i.saturating_sub(BW);
            band[i * (BW + 1) + (j0 + BW - i)..][..=i - j0].copy_from_slice(&row[j0..=i]);
        }
        cholesky(N, BW, &mut band).unwrap();
        let x: [Real; N] = core::array::from_fn(|_| next(&mut state));
        let mut g: [Real; N] = core::array::from_fn(|i| (0..N).map(|j| e[i][j] * x[j]).sum());
        solve(N, BW, &band, &mut g);
        for k in 0..N {
            assert!(
                crate::real::fabs(g[k] - x[k]) < 1e-12,
                "{k}: {} against {}",
                g[k],
                x[k]
            );
        }
    }
}
