//! `[fluid]`: density, viscosity, gravity.

use super::core;
use serde::{Deserialize, Serialize};

/// `[fluid]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct FluidSpec {
    /// Density (kg/m^3).
    pub density: f64,
    /// Kinematic viscosity (m^2/s).
    pub viscosity: f64,
    /// Gravitational acceleration, pointing down (m/s^2).
    pub gravity: f64,
}

impl Default for FluidSpec {
    fn default() -> Self {
        let p = core();
        FluidSpec {
            density: p.density,
            viscosity: p.viscosity,
            gravity: -p.gravity[1],
        }
    }
}
