//! `[[solid_load]]`: the force of the water on one solid ([`crate::measure::solid_loads`]).

use serde::{Deserialize, Serialize};

/// `[[solid_load]]`: the force of the water on one solid of the case (an obstacle, a
/// polygon in 2D, a surface in 3D), summed over its wetted faces
/// ([`crate::measure::solid_loads`]).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SolidLoadSpec {
    /// Column names in `probes.csv`: `Fx_<name>`, `Fy_<name>` (N/m in 2D) and
    /// `Fz_<name>` (3D; N in 3D).
    pub name: String,
    /// The solid by its key: `geometry.obstacles[k]`, `geometry.polygons[k]` (2D) or
    /// `geometry.surfaces[k]` (3D).
    pub solid: String,
}
