//! `[output]` of a case file: the form of the particle snapshots.

use serde::{Deserialize, Serialize};

/// `[output]`: the form of the particle snapshots.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// zlib-compress the VTU data arrays (`compressor="vtkZLibDataCompressor"`, read by
    /// ParaView and VTK's own reader).
    pub compress: bool,
    /// Write `particles_NNNNNN.csv` beside each `.vtu` (`mps plot` reads either).
    pub csv_snapshots: bool,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            compress: false,
            csv_snapshots: true,
        }
    }
}
