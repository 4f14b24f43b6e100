//! Builders of the initial particle arrangement: fluid blocks on the square lattice and
//! a tank of wall and dummy layers (section 3.5, Fig. 6).
//!
//! Builders write into a sink `FnMut(Kind, x, y) -> Result<(), Error>`, so the same
//! code counts the particles of a case before any buffer exists and then fills the
//! solver ([`crate::Solver::add`]).

use crate::error::Error;
use crate::particles::Kind;
use crate::real::Real;

/// Number of lattice points of spacing `l0` across `length` (rounded to nearest).
pub fn lattice_count(length: Real, l0: Real) -> usize {
    let n = crate::real::round(length / l0);
    if n > 0.0 {
        n as usize
    } else {
        0
    }
}

/// Fluid particles filling the rectangle `[x0, x0+width] x [y0, y0+height]`, one per
/// lattice cell, at the cell centres `(x0 + (i+1/2) l0, y0 + (j+1/2) l0)`; rows from the
/// bottom.
pub fn fluid_block(
    x0: Real,
    y0: Real,
    width: Real,
    height: Real,
    l0: Real,
    sink: &mut impl FnMut(Kind, Real, Real) -> Result<(), Error>,
) -> Result<(), Error> {
    let nx = lattice_count(width, l0);
    let ny = lattice_count(height, l0);
    for j in 0..ny {
        for i in 0..nx {
            sink(
                Kind::Fluid,
                x0 + (i as Real + 0.5) * l0,
                y0 + (j as Real + 0.5) * l0,
            )?;
        }
    }
    Ok(())
}

/// Layers of wall and dummy particles around a tank with inner region
/// `[0, width] x [0, height]`, open at the top.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TankLayers {
    /// Layers of wall particles (PPE unknowns) next to the fluid.
    pub wall: usize,
    /// Layers of dummy particles behind them.
    pub dummy: usize,
}

impl TankLayers {
    /// `wall` wall layers plus enough dummy layers that the wall reaches `reach` (the
    /// largest kernel radius) beyond the fluid: `wall + dummy = ceil(reach / l0)`.
    pub fn filling(wall: usize, reach: Real, l0: Real) -> Self {
        let total = crate::real::ceil(reach / l0 - crate::real::slack(1e-9)) as usize;
        TankLayers {
            wall,
            dummy: total.saturating_sub(wall),
        }
    }

    /// All layers.
    pub fn total(&self) -> usize {
        self.wall + self.dummy
    }

    /// The kind of layer `layer` (0 next to the fluid).
    pub fn kind(&self, layer: usize) -> Kind {
        if layer < self.wall {
            Kind::Wall
        } else {
            Kind::Dummy
        }
    }
}

/// The walls of an open tank with inner region `[0, width] x [0, height]`: a floor and a
/// left and right wall of `layers` lattice rows each, corners filled. Layer `k` lies at
/// `(k + 1/2) l0` outside the fluid region, so a fluid particle at `l0/2` from the wall
/// sees wall particles at `l0`, `2 l0`, ... like lattice neighbours.
pub fn tank(
    width: Real,
    height: Real,
    l0: Real,
    layers: TankLayers,
    sink: &mut impl FnMut(Kind, Real, Real) -> Result<(), Error>,
) -> Result<(), Error> {
    let nx = lattice_count(width, l0);
    let ny = lattice_count(height, l0);
    let nl = layers.total();
    // Floor, including the corners: columns -nl..nx+nl, rows -1..-nl.
    for k in 0..nl {
        let y = -(k as Real + 0.5) * l0;
        for i in 0..nx + 2 * nl {
            let x = (i as Real - nl as Real + 0.5) * l0;
            let layer = if i < nl {
                core::cmp::max(k, nl - 1 - i)
            } else if i >= nx + nl {
                core::cmp::max(k, i - nx - nl)
            } else {
                k
            };
            sink(layers.kind(layer), x, y)?;
        }
    }
    // Side walls above the floor.
    for j in 0..ny {
        let y = (j as Real + 0.5) * l0;
        for k in 0..nl {
            sink(layers.kind(k), -(k as Real + 0.5) * l0, y)?;
            sink(layers.kind(k), width + (k as Real + 0.5) * l0, y)?;
        }
    }
    Ok(())
}

/// A vertical wall of `layers` rows with its fluid-side face at `x_face`, from `y0` to
/// `y0 + height`, extending towards `+x` when `towards_positive` (fluid on its left).
pub fn vertical_wall(
    x_face: Real,
    y0: Real,
    height: Real,
    l0: Real,
    layers: TankLayers,
    towards_positive: bool,
    sink: &mut impl FnMut(Kind, Real, Real) -> Result<(), Error>,
) -> Result<(), Error> {
    let ny = lattice_count(height, l0);
    let sign = if towards_positive { 1.0 } else { -1.0 };
    for j in 0..ny {
        let y = y0 + (j as Real + 0.5) * l0;
        for k in 0..layers.total() {
            sink(layers.kind(k), x_face + sign * (k as Real + 0.5) * l0, y)?;
        }
    }
    Ok(())
}

/// The dry dam break of Fig. 6: a tank `tank_width` x `tank_height` with a fluid column
/// `column_width` x `column_height` against its left wall.
#[allow(clippy::too_many_arguments)]
pub fn dam_break(
    column_width: Real,
    column_height: Real,
    tank_width: Real,
    tank_height: Real,
    l0: Real,
    layers: TankLayers,
    sink: &mut impl FnMut(Kind, Real, Real) -> Result<(), Error>,
) -> Result<(), Error> {
    fluid_block(0.0, 0.0, column_width, column_height, l0, sink)?;
    tank(tank_width, tank_height, l0, layers, sink)
}
