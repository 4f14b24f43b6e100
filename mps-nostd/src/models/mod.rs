//! The particle interaction models of MPS, one operator per file, each with its part of
//! the mirror walls of eq. (16) ([`crate::boundary::mirror`]) beside it:
//!
//! | paper | module |
//! |---|---|
//! | kernel, eq. (3); `n0`, `lambda`, eq. (10) | [`kernel`] |
//! | number density, eq. (5) | [`number_density`] |
//! | gradient, eq. (4), with `P_min` of Koshizuka & Oka (1996) | [`gradient`] |
//! | divergence (Koshizuka & Oka 1996), for the mixed PPE source | [`divergence`] |
//! | Laplacian, eq. (9), of the velocity (the viscous term of eq. 2) | [`laplacian`] |
//! | collision (Koshizuka et al. 1998) | [`collision`] |
//! | sub-particle-scale eddy viscosity (Gotoh et al. 2001) | [`turbulence`] |
//! | the walls' normal at a particle and the wall condition's pressure jump | [`wall_side`] |

pub mod collision;
pub mod divergence;
pub mod gradient;
pub mod kernel;
pub mod laplacian;
pub mod number_density;
pub mod stabilization;
pub mod turbulence;
pub mod wall_side;
