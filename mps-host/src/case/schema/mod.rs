//! The case-file schema: every table and key of a case (documented key by key in
//! `cases/README.md`), as serde types. Every string choice is an enum with its TOML
//! spelling; every default is read from the core's [`Params::water`] where the core has
//! the parameter, so each default is written once.

use mps_nostd::Params;
use serde::{Deserialize, Serialize};

mod columns;
mod fluid;
mod gate;
mod gauge;
mod geometry;
mod model;
mod obstacle;
mod output;
mod polygon;
mod probe;
mod solid_load;
mod solver;
mod surface;
mod time;
mod wall_load;

pub use columns::ColumnSpec;
pub use fluid::FluidSpec;
pub use gate::GateSpec;
pub use gauge::GaugeSpec;
pub use geometry::{GeometrySpec, SideWalls};
pub use model::*;
pub use obstacle::ObstacleSpec;
pub use output::OutputSpec;
pub(crate) use polygon::check_polygon;
pub use polygon::{PolygonSpec, MAX_VERTICES};
pub use probe::{ProbeOn, ProbeSpec};
pub use solid_load::SolidLoadSpec;
pub use solver::SolverSpec;
pub use surface::SurfaceSpec;
pub use time::TimeSpec;
pub use wall_load::WallLoadSpec;

/// The core's defaults (the paper's settings for water): what every default below
/// that the core knows is taken from.
fn core() -> Params {
    Params::water(1.0, 1.0, [0.0, 0.0], [1.0, 1.0])
}

/// A whole case file.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Short name (used in summaries and as the default output folder's name).
    pub name: String,
    /// One line on what the case is.
    #[serde(default)]
    pub description: String,
    /// Tank, columns, spacing.
    pub geometry: GeometrySpec,
    /// Fluid properties.
    #[serde(default)]
    pub fluid: FluidSpec,
    /// Model choices.
    #[serde(default)]
    pub model: ModelSpec,
    /// Time stepping and output times.
    pub time: TimeSpec,
    /// PPE solver settings.
    #[serde(default)]
    pub solver: SolverSpec,
    /// What the snapshots are written as.
    #[serde(default)]
    pub output: OutputSpec,
    /// Pressure probes (`[[probe]]`), sampled every step into `probes.csv`.
    #[serde(default, rename = "probe", skip_serializing_if = "Vec::is_empty")]
    pub probes: Vec<ProbeSpec>,
    /// Wall segments whose force and impulse per unit width go to `probes.csv`.
    #[serde(default, rename = "wall_load", skip_serializing_if = "Vec::is_empty")]
    pub wall_loads: Vec<WallLoadSpec>,
    /// Solids whose force from the water goes to `probes.csv` (`[[solid_load]]`).
    #[serde(default, rename = "solid_load", skip_serializing_if = "Vec::is_empty")]
    pub solid_loads: Vec<SolidLoadSpec>,
    /// Water-depth gauges (`[[gauge]]`), sampled into `probes.csv`.
    #[serde(default, rename = "gauge", skip_serializing_if = "Vec::is_empty")]
    pub gauges: Vec<GaugeSpec>,
}
