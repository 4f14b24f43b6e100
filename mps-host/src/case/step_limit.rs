//! The largest time step at which the pressure field of water at rest was measured to
//! hold: `mps check` and `mps run` warn beyond it, naming `time.dt`.
//!
//! A semi-implicit scheme has a step limit of its own besides the Courant number: with
//! the flow at rest the Courant number is 0 at any step, yet the floor pressure of still
//! water swings once `dt sqrt(g / l0)` passes a bound (a gravity wave over one spacing).
//! Measured in `docs/wall-loads.md` ("Still water at any step"): the still-water scheme
//! holds the bottom row within 3 % of `rho g h` at `dt sqrt(g / l0)` = 0.057 (the 0.36 m
//! tank at 0.002 s) and 0.063 (the 0.3 m tank at 0.002 s), not at 0.086 (3.1 %) or 0.11
//! (3.5 %); the dam breaks' scheme does not hold it at any step measured there.

use super::range::num;
use super::Case;

/// The largest `dt sqrt(g / l0)` at which still water was measured to hold within 3 %
/// of hydrostatic (the still-water scheme, 0.063).
pub const STILL_WATER_STEP: f64 = 0.063;

impl Case {
    /// A warning when `time.dt` is beyond [`STILL_WATER_STEP`], `None` otherwise.
    pub fn step_note(&self) -> Option<String> {
        let (dt, l0, g) = (self.time.dt, self.geometry.l0, self.fluid.gravity);
        let s = dt * (g / l0).sqrt();
        (s > STILL_WATER_STEP).then(|| {
            format!(
                "`time.dt` = {} s is dt sqrt(g / l0) = {:.3}, above {STILL_WATER_STEP}, the \
                 largest step at which still water was measured to hold its pressure within \
                 3 % (docs/wall-loads.md, still water): at most {:.2e} s at l0 = {} m",
                num(dt),
                s,
                STILL_WATER_STEP / (g / l0).sqrt(),
                num(l0)
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::case::Case;

    #[test]
    fn the_step_note_names_the_key_beyond_the_measured_limit_only() {
        let mut c = Case::load("still_water").unwrap();
        assert_eq!(c.step_note(), None, "the bundled still water is within it");
        c.time.dt = 0.004;
        let note = c.step_note().unwrap();
        assert!(
            note.contains("`time.dt`") && note.contains("0.063"),
            "{note}"
        );
        for name in [
            "dam_break_dry",
            "zhou_1999",
            "kleefsman_2005",
            "dam_break_dry_gate",
        ] {
            assert_eq!(Case::load(name).unwrap().step_note(), None, "{name}");
        }
    }
}
