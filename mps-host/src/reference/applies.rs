//! Which bundled references a run's case can be compared with, and why the others
//! cannot: `mps compare` and `mps compare-zhou` refuse a reference that does not apply,
//! and `mps plot` draws only those that do.
//!
//! - Koshizuka & Oka (1996) and Martin & Moyce (1952): one dry column of `H/L = 2`
//!   (Martin & Moyce's `n^2 = 2`) against the back wall.
//! - Stoker (1957): a column released over a wet bed (`geometry.bed_depth > 0`).
//! - Zhou et al. (1999) and Abdolmaleki et al. (2004): the MARIN tank, a column of
//!   1.2 m x 0.6 m in a tank 3.22 m long, with the sensor `P2` and the gauges `H1`, `H2`.

use crate::case::Case;

/// `Ok(what applies)` or `Err(why it does not)`.
pub type Verdict = Result<String, String>;

/// The verdict on each reference for one case.
#[derive(Clone, Debug, PartialEq)]
pub struct Applicable {
    /// Koshizuka & Oka's MPS front and Martin & Moyce's Tables 2 and 6.
    pub dry_column: Verdict,
    /// Stoker's bore speed.
    pub stoker: Verdict,
    /// Zhou's P2 pressure and H1/H2 depths, the VOF reference.
    pub zhou: Verdict,
}

/// `a` within a relative `tol` of `b`.
fn near(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs()
}

impl Applicable {
    /// The verdicts for `case`; without a case (no `summary.json`) nothing is known
    /// to apply.
    pub fn of(case: Option<&Case>) -> Self {
        let Some(c) = case else {
            let why = "the run's case is unknown (no readable summary.json in the folder)";
            return Applicable {
                dry_column: Err(why.into()),
                stoker: Err(why.into()),
                zhou: Err(why.into()),
            };
        };
        Applicable {
            dry_column: dry_column(c),
            stoker: stoker(c),
            zhou: zhou(c),
        }
    }

    /// The lines `mps compare` prints first: what applies, what does not and why.
    pub fn report(&self) -> String {
        let mut out = String::new();
        for (name, v) in [
            (
                "Koshizuka & Oka (1996), Martin & Moyce (1952)",
                &self.dry_column,
            ),
            ("Stoker (1957)", &self.stoker),
            ("Zhou et al. (1999), Abdolmaleki et al. (2004)", &self.zhou),
        ] {
            match v {
                Ok(what) => out.push_str(&format!("applies: {name}: {what}\n")),
                Err(why) => out.push_str(&format!("does not apply: {name}: {why}\n")),
            }
        }
        out
    }
}

fn ratio(c: &Case) -> f64 {
    c.reference_height() / c.reference_width()
}

fn dry_column(c: &Case) -> Verdict {
    let g = &c.geometry;
    if g.bed_depth > 0.0 {
        return Err(format!(
            "they are for a dry floor; this case has a {} m wet bed (Stoker applies)",
            g.bed_depth
        ));
    }
    let col = &g.columns[0];
    if g.columns.len() != 1 || col.x > 1e-9 || col.y > 1e-9 {
        return Err("they are for one column against the back wall on the floor".into());
    }
    let r = ratio(c);
    if !near(r, 2.0, 0.02) {
        return Err(format!(
            "they are for a column of H/L = 2 (Martin & Moyce's n^2 = 2); this one has H/L = {r:.3}"
        ));
    }
    let release = if g.gate.is_some() {
        " (both are instant releases; the gate's lift delays this run)"
    } else {
        ""
    };
    Ok(format!(
        "front Z/L(T) and back-wall height H/H0(T) of a dry column of H/L = {r:.3}{release}"
    ))
}

fn stoker(c: &Case) -> Verdict {
    let bed = c.geometry.bed_depth;
    if bed <= 0.0 {
        return Err("it is the bore over a wet bed; this case has a dry floor".into());
    }
    Ok(format!(
        "the bore speed of H = {} m over a {bed} m bed, in the window where the solution holds",
        c.reference_height()
    ))
}

fn zhou(c: &Case) -> Verdict {
    let g = &c.geometry;
    let col = &g.columns[0];
    let marin = near(g.tank_width, 3.22, 0.01)
        && near(col.width, 1.2, 0.01)
        && near(col.height, 0.6, 0.01)
        && g.bed_depth == 0.0;
    if !marin {
        return Err(format!(
            "they are for the MARIN tank (column 1.2 m x 0.6 m, tank 3.22 m, dry floor); this case has a {} m x {} m column in a {} m tank",
            col.width, col.height, g.tank_width
        ));
    }
    let has =
        |n: &str| c.probes.iter().any(|p| p.name == n) || c.gauges.iter().any(|h| h.name == n);
    let missing: Vec<&str> = ["P2", "H1", "H2"].into_iter().filter(|n| !has(n)).collect();
    if !missing.is_empty() {
        return Err(format!(
            "the case has no {} (a probe P2 and gauges H1, H2 as in `mps cases --show zhou_1999`)",
            missing.join(", ")
        ));
    }
    Ok(
        "P2 pressure and H1, H2 depths against the measurement; P2 against the VOF reference"
            .into(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bundled(name: &str) -> Applicable {
        Applicable::of(Some(&Case::load(name).unwrap()))
    }

    #[test]
    fn each_bundled_case_gets_its_references_and_no_other() {
        for name in [
            "dam_break_dry",
            "dam_break_dry_gate",
            "dam_break_dry_mirror",
        ] {
            let a = bundled(name);
            assert!(
                a.dry_column.is_ok() && a.stoker.is_err() && a.zhou.is_err(),
                "{name}"
            );
        }
        for name in ["dam_break_wet", "dam_break_wet_janosi"] {
            let a = bundled(name);
            assert!(
                a.dry_column.is_err() && a.stoker.is_ok() && a.zhou.is_err(),
                "{name}"
            );
        }
        let z = bundled("zhou_1999");
        assert!(z.dry_column.is_err() && z.stoker.is_err() && z.zhou.is_ok());
        assert!(z.dry_column.unwrap_err().contains("H/L = 0.500"));
        let none = Applicable::of(None);
        assert!(none.dry_column.is_err() && none.stoker.is_err() && none.zhou.is_err());
    }
}
