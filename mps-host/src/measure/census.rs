//! Where the fluid is: the census of fluid particles in and out of the tank, and the
//! check that no fluid particle went through a wall.

use crate::case::Case;
use mps_nostd::{Kind, Solver};

/// Where the fluid particles are: inside the tank (between the walls, above the floor,
/// to within half a spacing), elsewhere in the domain, or retired after leaving it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct FluidCensus {
    /// Fluid particles inside the tank.
    pub in_tank: usize,
    /// Fluid particles outside the tank but inside the grid domain (over a wall's rim,
    /// or through a wall).
    pub outside_tank: usize,
    /// Fluid particles that left the grid domain (frozen and counted by the core).
    pub retired: usize,
}

/// Counts the fluid particles of `s` in the tank `[0, width] x [0, inf)` (and
/// `[0, depth]` across in 3D).
pub fn census<const D: usize>(s: &Solver<D>, width: f64, depth: f64) -> FluidCensus {
    let h = 0.5 * s.params().l0;
    let mut c = FluidCensus {
        retired: s.retired(),
        ..FluidCensus::default()
    };
    for i in 0..s.len() {
        if s.kind(i) == Kind::Fluid {
            let (x, y) = (s.x()[i], s.y()[i]);
            let across = D == 2 || (s.z()[i] > -h && s.z()[i] < depth + h);
            if x > -h && x < width + h && y > -h && across {
                c.in_tank += 1;
            } else {
                c.outside_tank += 1;
            }
        }
    }
    c
}

/// A fluid particle that went through a wall of the tank of `case`: inside one of its
/// walls, that is below the rim, more than one spacing beyond an inner face (the centre
/// line of the first wall row is half a spacing beyond it) and within the walls' outer
/// faces. Leaving over the rim is not this: such particles fly on, may fall past the
/// outside of a wall, and are retired (counted) when they leave the grid domain. A
/// particle that goes through moves at most a fraction of a spacing a step (the
/// Courant limit), so it is found inside the wall, which is several spacings thick.
/// Returns a message naming the particle, the quantity (position) and the wall.
pub fn escaped<const D: usize>(s: &Solver<D>, case: &Case) -> Option<String> {
    let l0 = s.params().l0;
    let (w, h) = (case.geometry.tank_width, case.geometry.tank_height);
    let depth = case.tank_depth_on_lattice();
    let outer = case.layers().total() as f64 * l0;
    for i in 0..s.len() {
        if s.kind(i) != Kind::Fluid {
            continue;
        }
        let (x, y) = (s.x()[i], s.y()[i]);
        let z = if D == 3 { s.z()[i] } else { 0.0 };
        let in_walls = y > -outer
            && y < h
            && x > -outer
            && x < w + outer
            && (D == 2 || (z > -outer && z < depth + outer));
        if !in_walls {
            continue;
        }
        let wall = if y < -l0 {
            "floor"
        } else if x < -l0 {
            "back wall (x = 0)"
        } else if x > w + l0 {
            "far wall"
        } else if D == 3 && (z < -l0 || z > depth + l0) {
            "side wall (z = 0 or z = tank_depth)"
        } else {
            continue;
        };
        return Some(format!(
            "fluid particle {i} went through the {wall}: position ({x:.6}, {y:.6}, {z:.6}) m, tank [0, {w}] x [0, {h}] m (x, y)"
        ));
    }
    None
}
