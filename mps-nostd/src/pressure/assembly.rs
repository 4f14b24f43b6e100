//! The matrix of the pressure Poisson equation, eq. (12), in the compressed upper
//! triangle of the unknowns.
//!
//! With the Laplacian model eq. (9) (radius `re_large`, `n0` in the denominator) eq. (12)
//! reads, for every unknown `i`,
//!
//! ```text
//! c * sum_j w_ij (P_i - P_j) = b_i,    c = 2d / (lambda n0)
//! ```
//!
//! (signs flipped so that the matrix is positive; `b_i` from [`super::source`]). The
//! unknowns are the fluid and wall particles not on the free surface; dummy particles
//! are excluded (Case01). Free-surface neighbours have `P = 0` (eq. 17), so they add to
//! the diagonal but leave no column: the matrix stays symmetric, and positive definite
//! as long as every connected group of unknowns touches at least one `P = 0` particle
//! ([`super::pinning`] sees to the others). Mirror ghosts (eq. 16) add their part in
//! [`add_mirror_ghosts`].

use crate::index::{row_start, set_row_start, Index};

use crate::real::Real;
use crate::boundary::mirror::{for_each_source, Walls};
use crate::error::{Error, Resource, StateError};
use crate::models::wall_side::WallSide;
use crate::neighbours::NeighbourLists;
use crate::particles::flags::{TOUCHES, UNKNOWN};
use crate::particles::{dot, offset, Points, View, DUMMY, RETIRED, WALL};
use crate::pressure::laplacian::PpeLaplacian;

/// The number-density part of the source of eq. (12):
/// `b_i = factor (n*_i - n0) / n0`, with `factor = weight rho / dt^2`.
#[derive(Clone, Copy, Debug)]
pub struct DensitySource<'a> {
    /// `weight rho / dt^2` ([`super::source::PpeSource::density_weight`]).
    pub factor: Real,
    /// `n0` of the radius `nd` was computed with (the small one).
    pub n0: Real,
    /// `n*` of every particle.
    pub nd: &'a [Real],
    /// The density part only for unknowns with no `P = 0` neighbour closer than this
    /// (m), or everywhere with `None`.
    pub interior_only: Option<Real>,
}

/// The PPE of eq. (12) assembled straight into the compressed upper triangle
/// ([`crate::linalg::Upper`]) of the unknowns, `0..m` in the order of `unknowns`.
pub struct Assembled<'a> {
    /// Diagonal, `m` entries.
    pub diag: &'a mut [Real],
    /// Row starts, `m + 1` of them ([`crate::index::row_start`]).
    pub start: &'a mut [Index],
    /// Columns of the stored entries (half of all neighbour slots is enough).
    pub col: &'a mut [Index],
    /// Values of the stored entries.
    pub val: &'a mut [Real],
    /// Right-hand side, `m` entries.
    pub b: &'a mut [Real],
}

impl Assembled<'_> {
    /// The stored entries of row `q`.
    #[inline]
    pub fn row(&self, q: usize) -> core::ops::Range<usize> {
        row_start(self.start, q)..row_start(self.start, q + 1)
    }
}

/// `pos` of a particle that is not an unknown and carries `P = 0` (on the free surface).
const FREE: Index = Index::MAX - 2;
/// `pos` of a dummy particle, or of a wall particle of a Neumann wall.
const SOLID: Index = Index::MAX - 1;
/// `pos` of a retired particle.
const GONE: Index = Index::MAX;

