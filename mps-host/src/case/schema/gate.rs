//! `[geometry.gate]`: a wall lifted off the floor to release the water.

use mps_nostd::AfterMotion;
use serde::{Deserialize, Serialize};

/// `[geometry.gate]`: a vertical wall standing on the floor with its upstream face at
/// `x`, lifted by `lift` over `duration` from `start` (constant speed), then held or
/// removed.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GateSpec {
    /// Upstream (fluid-side) face (m).
    pub x: f64,
    /// Height (m); defaults to the tank height.
    #[serde(default)]
    pub height: Option<f64>,
    /// Thickness (m), rounded to whole rows of l0; defaults to
    /// `max(2 wall_layers, ceil(re_large)) l0`, so that nothing interacts through it.
    #[serde(default)]
    pub thickness: Option<f64>,
    /// How far it is lifted (m).
    pub lift: f64,
    /// When the lift begins (s).
    #[serde(default)]
    pub start: f64,
    /// How long the lift takes (s).
    pub duration: f64,
    /// What the gate does once lifted.
    #[serde(default)]
    pub after: AfterMotion,
}
