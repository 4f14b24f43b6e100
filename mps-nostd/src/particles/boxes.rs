//! Builders of the 3D arrangement on the cubic lattice: fluid boxes and an open box
//! tank of wall and dummy layers, the 3D counterparts of [`super::geometry`].
//!
//! Builders write into a sink `FnMut(Kind, [x, y, z]) -> Result<(), Error>`, so the same
//! code counts the particles of a case before any buffer exists and then fills the
//! solver ([`crate::Solver::add_at`]). y is vertical, as in 2D; z runs across the tank.

use crate::error::Error;
use crate::particles::geometry::{lattice_count, TankLayers};
use crate::particles::{Kind, Vec3};

/// Fluid particles filling the box `[min, min + size]`, one per lattice cell, at the
/// cell centres `min + (i + 1/2, j + 1/2, k + 1/2) l0`; x fastest, then y, then z.
pub fn fluid_box(
    min: Vec3,
    size: Vec3,
    l0: f64,
    sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>,
) -> Result<(), Error> {
    let [nx, ny, nz] = size.map(|s| lattice_count(s, l0));
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let p = [i, j, k].map(|c| c as f64 + 0.5);
                sink(
                    Kind::Fluid,
                    [min[0] + p[0] * l0, min[1] + p[1] * l0, min[2] + p[2] * l0],
                )?;
            }
        }
    }
    Ok(())
}

/// How far lattice index `i` lies outside `0..n`, in layers (0 inside).
fn outside(i: i64, n: i64) -> i64 {
    if i < 0 {
        -i
    } else if i >= n {
        i - n + 1
    } else {
        0
    }
}

/// The walls of an open box tank with inner region `[0, width] x [0, height] x [0,
/// depth]` (`size`): a floor and four side walls of `layers` lattice layers each, up to
/// the tank's height, edges and corners filled. A node `m` layers outside the fluid
/// region along its farthest axis (Chebyshev distance, as at the corners of the 2D
/// tank) is in layer `m - 1`: wall particles in the first `layers.wall`, dummies
/// behind. x fastest, then y, then z.
pub fn tank(
    size: Vec3,
    l0: f64,
    layers: TankLayers,
    sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>,
) -> Result<(), Error> {
    let [nx, ny, nz] = size.map(|s| lattice_count(s, l0) as i64);
    let nl = layers.total() as i64;
    for k in -nl..nz + nl {
        for j in -nl..ny {
            for i in -nl..nx + nl {
                let m = outside(i, nx).max(outside(j, ny)).max(outside(k, nz));
                if m == 0 {
                    continue;
                }
                let p = [i, j, k].map(|c| (c as f64 + 0.5) * l0);
                sink(layers.kind(m as usize - 1), p)?;
            }
        }
    }
    Ok(())
}

/// The 3D dam break: a tank of `tank` size with a fluid column of `column` size in its
/// corner at the origin (against the walls x = 0 and z = 0, across the whole depth when
/// the column is as deep as the tank).
pub fn dam_break(
    column: Vec3,
    tank_size: Vec3,
    l0: f64,
    layers: TankLayers,
    sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>,
) -> Result<(), Error> {
    fluid_box([0.0; 3], column, l0, sink)?;
    tank(tank_size, l0, layers, sink)
}
