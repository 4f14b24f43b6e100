//! Groups of unknowns without a free surface.
//!
//! A connected group of unknowns that touches no `P = 0` particle (a closed pocket, or a
//! column whose surface was not detected) makes the system of eq. (12) singular: its
//! pressure is fixed only up to a constant. [`pin_isolated_groups`] fixes that constant
//! by setting `P = 0` at the group's particle of least number density (the one nearest
//! to being a surface particle; ties go to the lowest index), the physically neutral
//! choice: the gradient model only sees pressure differences.

use crate::index::Index;

use crate::real::Real;
use super::assembly::Assembled;
use crate::neighbours::NeighbourLists;
use crate::particles::flags::{SURFACE, TOUCHES, UNKNOWN};

/// Marks a group root whose group touches a `P = 0` particle (needs no pin).
const TOUCHED: Index = Index::MAX;

/// Finds every connected group of unknowns in the assembled system `a` that touches no
/// `P = 0` particle (no [`TOUCHES`] flag) and pins its unknown of least number density
/// to `P = 0` (see the module notes): the unknown keeps its slot, but its row becomes
/// `P = 0` (unit diagonal, zero source, no couplings), and it gets the `SURFACE` flag
/// instead of `UNKNOWN`. Groups come from a union-find over the stored couplings (roots
/// are the smallest index, so the result is order-independent); `parent` and `lowest`
/// are work lists of `m` slots. Returns the number pinned.
pub fn pin_isolated_groups(
    unknowns: &[Index],
    flags: &mut [Index],
    nd: &[Real],
    lists: &NeighbourLists,
    a: &mut Assembled,
    parent: &mut [Index],
    lowest: &mut [Index],
) -> usize {
    let m = unknowns.len();
    union_groups(a, &mut parent[..m]);
    // Per root: does the group touch P = 0, and its unknown of least n* (ties: lowest).
    // A root is the smallest index of its group, so it is met before its members.
    for q in 0..m {
        let r = find(parent, q);
        let i = unknowns[q] as usize;
        if r == q {
            lowest[r] = q as Index;
        }
        if lowest[r] == TOUCHED {
            continue;
        }
        if flags[i] & TOUCHES != 0 {
            lowest[r] = TOUCHED;
        } else if nd[i] < nd[unknowns[lowest[r] as usize] as usize] {
            lowest[r] = q as Index;
        }
    }
    let mut pinned = 0;
    for q in 0..m {
        if parent[q] as usize != q || lowest[q] == TOUCHED {
            continue;
        }
        pin(lowest[q] as usize, unknowns, flags, lists, a);
        pinned += 1;
    }
    pinned
}

/// The root of `k` (with path halving).
fn find(parent: &mut [Index], mut k: usize) -> usize {
    while parent[k] as usize != k {
        let up = parent[parent[k] as usize];
        parent[k] = up;
        k = up as usize;
    }
    k
}

/// Joins the unknowns coupled by a stored entry of `a`; the root of each group is its
/// smallest index.
fn union_groups(a: &Assembled, parent: &mut [Index]) {
    for (q, slot) in parent.iter_mut().enumerate() {
        *slot = q as Index;
    }
    for q in 0..parent.len() {
        for e in a.row(q) {
            let (r1, r2) = (find(parent, q), find(parent, a.col[e] as usize));
            if r1 != r2 {
                let (lo, hi) = if r1 < r2 { (r1, r2) } else { (r2, r1) };
                parent[hi] = lo as Index;
            }
        }
    }
}

/// Turns the row of unknown `kp` into `P = 0`: its couplings (in its own row and in the
/// rows before it that store one) are zeroed, its diagonal is 1 and its source 0.
fn pin(kp: usize, unknowns: &[Index], flags: &mut [Index], lists: &NeighbourLists, a: &mut Assembled) {
    let ip = unknowns[kp] as usize;
    flags[ip] = (flags[ip] & !UNKNOWN) | SURFACE;
    for e in a.row(kp) {
        a.val[e] = 0.0;
    }
    for &j in lists.of(ip) {
        // Rows before kp that store a coupling to it (unknowns are sorted by index).
        if let Ok(kj) = unknowns.binary_search(&j) {
            if kj < kp {
                for e in a.row(kj) {
                    if a.col[e] as usize == kp {
                        a.val[e] = 0.0;
                    }
                }
            }
        }
    }
    a.diag[kp] = 1.0;
    a.b[kp] = 0.0;
}
