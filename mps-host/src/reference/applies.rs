//! Which bundled references a run's case can be compared with, and why the others
//! cannot: `mps compare` and `mps compare-zhou` refuse a reference that does not apply,
//! and `mps plot` draws only those that do.
//!
//! - Koshizuka & Oka (1996) and Martin & Moyce (1952): one dry column of `H/L = 2`
//!   (Martin & Moyce's `n^2 = 2`) against the back wall.
//! - Stoker (1957): a column released over a wet bed (`geometry.bed_depth > 0`).
//! - Zhou et al. (1999) and Abdolmaleki et al. (2004): the MARIN tank, a column of
//!   1.2 m x 0.6 m in a tank 3.22 m long, with the sensor `P2` and the gauges `H1`, `H2`.
//! - Kleefsman et al. (2005), SPHERIC Test 2: the same tank with a column of
//!   1.228 m x 0.55 m and the box obstacle, with the gauges `H1`-`H4`.
//!
//! The first three are for a tank without solids (`geometry.obstacles`,
//! `geometry.polygons`); the last needs its box.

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
    /// SPHERIC Test 2's heights H1-H4.
    pub kleefsman: Verdict,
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
                kleefsman: Err(why.into()),
            };
        };
        let clear = |v: Verdict| {
            match v {
            Ok(_) if c.has_solids() => Err(
                "it is for a tank without solids; this case has `geometry.obstacles` or `geometry.polygons`"
                    .into(),
            ),
            v => v,
        }
        };
        Applicable {
            dry_column: clear(dry_column(c)),
            stoker: clear(stoker(c)),
            zhou: clear(zhou(c)),
            kleefsman: kleefsman(c),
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
            ("Kleefsman et al. (2005), SPHERIC Test 2", &self.kleefsman),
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

/// Whether `c` is the MARIN tank (3.22 m, dry floor) with a first column of about
/// `width` x `height` (to a relative `tol`).
fn marin_column(c: &Case, (width, height): (f64, f64), tol: f64) -> bool {
    let g = &c.geometry;
    let col = &g.columns[0];
    near(g.tank_width, 3.22, 0.01)
        && near(col.width, width, tol)
        && near(col.height, height, tol)
        && g.bed_depth == 0.0
}

fn zhou(c: &Case) -> Verdict {
    let g = &c.geometry;
    let col = &g.columns[0];
    if !marin_column(c, (1.2, 0.6), 0.01) {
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

/// The upstream face of SPHERIC Test 2's box, from the back wall of the reservoir (m):
/// 3.22 m - 0.8245 m in the experiment's frame.
pub const KLEEFSMAN_BOX_FACE: f64 = 2.3955;

fn kleefsman(c: &Case) -> Verdict {
    let g = &c.geometry;
    let tank = marin_column(c, (1.228, 0.55), 0.02);
    let boxed = g.obstacles.len() == 1
        && g.polygons.is_empty()
        && (g.obstacles[0].x - KLEEFSMAN_BOX_FACE).abs() <= g.l0
        && near(g.obstacles[0].width, 0.161, 0.05)
        && near(g.obstacles[0].height, 0.161, 0.05);
    // In 3D the tank is 1.0 m wide and the box 0.403 m of it, in the middle; with a
    // plane of symmetry at z = depth, the case is the half of a tank twice as deep and
    // a box that reaches the plane the half of one twice as long across.
    let across = !boxed || !c.is_3d() || {
        let [z0, mut z1] = c.z_range(g.obstacles[0].z, g.obstacles[0].depth);
        let mut depth = c.tank_depth();
        if c.mirror_sides() == [false, true] {
            if z1 >= depth - g.l0 {
                z1 = 2.0 * depth - z0;
            }
            depth *= 2.0;
        }
        near(depth, 1.0, 0.02) && near(z1 - z0, 0.403, 0.05) && (z0 + z1 - 1.0).abs() <= g.l0
    };
    if !tank || !boxed || !across {
        return Err(format!(
            "it is for the MARIN tank of 3.22 m with a 1.228 m x 0.55 m column and one 0.161 m box whose upstream face is at x = {KLEEFSMAN_BOX_FACE} m (`mps cases --show kleefsman_2005`)"
        ));
    }
    let missing: Vec<&str> = super::kleefsman::GAUGES
        .into_iter()
        .filter(|n| !c.gauges.iter().any(|h| h.name == *n))
        .collect();
    if !missing.is_empty() {
        return Err(format!("the case has no gauge {}", missing.join(", ")));
    }
    let off_line = c
        .gauges
        .iter()
        .any(|h| h.z.is_some_and(|z| (z - 0.5).abs() > g.l0));
    if off_line {
        return Err(
            "its gauges are not on the tank's centre line (z = 0.5 m), where H1-H4 were measured"
                .into(),
        );
    }
    if c.is_3d() {
        return Ok("the heights H1-H4 against the measurement, in the experiment's 3D tank".into());
    }
    Ok("the heights H1-H4 against the measurement; in 2D the box spans the tank, so only the flow before the surge reaches it is the experiment's".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn k_case_obstacle() -> Vec<crate::case::ObstacleSpec> {
        Case::load("kleefsman_2005_2d").unwrap().geometry.obstacles
    }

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
        assert!(z.kleefsman.is_err());
        let k = bundled("kleefsman_2005_2d");
        assert!(k.dry_column.is_err() && k.stoker.is_err() && k.zhou.is_err());
        assert!(k.kleefsman.is_ok());
        // The 3D tank's half, with a plane of symmetry on its centre line.
        let half = Case::load("kleefsman_2005_half").unwrap();
        assert!(Applicable::of(Some(&half)).kleefsman.is_ok());
        let mut off = half.clone();
        off.geometry.side_walls = crate::case::SideWalls::Particles;
        assert!(Applicable::of(Some(&off)).kleefsman.is_err());
        let mut boxed = Case::load("dam_break_dry").unwrap();
        boxed.geometry.obstacles = k_case_obstacle();
        let b = Applicable::of(Some(&boxed));
        assert!(b.dry_column.unwrap_err().contains("without solids"));
        let none = Applicable::of(None);
        assert!(none.dry_column.is_err() && none.stoker.is_err() && none.zhou.is_err());
    }
}
