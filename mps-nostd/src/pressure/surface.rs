//! The free surface, eq. (17): a fluid or wall particle with `n*_i < beta n0` is on the
//! surface and gets `P = 0`; every other fluid or wall particle is a PPE unknown.
//! Optionally a count test keeps inside the particles that eq. (17) flags only because
//! the flow around them expanded.

use crate::index::Index;

use crate::real::Real;
use crate::models::number_density;
use crate::neighbours::NeighbourLists;
use crate::particles::flags::{SURFACE, TOUCHES, UNKNOWN};
use crate::particles::{has_pressure, Points, FLUID};

/// Whether particles of kind code `kind` are candidates for the PPE: fluid, and wall
/// particles when they are unknowns ([`super::walls::WallPressure`]).
#[inline]
pub fn solved(kind: Index, walls: bool) -> bool {
    if walls {
        has_pressure(kind)
    } else {
        kind == FLUID
    }
}

/// Marks free-surface particles, eq. (17): a candidate (fluid, or wall when `walls`)
/// with `n*_i < beta n0` gets the `SURFACE` flag (and `P = 0` later); the per-step flags
/// of every particle are cleared first. Returns the count.
pub fn detect(
    beta: Real,
    n0: Real,
    walls: bool,
    kind: &[Index],
    nd: &[Real],
    flags: &mut [Index],
) -> usize {
    let mut count = 0;
    for i in 0..kind.len() {
        flags[i] &= !(SURFACE | UNKNOWN | TOUCHES);
        if solved(kind[i], walls) && nd[i] < beta * n0 {
            flags[i] |= SURFACE;
            count += 1;
        }
    }
    count
}

/// The count test of the free surface, run after [`detect`]: a fluid or wall particle
/// flagged by eq. (17) whose neighbourhood within `re` still holds at least `min_count`
/// particles (fluid, wall or dummy) is an interior particle after all, and loses its
/// `SURFACE` flag. Returns how many did.
///
/// Eq. (17) reads a dip of `n*` as a free surface, but inside a flow that has just
/// expanded (behind an impact, in a thin tongue) `n*` dips by a few per cent with every
/// neighbour still in place; those particles would get `P = 0` and leave holes in the
/// pressure field next to the wall. A particle on a real surface has lost a whole
/// half-plane of neighbours (about 7 of the 12 at 2.1 l0 remain), so a ratio near 0.85
/// tells the two apart. A uniform 3 % expansion lowers `n*` by 8 % and leaves the count
/// at 12 (`tests/tests/integration/physics.rs`). Mirror ghosts (eq. 16) are not
/// counted, so next to a mirror wall the test only ever keeps what eq. (17) decided.
pub fn keep_crowded_interior<const D: usize>(
    min_count: u32,
    re: Real,
    pts: &Points<D>,
    lists: &NeighbourLists,
    flags: &mut [Index],
) -> usize {
    let mut kept = 0;
    for (i, flag) in flags[..pts.kind.len()].iter_mut().enumerate() {
        if *flag & SURFACE == 0 || !has_pressure(pts.kind[i]) {
            continue;
        }
        if number_density::count_within(i, re, pts, lists) >= min_count {
            *flag &= !SURFACE;
            kept += 1;
        }
    }
    kept
}

/// The spray test of the free surface, run after [`keep_crowded_interior`]: a fluid
/// particle with fewer than `min_fluid` fluid neighbours within `re` gets the `SURFACE`
/// flag whatever its `n*`. Returns how many it flagged.
///
/// Eq. (17) counts wall and dummy particles and mirror ghosts (eq. 16) as density, so a
/// drop of two or three particles thrown into a corner can read as interior once they
/// close in on each other: a group of unknowns coupled to the free surface only through
/// the far end of the PPE's kernel, whose approach (a large convergence in the mixed
/// source) gets a pressure that kicks them through the wall (3 l0 in one step in the
/// mirror-wall dam break, `docs/validation.md`). A particle of a body of water has at
/// least 5 fluid neighbours at 2.1 l0 even in a corner of the body or of the tank (10 in
/// 3D), and 4 in a tongue one particle thick, so a count of 3 only ever takes spray.
pub fn flag_spray<const D: usize>(
    min_fluid: u32,
    re: Real,
    pts: &Points<D>,
    lists: &NeighbourLists,
    flags: &mut [Index],
) -> usize {
    let mut flagged = 0;
    for (i, flag) in flags[..pts.kind.len()].iter_mut().enumerate() {
        if *flag & SURFACE != 0 || pts.kind[i] != FLUID {
            continue;
        }
        if number_density::fluid_count_within(i, re, pts, lists) < min_fluid {
            *flag |= SURFACE;
            flagged += 1;
        }
    }
    flagged
}

