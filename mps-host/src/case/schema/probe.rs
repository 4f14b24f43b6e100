//! `[[probe]]`: a pressure probe; what it measures is in [`crate::measure::probes`].

use serde::{Deserialize, Serialize};

/// `[[probe]]`: a pressure probe averaging over a disc (see [`crate::measure::probes`]).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    /// Column name in `probes.csv` (`p_<name>`, Pa).
    pub name: String,
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Centre z (m): 3D cases only, and required there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// Averaging radius (m).
    pub radius: f64,
    /// Which particles the probe averages.
    #[serde(default, skip_serializing_if = "ProbeOn::is_default")]
    pub on: ProbeOn,
    /// Leave free-surface particles out of the mean (default `false`: they count with
    /// their `P = 0`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub skip_surface: bool,
}

/// What a `[[probe]]` averages.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ProbeOn {
    /// Every fluid and wall particle strictly within the radius of the centre.
    #[default]
    Particles,
    /// Fluid particles only, strictly within the radius.
    Fluid,
    /// The first layer of wall particles behind the tank face the centre lies on (normal
    /// distance from the face below `l0`), within the radius of the centre along the
    /// face: the wall-face pressure a flush-mounted sensor of diameter `2 radius` sees.
    Wall,
    /// Diagnostic: the second layer of wall particles (normal distance from the face in
    /// `[l0, 2 l0)`), within the radius along the face. Its pressure is a PPE unknown that
    /// keeps the first layer's neighbourhood full, not a pressure on the face.
    Wall2,
}

impl ProbeOn {
    fn is_default(&self) -> bool {
        *self == ProbeOn::Particles
    }
}
