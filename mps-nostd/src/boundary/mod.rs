//! Walls beyond the fixed wall and dummy particles of Case01: prescribed motion of wall
//! particles and mirror walls (the moving gate of section 4.1, [`motion`]) and the
//! mirror ("moving boundary") walls of eq. (16), the paper's Case02 ([`mirror`]), and
//! the fluid particles put back across them ([`put_back`]).

pub mod mirror;
pub mod motion;
pub mod put_back;