/// Lists the unknowns (candidates of [`solved`] not on the surface) in particle order,
/// sets their `UNKNOWN` flag, and returns how many there are.
pub fn collect_unknowns(
    walls: bool,
    kind: &[Index],
    flags: &mut [Index],
    unknowns: &mut [Index],
) -> usize {
    let mut m = 0;
    for i in 0..kind.len() {
        if solved(kind[i], walls) && flags[i] & SURFACE == 0 {
            flags[i] |= UNKNOWN;
            unknowns[m] = i as Index;
            m += 1;
        }
    }
    m
}

/// The scan test of the free surface (Marrone et al. 2010, with the cone of their 3D
/// form in both dimensions), run after [`detect`]: a particle that eq. (17) flags keeps
/// the flag only when the space beyond it is empty. Its outward normal `n` points
/// away from the kernel-weighted centre of its neighbours within `re`; with
/// `T = r_i + h n`, any particle `j` (of any kind but retired, or a mirror ghost) in the
/// scan region — within the cone of half-angle 45 degrees about `n` when
/// `|r_ij| < sqrt(2) h`, within `h` of `T` beyond — makes it an interior particle. A
/// particle whose neighbours surround it evenly (no normal) is interior too; one with no
/// neighbours stays on the surface. Returns how many were kept inside.
///
/// Eq. (17) reads any dip of `n*` as a free surface: inside a disordered surge, beside
/// a gap of one particle or next to a wall, a few per cent is enough, and each such
/// particle is a `P = 0` hole the pressure field bends down to. A real surface has
/// nothing beyond it; a gap inside the water has water across it.
pub fn keep_covered_interior<const D: usize>(
    h: Real,
    re: Real,
    walls: &crate::boundary::mirror::Walls,
    view: &crate::particles::View<D>,
    lists: &NeighbourLists,
    kept: &mut [Index],
) -> usize {
    let mut count = 0;
    let pts = view.points();
    for (i, k) in kept[..pts.kind.len()].iter_mut().enumerate() {
        *k = 0;
        if view.flags[i] & SURFACE == 0 || !has_pressure(pts.kind[i]) {
            continue;
        }
        if covered(i, h, re, walls, view, lists) {
            *k = 1;
            count += 1;
        }
    }
    count
}

/// Whether the scan region of particle `i` ([`keep_covered_interior`]) holds a particle.
fn covered<const D: usize>(
    i: usize,
    h: Real,
    re: Real,
    walls: &crate::boundary::mirror::Walls,
    view: &crate::particles::View<D>,
    lists: &NeighbourLists,
) -> bool {
    use crate::models::kernel::weight;
    use crate::particles::{dot, offset, Vec3, RETIRED};
    let pts = view.points();
    let ri = pts.at(i);
    let re2 = re * re;
    let (mut g, mut any) = ([0.0; 3], false);
    let mut centre = |d: Vec3| {
        let r2 = dot::<D>(&d, &d);
        if r2 < re2 && r2 > 0.0 {
            let w = weight(crate::real::sqrt(r2), re);
            any = true;
            for (gk, dk) in g.iter_mut().zip(d).take(D) {
                *gk += w * dk;
            }
        }
    };
    for &j in lists.within(i, re) {
        let j = j as usize;
        if pts.kind[j] != RETIRED {
            centre(pts.offset_from(&ri, j));
        }
    }
    walls.for_each_ghost(i, re, view, lists, |_, gp, _| centre(offset::<D>(&gp, &ri)));
    if !any {
        return false;
    }
    let len = crate::real::sqrt(dot::<D>(&g, &g));
    if len <= 1e-12 * re {
        return true;
    }
    let n = g.map(|c| -c / len);
    let t = [ri[0] + h * n[0], ri[1] + h * n[1], ri[2] + h * n[2]];
    let (near2, h2, reach) = (2.0 * h * h, h * h, 2.0 * h);
    let inside = |x: Vec3| {
        let d = offset::<D>(&x, &ri);
        let r2 = dot::<D>(&d, &d);
        if r2 == 0.0 {
            return false;
        }
        if r2 < near2 {
            let along = dot::<D>(&d, &n);
            along > 0.0 && 2.0 * along * along >= r2
        } else {
            let e = offset::<D>(&x, &t);
            dot::<D>(&e, &e) < h2
        }
    };
    for &j in lists.within(i, reach) {
        let j = j as usize;
        if pts.kind[j] != RETIRED && inside(pts.at(j)) {
            return true;
        }
    }
    let mut hit = false;
    walls.for_each_ghost(i, reach, view, lists, |_, gp, _| hit |= inside(gp));
    hit
}
