//! `[geometry]`: the tank, the spacing and what stands in it.

use super::{ColumnSpec, GateSpec};
use super::{ObstacleSpec, PolygonSpec};
use serde::{Deserialize, Serialize};

/// `[geometry]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySpec {
    /// Particle spacing `l0` (m).
    pub l0: f64,
    /// Inner tank length (m); the back wall is at x = 0.
    pub tank_width: f64,
    /// Height of the tank walls (m); the top is open.
    pub tank_height: f64,
    /// Inner tank extent across the flow (m, z from 0): given, the case is 3D (`y` stays
    /// vertical); absent, it is a 2D section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tank_depth: Option<f64>,
    /// Layers of wall particles (PPE unknowns); dummy layers are added to fill the
    /// largest kernel radius.
    #[serde(default = "default_wall_layers")]
    pub wall_layers: usize,
    /// Water blocks.
    pub columns: Vec<ColumnSpec>,
    /// Reference width L for the front (m); defaults to the first column's width.
    #[serde(default)]
    pub reference_width: Option<f64>,
    /// A `.prof` file (see [`crate::output::prof`]) whose particles, with their
    /// velocities, start the run instead of the columns and the tank built from this
    /// table (which then only give L, H0 and the grid domain). A relative path is
    /// relative to the case file; [`Case::load`](crate::case::Case::load) makes it absolute.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<String>,
    /// Depth of a water layer on the floor downstream (m): from the gate's downstream
    /// face (or, without a gate, the right edge of the first column) to the far wall.
    /// 0: dry floor.
    #[serde(default)]
    pub bed_depth: f64,
    /// A moving gate holding the column (section 4.1, Fig. 8).
    #[serde(default)]
    pub gate: Option<GateSpec>,
    /// Solid rectangles in the tank ([`ObstacleSpec`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ObstacleSpec>,
    /// Solid polygons in the tank: sloped beds, walls of any shape ([`PolygonSpec`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub polygons: Vec<PolygonSpec>,
    /// 3D only: solids bounded by the closed surface of an STL file ([`crate::case::surfaces`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub surfaces: Vec<super::SurfaceSpec>,
    /// 3D only: the tank's walls at z = 0 and z = `tank_depth`.
    #[serde(default, skip_serializing_if = "SideWalls::is_particles")]
    pub side_walls: SideWalls,
}

fn default_wall_layers() -> usize {
    2
}

/// `geometry.side_walls` (3D only): what the tank's walls across the depth are.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum SideWalls {
    /// `"particles"`: wall and dummy particles, as the floor and end walls (the default).
    #[default]
    Particles,
    /// `"mirror"`: the mirror planes of eq. (16) (`mps_nostd::Across`), free slip or
    /// no slip as `model.wall`: the side walls of a narrow tank without their drag, or
    /// planes of symmetry.
    Mirror,
    /// `"symmetry"`: particles at z = 0 and a mirror plane at z = depth, a plane of
    /// symmetry: the case is the half of a tank twice as deep whose flow is symmetric
    /// about its centre plane, run at half the particles.
    Symmetry,
}

impl SideWalls {
    /// Whether this is the default, [`SideWalls::Particles`].
    pub fn is_particles(&self) -> bool {
        *self == SideWalls::Particles
    }

    /// The value as the case file spells it.
    pub fn name(&self) -> &'static str {
        match self {
            SideWalls::Particles => "particles",
            SideWalls::Mirror => "mirror",
            SideWalls::Symmetry => "symmetry",
        }
    }
}
