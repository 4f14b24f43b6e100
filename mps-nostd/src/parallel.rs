//! Per-particle phases on any number of threads, with the same bits as one.
//!
//! A phase that computes one value per particle from the state at its start (number
//! density, the viscous `u*`, the collision velocities, the pressure gradient) writes
//! disjoint outputs: its particles are cut into blocks of [`BLOCK`], a partition that
//! depends on the particle count alone, and the blocks are handed to an [`Executor`]
//! that may run them at once. Every particle's value is computed by the same operations
//! in the same order whichever thread computes it, and the reductions that follow (the
//! largest displacement) are exact, so a step gives the same bits on 1, 2 or 64 threads
//! and on the single-threaded firmware.
//!
//! The core owns no threads and allocates nothing: the host brings the executor (a
//! thread pool); [`Sequential`] runs every block in order on the calling thread.

use crate::real::Real;
/// Particles per block of a parallel phase (fixed: the partition must not depend on
/// the number of threads).
pub const BLOCK: usize = 256;

/// Runs pairs of tasks, possibly on two threads at once.
pub trait Executor: Sync {
    /// Runs `a` and `b` and returns when both are done.
    fn join(&self, a: &mut (dyn FnMut() + Send), b: &mut (dyn FnMut() + Send));
}

/// Runs everything on the calling thread, `a` then `b`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sequential;

impl Executor for Sequential {
    fn join(&self, a: &mut (dyn FnMut() + Send), b: &mut (dyn FnMut() + Send)) {
        a();
        b();
    }
}

/// The work of [`each_block2`] on one block: `(first index, a block, b block)`.
pub type Block2<'f, A, B> = dyn Fn(usize, &mut [A], &mut [B]) + Sync + 'f;

/// Calls `f(first, a_block, b_block)` for each block of [`BLOCK`] items of `a` and `b`
/// (of equal length), `first` being the index of the block's first item (counted from
/// `first` of the whole slices): halves of whole blocks are handed to `exec.join`
/// recursively.
pub fn each_block2<A: Send, B: Send>(
    exec: &dyn Executor,
    first: usize,
    a: &mut [A],
    b: &mut [B],
    f: &Block2<'_, A, B>,
) {
    let n = a.len().min(b.len());
    if n <= BLOCK {
        f(first, &mut a[..n], &mut b[..n]);
        return;
    }
    let mid = n.div_ceil(BLOCK) / 2 * BLOCK;
    let (a1, a2) = a[..n].split_at_mut(mid);
    let (b1, b2) = b[..n].split_at_mut(mid);
    exec.join(
        &mut || each_block2(exec, first, &mut *a1, &mut *b1, f),
        &mut || each_block2(exec, first + mid, &mut *a2, &mut *b2, f),
    );
}

/// [`each_block2`] over one slice.
pub fn each_block<A: Send>(
    exec: &dyn Executor,
    first: usize,
    a: &mut [A],
    f: &(dyn Fn(usize, &mut [A]) + Sync),
) {
    let n = a.len();
    if n <= BLOCK {
        f(first, a);
        return;
    }
    let mid = n.div_ceil(BLOCK) / 2 * BLOCK;
    let (a1, a2) = a.split_at_mut(mid);
    exec.join(&mut || each_block(exec, first, &mut *a1, f), &mut || {
        each_block(exec, first + mid, &mut *a2, f)
    });
}

/// Calls `f(i, &mut a[i], &mut b[i])` for every index, block by block on `exec`.
pub fn each_particle2<A: Send, B: Send>(
    exec: &dyn Executor,
    a: &mut [A],
    b: &mut [B],
    f: impl Fn(usize, &mut A, &mut B) + Sync,
) {
    each_block2(exec, 0, a, b, &|first, a, b| {
        for (k, (x, y)) in a.iter_mut().zip(b.iter_mut()).enumerate() {
            f(first + k, x, y);
        }
    });
}

/// The work of [`each_block3`] on one block.
pub type Block3<'f, A> = dyn Fn(usize, &mut [A], &mut [A], &mut [A]) + Sync + 'f;

/// [`each_block2`] over three slices of one type.
pub fn each_block3<A: Send>(
    exec: &dyn Executor,
    first: usize,
    [a, b, c]: [&mut [A]; 3],
    f: &Block3<'_, A>,
) {
    let n = a.len().min(b.len()).min(c.len());
    if n <= BLOCK {
        f(first, &mut a[..n], &mut b[..n], &mut c[..n]);
        return;
    }
    let mid = n.div_ceil(BLOCK) / 2 * BLOCK;
    let (a1, a2) = a[..n].split_at_mut(mid);
    let (b1, b2) = b[..n].split_at_mut(mid);
    let (c1, c2) = c[..n].split_at_mut(mid);
    exec.join(
        &mut || each_block3(exec, first, [&mut *a1, &mut *b1, &mut *c1], f),
        &mut || each_block3(exec, first + mid, [&mut *a2, &mut *b2, &mut *c2], f),
    );
}

/// Writes the vector `f(i)` of every particle for which it is `Some` into the component
/// slices `out` (`out[2]` only in 3D; `D` = 2 leaves it alone), block by block on
/// `exec`: the per-particle vector phases (the viscous `u*`, the collision velocities,
/// the pressure correction) in any dimension.
pub fn each_vector<const D: usize>(
    exec: &dyn Executor,
    [a, b, c]: [&mut [Real]; 3],
    f: impl Fn(usize) -> Option<[Real; 3]> + Sync,
) {
    if D == 3 {
        each_block3(exec, 0, [a, b, c], &|first, a, b, c| {
            for k in 0..a.len() {
                if let Some(v) = f(first + k) {
                    (a[k], b[k], c[k]) = (v[0], v[1], v[2]);
                }
            }
        });
    } else {
        each_particle2(exec, a, b, |i, a, b| {
            if let Some(v) = f(i) {
                (*a, *b) = (v[0], v[1]);
            }
        });
    }
}

/// Calls `f(i, &mut a[i])` for every index, block by block on `exec`.
pub fn each_particle<A: Send>(exec: &dyn Executor, a: &mut [A], f: impl Fn(usize, &mut A) + Sync) {
    each_block(exec, 0, a, &|first, a| {
        for (k, x) in a.iter_mut().enumerate() {
            f(first + k, x);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_item_is_visited_once_with_its_index() {
        for n in [0, 1, BLOCK - 1, BLOCK, BLOCK + 1, 5 * BLOCK + 17] {
            let mut a = [0usize; 5 * BLOCK + 17];
            let mut b = [0u32; 5 * BLOCK + 17];
            each_block2(&Sequential, 0, &mut a[..n], &mut b[..n], &|first, a, b| {
                assert!(a.len() <= BLOCK && first % BLOCK == 0);
                for (k, (x, y)) in a.iter_mut().zip(b.iter_mut()).enumerate() {
                    *x += first + k + 1;
                    *y += 1;
                }
            });
            assert!(a[..n].iter().enumerate().all(|(i, &x)| x == i + 1), "{n}");
            assert!(b[..n].iter().all(|&y| y == 1) && a[n..].iter().all(|&x| x == 0));
        }
    }
}
