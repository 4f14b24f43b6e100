//! Prescribed wall motion: the moving gate of the paper's wet dam break (section 4.1,
//! Fig. 8: a vertical wall lifted by 2L over 0.2 s).
//!
//! A motion is a constant-velocity translation between two times, after which the
//! moving walls are held in place or removed from the domain. Wall and dummy particles
//! join a motion group with [`crate::Solver::add_in_motion`]; the group id lives in bits
//! of the particle's flag word ([`crate::particles::flags::group_of`]), so moving walls
//! cost no memory. Mirror walls of eq. (16) ([`crate::boundary::mirror`]) follow a
//! motion through [`Motion::offset`].
//!
//! The velocity a moving wall particle carries during a step is its displacement over
//! the step divided by `dt`; it enters the viscous term of eq. (2) (no-slip against the
//! moving wall), the PPE of eq. (12) through the particle's position, and the collision
//! model, like the velocity of any wall particle.

use crate::real::Real;
/// Largest number of motion groups.
pub const MAX_MOTIONS: usize = 4;

/// What the walls of a motion do once it has ended.
///
/// `geometry.gate.after` in a case file: `"hold"` or `"remove"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize, serde::Serialize),
    serde(rename_all = "kebab-case")
)]
pub enum AfterMotion {
    /// Stay where the motion left them, at rest (the default).
    #[default]
    Hold,
    /// Leave the domain: their particles are retired (and counted as removed walls),
    /// mirror walls following the motion stop acting.
    Remove,
}

/// A constant-velocity translation of a group of walls between `start` and `end`
/// (the gate of section 4.1).
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Time the motion begins (s).
    pub start: Real,
    /// Time it ends (s), `>= start`.
    pub end: Real,
    /// Velocity during the motion (m/s).
    pub velocity: [Real; 2],
    /// What happens after `end`.
    pub after: AfterMotion,
}

impl Motion {
    /// Displacement of the walls between times `t0 <= t1`: the velocity times the part
    /// of `[t0, t1]` that lies inside `[start, end]`.
    pub fn displacement(&self, t0: Real, t1: Real) -> [Real; 2] {
        let a = if t0 > self.start { t0 } else { self.start };
        let b = if t1 < self.end { t1 } else { self.end };
        let span = if b > a { b - a } else { 0.0 };
        [self.velocity[0] * span, self.velocity[1] * span]
    }

    /// Displacement from the initial position at time `t`.
    pub fn offset(&self, t: Real) -> [Real; 2] {
        self.displacement(self.start, t)
    }

    /// Whether the walls are gone at time `t` (after the end of a `Remove` motion).
    pub fn removed_at(&self, t: Real) -> bool {
        self.after == AfterMotion::Remove && t >= self.end
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displacement_is_clipped_to_the_motion_interval() {
        let m = Motion {
            start: 0.1,
            end: 0.3,
            velocity: [0.0, 1.5],
            after: AfterMotion::Hold,
        };
        assert_eq!(m.displacement(0.0, 0.05), [0.0, 0.0]);
        let d = m.displacement(0.0, 0.2);
        assert!(crate::real::fabs(d[1] - 0.15) < 1e-15);
        let d = m.offset(1.0);
        assert!(crate::real::fabs(d[1] - 0.3) < 1e-15);
        assert!(!m.removed_at(1.0));
        let r = Motion {
            after: AfterMotion::Remove,
            ..m
        };
        assert!(!r.removed_at(0.29) && r.removed_at(0.3));
    }
}
