//! `[[wall_load]]`: a wall segment whose force and impulse a run integrates
//! ([`crate::measure::probes`]).

use serde::{Deserialize, Serialize};

/// `[[wall_load]]`: a segment of a wall face (in 3D a strip of the face, `z0..z1`) whose
/// force and impulse are integrated.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WallLoadSpec {
    /// Column names in `probes.csv` (`F_<name>`, N/m, and `I_<name>`, N s/m).
    pub name: String,
    /// First end x (m).
    pub x0: f64,
    /// First end y (m).
    pub y0: f64,
    /// Second end x (m).
    pub x1: f64,
    /// Second end y (m).
    pub y1: f64,
    /// 3D only: the face strip's least z (m); defaults to 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z0: Option<f64>,
    /// 3D only: the face strip's greatest z (m); defaults to the tank depth.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z1: Option<f64>,
}
