//! The pressure Poisson equation, eq. (12): which particles are unknowns (the free
//! surface of eq. 17, [`surface`]), the source term ([`source`]), the matrix of the
//! Laplacian model eq. (9) ([`assembly`], its pair weight [`laplacian`]), the groups of unknowns without a free
//! surface ([`pinning`]) and the pressure of wall and dummy particles ([`walls`]). The
//! system is solved by [`crate::linalg::cg`].

pub mod assembly;
pub mod laplacian;
pub mod pinning;
pub mod source;
pub mod surface;
pub mod walls;