/// Fills `out` with the PPE of the unknowns (the Laplacian `k` of radius `k.re`, the
/// density source `src` of particle `i = unknowns[k]` in `b_k`), visiting each pair of
/// unknowns once: the weight of pair `(i, j)` is computed in the row of the
/// lower-numbered one and added to both diagonals. `touched[k]` is set to 1 when
/// unknown `k` touches a `P = 0` neighbour within the radius, else 0 ([`mark_touches`]
/// turns it into flags). `pos` is a work list of one slot per
/// particle; it maps particles to unknowns afterwards (the others to `FREE`,
/// `SOLID` or `GONE`). Returns the stored entries, or
/// the [`Error::Capacity`] of the column storage.
///
/// With `neumann = Some(..)` wall and dummy neighbours are Neumann walls
/// ([`super::walls::WallPressure::Extrapolated`]): each adds `c w` times
/// [`crate::models::wall_side::WallSide::jump`] to `b_i` and nothing to the matrix. With `None`
/// dummies are left out and wall particles are unknowns or `P = 0` like fluid ones.
#[allow(clippy::too_many_arguments)]
pub fn assemble_upper<const D: usize>(
    k: &PpeLaplacian,
    src: &DensitySource,
    neumann: Option<Neumann>,
    pts: &Points<D>,
    touched: &mut [Index],
    lists: &NeighbourLists,
    unknowns: &[Index],
    pos: &mut [Index],
    out: &mut Assembled,
) -> Result<usize, Error> {
    let Points { x, y, kind, .. } = *pts;
    let DensitySource {
        factor,
        n0,
        nd,
        interior_only,
    } = *src;
    let near2 = interior_only.map_or(-1.0, |r| r * r);
    let beyond = k.re * k.re * (1.0 + crate::real::slack(1e-9));
    let m = unknowns.len();
    let solid = |kj: Index| kj == DUMMY || (kj == WALL && neumann.is_some());
    // One word per neighbour in the rows' walk: its unknown, or what it is otherwise
    // (unknowns are fluid, or wall particles without Neumann walls, never retired).
    for (j, p) in pos[..kind.len()].iter_mut().enumerate() {
        *p = match kind[j] {
            RETIRED => GONE,
            kj if solid(kj) => SOLID,
            _ => FREE,
        };
    }
    for (q, &i) in unknowns.iter().enumerate() {
        pos[i as usize] = q as Index;
        out.diag[q] = 0.0;
    }
    let mut e = 0usize;
    for (q, &i) in unknowns.iter().enumerate() {
        let i = i as usize;
        set_row_start(out.start, q, e);
        let mut touches = false;
        let mut near_surface = false;
        let mut diag = 0.0;
        let mut wall_rhs = 0.0;
        let side = neumann.and_then(|nw| nw.side(i, k.re, pts, lists));
        for &j in lists.of(i) {
            let j = j as usize;
            let pj = pos[j];
            if pj == GONE {
                continue;
            }
            if pj == SOLID {
                if let (Some(nw), Some(side)) = (neumann, side) {
                    wall_rhs += nw.term(k, &side, i, j, x[j] - x[i], y[j] - y[i]);
                }
                continue;
            }
            let unknown = pj < FREE;
            if unknown && (pj as usize) < q {
                // This pair was done in the row of j.
                continue;
            }
            let d = pts.offset(i, j);
            let r2 = dot::<D>(&d, &d);
            if r2 > beyond {
                continue;
            }
            let cw = k.at(crate::real::sqrt(r2));
            if cw == 0.0 {
                continue;
            }
            if !unknown {
                // A free-surface neighbour: P_j = 0 moves to the diagonal only.
                diag += cw;
                touches = true;
                near_surface |= r2 < near2;
                continue;
            }
            let pj = pj as usize;
            if pj > q {
                if e >= out.col.len() {
                    return Err(Error::Capacity {
                        what: Resource::NeighboursPerParticle,
                        need: e + 1,
                        capacity: out.col.len(),
                    });
                }
                out.col[e] = pj as Index;
                out.val[e] = -cw;
                e += 1;
                diag += cw;
                out.diag[pj] += cw;
            }
        }
        out.diag[q] += diag;
        out.b[q] = if near_surface {
            0.0
        } else {
            factor * (nd[i] - n0) / n0
        };
        if neumann.is_some() {
            out.b[q] += wall_rhs;
        }
        touched[q] = Index::from(touches);
    }
    set_row_start(out.start, m, e);
    Ok(e)
}

/// Gives the unknowns that [`assemble_upper`] found touching a `P = 0` neighbour the
/// [`TOUCHES`] flag (for [`super::pinning::pin_isolated_groups`]).
pub fn mark_touches(unknowns: &[Index], touched: &[Index], flags: &mut [Index]) {
    for (&i, &t) in unknowns.iter().zip(touched) {
        if t != 0 {
            flags[i as usize] |= TOUCHES;
        }
    }
}

