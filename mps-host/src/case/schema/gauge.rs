//! `[[gauge]]`: a water-depth gauge ([`crate::measure::probes`]).

use serde::{Deserialize, Serialize};

/// `[[gauge]]`: a water-depth gauge at a fixed x (and z in 3D).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GaugeSpec {
    /// Column name in `probes.csv` (`h_<name>`, m).
    pub name: String,
    /// Position (m) from the back wall.
    pub x: f64,
    /// Position across the tank (m): 3D cases only, and required there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
}
