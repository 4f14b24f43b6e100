//! Wall pressure probes, wall loads (force and impulse per unit width) and water-depth
//! gauges, sampled every step into `probes.csv`.
//!
//! What each quantity is, exactly (also in `cases/README.md`):
//!
//! - **Probe** (`[[probe]]`: `name`, `x`, `y`, `radius`): the plain (unweighted) mean
//!   pressure of every fluid and wall particle whose centre lies strictly within `radius`
//!   of `(x, y)`. Dummy and retired particles are left out (they carry no pressure).
//!   Free-surface particles and dry wall particles count with their `P = 0`, so a probe
//!   that is half wet reads about half the pressure of the wet part, as an area-averaging
//!   sensor would; a probe with no particle in reach reads 0. This is the default,
//!   `on = "particles"`. On a wall face the disc also takes in the second wall layer.
//!   Other sets (`on = ...`; same plain mean, same 0 when the set is empty):
//!   `"fluid"`, the fluid particles in the disc; `"wall"`, the first layer of wall
//!   particles behind the tank face the centre lies on (normal distance from the face
//!   below `l0`, distance along it from the centre below `radius`), the pressure on the
//!   face over a flush sensor of diameter `2 radius`; `"wall2"` (diagnostic), the second
//!   layer (normal distance in `[l0, 2 l0)`). `skip_surface = true` leaves free-surface
//!   particles out of any of these sets.
//! - **Wall load** (`[[wall_load]]`: `name`, `x0`, `y0`, `x1`, `y1`, a segment on the
//!   fluid-side face of a wall): the force per unit width `F = sum_i P_i l0` over the
//!   first layer of wall particles behind the segment: wall particles whose distance from
//!   the segment's line is below `l0` (the first layer lies `l0/2` behind the face, the
//!   second `3 l0/2`) and whose projection onto the segment falls in `[0, length)`. This
//!   is the midpoint rule of `int P ds` with one particle per `l0` of wall. The impulse
//!   per unit width is `I(t) = sum_k F(t_k) dt_k` over the steps so far (the step's force
//!   times its time step).
//! - **Gauge** (`[[gauge]]`: `name`, `x`): water depth as the fluid volume in the
//!   vertical strip `|x_i - x| < 2 l0` divided by the strip's width:
//!   `h = count * l0^2 / (4 l0)`. On the initial lattice this is exactly the column's
//!   height; droplets above the surface add their volume, air pockets do not. Beside
//!   it, `h_bed` counts only the fluid that stands on the bed: in layers `l0` thick, a
//!   chain of layers holding fluid that starts on the floor or on a solid in the strip
//!   (an obstacle's top). Spray or a jet crossing above a dry bed is in `h`, not in
//!   `h_bed`.
//!
//! In 3D (the particles have a z) each set gains the third axis: a probe's disc is a
//! ball of `radius` about `(x, y, z)`; a wall probe's disc lies in the face, the
//! distance along it `sqrt(s^2 + dz^2)` for the offset `s` along the face line (on a
//! face across z, a side wall or an obstacle's end, `sqrt(dx^2 + dy^2)`, the normal
//! distance `|dz|`; on a face of a surface of `geometry.surfaces`, with unit normal
//! `n`, the normal distance `|d . n|` for the offset `d` from the centre, the distance
//! in the face `sqrt(|d|^2 - (d . n)^2)`); a wall load is the face strip `z0 <= z < z1` behind the segment, reported per metre of the
//! strip's width, `F = sum_i P_i l0^2 / (z1 - z0)` (N/m, as in 2D); a gauge is the
//! vertical square column `|x_i - x| < 2 l0`, `|z_i - z| < 2 l0`, `h = count l0^3 /
//! (4 l0)^2`.

use crate::case::{ProbeOn, WallFace, WallLoadSpec};
use mps_nostd::Kind;

/// The particle data the measurements read.
#[derive(Clone, Copy)]
pub struct Particles<'a> {
    /// x positions.
    pub x: &'a [f64],
    /// y positions.
    pub y: &'a [f64],
    /// z positions: 3D only, empty in 2D.
    pub z: &'a [f64],
    /// Pressures.
    pub p: &'a [f64],
    /// Kinds.
    pub kind: &'a [Kind],
    /// Spacing `l0`.
    pub l0: f64,
    /// Free-surface flags (empty: none on the surface).
    pub surface: &'a [bool],
}

impl Particles<'_> {
    fn on_surface(&self, i: usize) -> bool {
        self.surface.get(i).copied().unwrap_or(false)
    }

    /// The z offset of particle `i` from `z` (0 in 2D).
    fn dz(&self, i: usize, z: f64) -> f64 {
        self.z.get(i).map_or(0.0, |&zi| zi - z)
    }
}

