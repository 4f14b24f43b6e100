//! Particles (the paper's section 3.5): their kinds, the flag word each one carries, the
//! borrowed view the models read, and the builders of the initial arrangement (the tank,
//! fluid blocks and solid bodies in 2D; boxes in 3D).

pub mod boxes;
pub mod flags;
pub mod geometry;
pub mod solids;
mod view;

pub use view::{dot, offset, Points, Vec3, View};

use crate::index::Index;

/// The kind of a particle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum Kind {
    /// Fluid particle: moves, has a pressure unknown unless on the free surface.
    Fluid = 0,
    /// Wall particle: fixed, takes part in the PPE so that fluid cannot crowd the wall.
    Wall = 1,
    /// Dummy particle inside the wall: only fills the number density of wall and
    /// near-wall particles; excluded from the PPE and the gradient (Case01).
    Dummy = 2,
    /// A particle that left the neighbour-grid domain (or a wall removed by its
    /// motion): frozen and counted.
    Retired = 3,
}

impl Kind {
    /// From the stored code; unknown codes read as `Retired`.
    #[inline]
    pub const fn from_code(code: u32) -> Self {
        match code {
            0 => Kind::Fluid,
            1 => Kind::Wall,
            2 => Kind::Dummy,
            _ => Kind::Retired,
        }
    }

    /// The code (also the `kind` column of the CSV output); the index arena stores it
    /// as an [`Index`].
    #[inline]
    pub const fn code(self) -> u32 {
        self as u32
    }
}

/// Code of [`Kind::Fluid`].
pub const FLUID: Index = Kind::Fluid as Index;
/// Code of [`Kind::Wall`].
pub const WALL: Index = Kind::Wall as Index;
/// Code of [`Kind::Dummy`].
pub const DUMMY: Index = Kind::Dummy as Index;
/// Code of [`Kind::Retired`].
pub const RETIRED: Index = Kind::Retired as Index;

/// Whether a particle of kind code `kind` carries a pressure: fluid and wall particles
/// (dummies only fill the number density in Case01).
#[inline]
pub fn has_pressure(kind: Index) -> bool {
    kind == FLUID || kind == WALL
}
