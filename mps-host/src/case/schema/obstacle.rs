//! `[[geometry.obstacles]]`: a solid rectangle (a box in 3D) in the tank; the case's use
//! of the solids is in `case/bodies.rs`.

use serde::{Deserialize, Serialize};

/// `[[geometry.obstacles]]`: a solid rectangle in 2D, a box in 3D, standing in the tank.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Left edge (m).
    pub x: f64,
    /// Bottom edge (m).
    pub y: f64,
    /// Width (m).
    pub width: f64,
    /// Height (m).
    pub height: f64,
    /// 3D only: the face of least z (m); defaults to 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// 3D only: the extent in z (m); defaults to the tank depth from `z`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
}
