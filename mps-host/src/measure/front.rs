//! The surge front, the bore and the residual column height, measured on connected
//! water: the floor (or the back wall) is cut into bins one spacing `l0` wide, and the
//! water depth at a bin is the fluid volume (particles times `l0^2`) in the
//! [`WINDOW`] bins centred on it, over their width (a strip `5 l0` wide, as a gauge's;
//! at the ends of the range the bins that exist).
//! A bin is wet when that depth reaches a threshold, and the water reaches as far as
//! the wet bins run without a gap from where the water starts. So a particle thrown
//! ahead, or kicked away from the tongue by one pressure spike, reads `l0 / 5` and does
//! not move the front. The furthest fluid particle is kept beside it as a diagnostic
//! ([`tip`]).

use crate::case::Case;
use mps_nostd::{Kind, Solver};

/// Bins in the running mean of the depth: the bin and two on each side.
pub const WINDOW: usize = 5;

/// The depth of water (m) that counts as wet for the dry front and the column height:
/// half a spacing, one layer of particles at half the lattice density.
pub fn dry_threshold(l0: f64) -> f64 {
    0.5 * l0
}

/// Fluid particles in bins of width `l0` along one axis from `start`: their count and
/// the furthest coordinate reached in each.
struct Bins {
    count: Vec<usize>,
    furthest: Vec<f64>,
}

impl Bins {
    /// Bins over `[start, end)` of the coordinates `along(i)` of the fluid particles for
    /// which `keep(i)`.
    fn of<const D: usize>(
        s: &Solver<D>,
        start: f64,
        end: f64,
        along: impl Fn(usize) -> f64,
        keep: impl Fn(usize) -> bool,
    ) -> Self {
        let l0 = s.params().l0;
        let n = (((end - start) / l0).ceil().max(1.0)) as usize;
        let mut b = Bins {
            count: vec![0; n],
            furthest: vec![f64::NEG_INFINITY; n],
        };
        for i in 0..s.len() {
            if s.kind(i) != Kind::Fluid || !keep(i) {
                continue;
            }
            let a = along(i);
            let ahead = a >= start; // false for NaN too
            if !ahead {
                continue;
            }
            let k = ((a - start) / l0) as usize;
            if k < n {
                b.count[k] += 1;
                b.furthest[k] = b.furthest[k].max(a);
            }
        }
        b
    }

    /// The depth (m) at bin `b`: the particles of the [`WINDOW`] bins centred on it
    /// times `l0^2`, over their width (at the ends, over the bins that exist); `l0` is
    /// the depth one particle per bin adds ([`per_particle`]).
    fn depth(&self, b: usize, l0: f64) -> f64 {
        let half = WINDOW / 2;
        let lo = b.saturating_sub(half);
        let hi = (b + half + 1).min(self.count.len());
        let n: usize = self.count[lo..hi].iter().sum();
        n as f64 * l0 / (hi - lo) as f64
    }

    /// The furthest coordinate in the last bin of the run of wet bins (depth at least
    /// `threshold`) that starts at the first bin and holds particles; `None` when the
    /// first bin is dry.
    fn reach(&self, threshold: f64, l0: f64) -> Option<f64> {
        let wet = (0..self.count.len())
            .take_while(|&b| self.depth(b, l0) >= threshold)
            .count();
        (0..wet)
            .rev()
            .map(|b| self.furthest[b])
            .find(|x| x.is_finite())
    }

    /// The furthest coordinate in the downstream-most bin of the last run of at least
    /// [`WINDOW`] wet bins (depth at least `threshold`); `None` when there is no such
    /// run.
    fn last_run(&self, threshold: f64, l0: f64) -> Option<f64> {
        let mut run = 0;
        for b in (0..self.count.len()).rev() {
            if self.depth(b, l0) >= threshold {
                run += 1;
                if run == WINDOW {
                    return (b..b + WINDOW)
                        .rev()
                        .map(|k| self.furthest[k])
                        .find(|x| x.is_finite());
                }
            } else {
                run = 0;
            }
        }
        None
    }
}

