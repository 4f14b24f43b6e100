//! `[[geometry.columns]]`: the rectangles of water at the start.

use serde::{Deserialize, Serialize};

/// `[[geometry.columns]]`: a rectangle of water.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnSpec {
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
