//! `[[geometry.surfaces]]` (3D only): a solid bounded by the closed surface of an STL
//! file; reading and checking the file, and the lattice nodes inside it, are in
//! `case/surfaces.rs`.

use crate::case::surfaces::Triangle;
use mps_nostd::particles::Vec3;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// `[[geometry.surfaces]]`: a solid bounded by the closed surface of an STL file.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    /// The STL file, relative to the case file (absolute once the case is loaded).
    pub file: String,
    /// Added to every vertex (m): where the file's origin lies in the tank.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub offset: Vec3,
    /// The triangles read from `file`, moved by `offset`.
    #[serde(skip)]
    pub triangles: Vec<Triangle>,
    /// The file the triangles were read from, for the run's provenance.
    #[serde(skip)]
    pub read_from: Option<PathBuf>,
}

fn is_zero(v: &Vec3) -> bool {
    *v == [0.0; 3]
}