/// The mean a probe at `(cx, cy)` (and `cz` in 3D; ignored in 2D) reads: `on` selects
/// the particle set (for `Wall`, `face` is the face), `skip_surface` leaves free-surface
/// particles out (0 when the set is empty).
pub fn probe_mean(
    ps: Particles,
    (cx, cy, cz): (f64, f64, f64),
    radius: f64,
    on: ProbeOn,
    skip_surface: bool,
    face: Option<WallFace>,
) -> f64 {
    let r2 = radius * radius;
    let face = face.unwrap_or(WallFace::Line(0.0, 1.0));
    let (mut sum, mut n) = (0.0, 0usize);
    for i in 0..ps.x.len() {
        let (dx, dy, dz) = (ps.x[i] - cx, ps.y[i] - cy, ps.dz(i, cz));
        let ball = dx * dx + dy * dy + dz * dz < r2;
        // The distance from the face's plane, and the squared offset within it.
        let (normal, in_face2) = match face {
            WallFace::Line(tx, ty) => {
                let along = dx * tx + dy * ty;
                ((dx * ty - dy * tx).abs(), along * along + dz * dz)
            }
            WallFace::AcrossZ => (dz.abs(), dx * dx + dy * dy),
            WallFace::Plane(n) => {
                let d = dx * n[0] + dy * n[1] + dz * n[2];
                (d.abs(), (dx * dx + dy * dy + dz * dz - d * d).max(0.0))
            }
        };
        let on_face = in_face2 < r2;
        let inside = match on {
            ProbeOn::Particles => matches!(ps.kind[i], Kind::Fluid | Kind::Wall) && ball,
            ProbeOn::Fluid => ps.kind[i] == Kind::Fluid && ball,
            ProbeOn::Wall => ps.kind[i] == Kind::Wall && normal < ps.l0 && on_face,
            ProbeOn::Wall2 => {
                ps.kind[i] == Kind::Wall && normal >= ps.l0 && normal < 2.0 * ps.l0 && on_face
            }
        };
        if inside && !(skip_surface && ps.on_surface(i)) {
            sum += ps.p[i];
            n += 1;
        }
    }
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

/// Force per unit width (N/m) on the wall segment `w`: `sum P_i l0` over the first-layer
/// wall particles behind it (see the module notes). Returns the force and the number of
/// particles integrated.
///
/// In 3D the strip `z0 <= z < z1` of the face (both given: the monitor fills in the
/// defaults), per metre of its width.
pub fn wall_force(ps: Particles, w: &WallLoadSpec) -> (f64, usize) {
    let (tx, ty) = (w.x1 - w.x0, w.y1 - w.y0);
    let len = tx.hypot(ty);
    let (tx, ty) = (tx / len, ty / len);
    let (z0, z1) = (w.z0.unwrap_or(0.0), w.z1.unwrap_or(0.0));
    let deep = !ps.z.is_empty();
    let share = if deep { ps.l0 / (z1 - z0) } else { 1.0 };
    let (mut f, mut n) = (0.0, 0usize);
    for i in 0..ps.x.len() {
        if ps.kind[i] != Kind::Wall {
            continue;
        }
        let (rx, ry) = (ps.x[i] - w.x0, ps.y[i] - w.y0);
        let s = rx * tx + ry * ty;
        let d = (rx * ty - ry * tx).abs();
        let in_strip = !deep || (ps.z[i] >= z0 && ps.z[i] < z1);
        if d < ps.l0 && s >= 0.0 && s < len && in_strip {
            f += ps.p[i] * ps.l0 * share;
            n += 1;
        }
    }
    (f, n)
}

/// Water depths (m) at `x`: `[h, h_bed]`. `h` is the fluid particles in the strip
/// `|x_i - x| < 2 l0` times `l0^2` over the strip width `4 l0`; in 3D at `(x, z)`, those
/// in the square column `|x_i - x|, |z_i - z| < 2 l0` times `l0^3` over its section
/// `(4 l0)^2`. A column that reaches past a mirror plane across the depth at one of
/// `mirrors` (its z) counts there the particles' images, `z' = 2 z_m - z_i`, as eq. (16)
/// mirrors them. `h_bed` counts only the fluid that stands on the bed.
///
/// Standing on the bed: the column is cut into layers `l0` thick (`floor(y / l0)`); a
/// layer is ground when a wall or dummy particle of the column is in it, or below the
/// tank floor (`y < 0`); a layer with fluid counts when it or the layer under it is
/// ground or counts. Water connected to the floor or to a solid's top counts; spray or
/// a jet crossing the column above a dry bed, with an empty layer under it, does not.
pub fn gauge_depths(ps: Particles, x: f64, z: f64, mirrors: &[f64]) -> [f64; 2] {
    let half = 2.0 * ps.l0;
    let deep = !ps.z.is_empty();
    // Each particle in the column once for itself and once for each image in it.
    let copies = |i: usize| {
        if (ps.x[i] - x).abs() >= half {
            return 0;
        }
        if !deep {
            return 1;
        }
        let zi = ps.z[i];
        let own = usize::from((zi - z).abs() < half);
        own + (mirrors.iter())
            .filter(|&&m| (2.0 * m - zi - z).abs() < half)
            .count()
    };
    let layer = |i: usize| ((ps.y[i] / ps.l0).floor().max(-1.0) + 1.0) as usize;
    // Per layer (index 0: below the floor): fluid particles, and whether it is ground.
    let (mut fluid, mut ground) = (Vec::<usize>::new(), vec![true]);
    for i in 0..ps.x.len() {
        let solid = matches!(ps.kind[i], Kind::Wall | Kind::Dummy);
        if ps.kind[i] != Kind::Fluid && !solid {
            continue;
        }
        let c = copies(i);
        if c == 0 {
            continue;
        }
        let k = layer(i);
        if k >= fluid.len() {
            fluid.resize(k + 1, 0);
            ground.resize(k + 1, false);
        }
        if solid {
            ground[k] = true;
        } else {
            fluid[k] += c;
        }
    }
    let (mut all, mut bed, mut below) = (0, 0, true);
    for (k, &n) in fluid.iter().enumerate() {
        let counts = n > 0 && (below || ground[k]);
        all += n;
        if counts {
            bed += n;
        }
        below = counts || ground[k];
    }
    let per = if deep { ps.l0 / (2.0 * half) } else { 1.0 };
    [all, bed].map(|c| c as f64 * ps.l0 * ps.l0 / (2.0 * half) * per)
}

#[cfg(test)]
#[path = "probes_tests.rs"]
mod tests;