/// What a Neumann wall neighbour adds to a row: the particles (velocities `u*` after
/// the explicit step), `rho / dt` and `rho g` ([`crate::models::wall_side::WallSide`]).
#[derive(Clone, Copy, Debug)]
pub struct Neumann<'a> {
    /// `rho / dt`.
    pub rho_dt: Real,
    /// `rho g`.
    pub rho_g: [Real; 2],
    /// x velocities `u*`.
    pub u: &'a [Real],
    /// y velocities `v*`.
    pub v: &'a [Real],
}

impl Neumann<'_> {
    /// The wall side of particle `i`, if it has wall neighbours.
    fn side<const D: usize>(
        &self,
        i: usize,
        re: Real,
        pts: &Points<D>,
        lists: &NeighbourLists,
    ) -> Option<WallSide> {
        WallSide::of(i, re, self.rho_dt, self.rho_g, pts, lists)
    }

    /// `c w(r)` times the pressure jump to wall particle `j` at offset `(dx, dy)` from
    /// `i` (0 beyond the radius).
    #[inline]
    fn term(&self, k: &PpeLaplacian, side: &WallSide, i: usize, j: usize, dx: Real, dy: Real) -> Real {
        let r2 = dx * dx + dy * dy;
        if r2 >= k.re * k.re {
            return 0.0;
        }
        let du = [self.u[i] - self.u[j], self.v[i] - self.v[j]];
        k.at(crate::real::sqrt(r2)) * side.jump(du, dx, dy)
    }
}

/// Adds the mirror ghosts of eq. (16) to the system [`assemble_upper`] built (after the
/// whole source is in `b`): for every unknown `i` (row `q`) and ghost `j'` of a fluid
/// particle `j` within the radius of `k`, `A_ii += c w`, `A_ij -= c w` when `j` is an
/// unknown, and `b_i += c w rho g h`: the ghost's pressure is `j`'s unknown plus the
/// constant `rho g h`. `A_ij` is stored once, in the row of the lower-numbered unknown,
/// and only that row changes it: the other row computes the same `w`, because a
/// reflection is an isometry and an involution (`|r_i - r_j'| = |r_j - r_i'|`), so the
/// matrix stays symmetric. The ghost of `j` is never nearer than `j`, so the entry
/// exists. A particle's own ghost changes only `b_i` (a Neumann wall). `pos` maps
/// particles to unknowns (as `assemble_upper` left it). Nothing without walls.
pub fn add_mirror_ghosts<const D: usize>(
    k: &PpeLaplacian,
    walls: &Walls,
    view: &View<D>,
    lists: &NeighbourLists,
    unknowns: &[Index],
    pos: &[Index],
    sys: &mut Assembled,
) -> Result<(), Error> {
    if !walls.any() {
        return Ok(());
    }
    let (pts, flags) = (view.points(), view.flags);
    let mut missing = false;
    for (q, &i) in unknowns.iter().enumerate() {
        let i = i as usize;
        let xi = pts.at(i);
        let (mut diag, mut rhs) = (0.0, 0.0);
        let (lo, hi) = (row_start(sys.start, q), row_start(sys.start, q + 1));
        for_each_source(i, k.re, view, lists, |slot, j, common| {
            if view.kind[j] == DUMMY {
                // As a real dummy: no pressure, no coupling (planes across the depth).
                return;
            }
            let xj = pts.at(j);
            let mut off = 0.0;
            walls.for_each_image::<D>(common, &xj, &[0.0; 3], |g, _| {
                let d = offset::<D>(&g, &xi);
                let cw = k.at(crate::real::sqrt(dot::<D>(&d, &d)));
                if cw == 0.0 {
                    return;
                }
                rhs += cw * walls.hydrostatic(&g, &xj);
                off += cw;
            });
            // Own ghost (slot None): A_ii += c w and the column of i -= c w cancel.
            if slot.is_some() && off != 0.0 {
                diag += off;
                if flags[j] & UNKNOWN != 0 && pos[j] as usize > q {
                    match sys.col[lo..hi].iter().position(|&t| t == pos[j]) {
                        Some(e) => sys.val[lo + e] -= off,
                        None => missing = true,
                    }
                }
            }
        });
        sys.diag[q] += diag;
        sys.b[q] += rhs;
    }
    if missing {
        return Err(Error::State(StateError::GhostWithoutEntry));
    }
    Ok(())
}