/// The depth (m) one particle adds to a bin one spacing wide: `l0` in 2D (`l0^2` per
/// metre of width), `l0^2 / tank_depth` in 3D (`l0^3` spread over the tank's depth).
fn per_particle(case: &Case, l0: f64) -> f64 {
    l0 * case.cross_share()
}

/// The front of the water on a dry floor: the furthest fluid particle in the last of
/// the wet bins (depth at least [`dry_threshold`]) that run without a gap from the
/// first column's left edge, plus `l0/2` (so the initial column reads exactly its
/// right edge).
pub fn water_front<const D: usize>(case: &Case, s: &Solver<D>) -> f64 {
    let l0 = s.params().l0;
    let x0 = case.geometry.columns[0].x;
    let bins = Bins::of(s, x0, case.geometry.tank_width + l0, |i| s.x()[i], |_| true);
    bins.reach(dry_threshold(l0), per_particle(case, l0))
        .map_or(x0, |x| x + 0.5 * l0)
}

/// The water depth (m) that marks the bore on a bed of depth `bed`: midway between the
/// bed and Stoker's depth behind the bore, `h_mid`.
pub fn bore_threshold(bed: f64, h_mid: f64) -> f64 {
    0.5 * (bed + h_mid)
}

/// The bore front on a wet floor: downstream of the gate's downstream face (or the
/// column's right edge), the furthest fluid particle in the downstream end of the last
/// run of at least [`WINDOW`] bins holding the depth [`bore_threshold`], plus `l0/2`;
/// the start of the bins while there is none (the gate still closed). The run is
/// searched from downstream because the water behind a bore may drain below the
/// threshold (a short reservoir empties); a splash ahead makes no run.
pub fn bore_front<const D: usize>(case: &Case, s: &Solver<D>) -> f64 {
    let l0 = s.params().l0;
    let g = &case.geometry;
    let x0 = case.downstream_start();
    let st = crate::shallow_water::stoker(case.reference_height(), g.bed_depth, case.fluid.gravity);
    let threshold = bore_threshold(g.bed_depth, st.h_mid);
    let bins = Bins::of(s, x0, g.tank_width, |i| s.x()[i], |_| true);
    bins.last_run(threshold, per_particle(case, l0))
        .map_or(x0, |x| x + 0.5 * l0)
}

/// The front of `front.csv`: [`water_front`] on a dry floor, [`bore_front`] on a wet
/// one.
pub fn case_front<const D: usize>(case: &Case, s: &Solver<D>) -> f64 {
    if case.geometry.bed_depth > 0.0 {
        bore_front(case, s)
    } else {
        water_front(case, s)
    }
}

/// The furthest fluid particle plus `l0/2`: what the front was before it measured
/// water, kept as a diagnostic column.
pub fn tip<const D: usize>(s: &Solver<D>) -> f64 {
    let l0 = s.params().l0;
    let mut zmax = f64::NEG_INFINITY;
    for i in 0..s.len() {
        if s.kind(i) == Kind::Fluid && s.x()[i] > zmax {
            zmax = s.x()[i];
        }
    }
    zmax + 0.5 * l0
}

/// The water height at the back wall (x = 0): in the strip one spacing wide along the
/// wall (across the whole depth in 3D), the highest fluid particle of the occupied
/// height bins that run without a gap from the floor, plus `l0/2`; 0 when the bottom
/// bin is empty.
pub fn back_wall_height<const D: usize>(case: &Case, s: &Solver<D>) -> f64 {
    let l0 = s.params().l0;
    let top = s.params().domain_max[1];
    let bins = Bins::of(s, 0.0, top, |i| s.y()[i], |i| s.x()[i] < l0);
    bins.reach(dry_threshold(l0), per_particle(case, l0))
        .map_or(0.0, |y| y + 0.5 * l0)
}
