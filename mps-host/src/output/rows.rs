//! The rows a run appends: `front.csv` (one per output interval) and `digests.csv`
//! (every `--digest-every` steps), and how they are read back.

use crate::output::csv::Table;
use anyhow::{Context, Result};
use serde::Serialize;
use std::path::Path;

/// One row of `front.csv`.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct FrontRow {
    /// Time (s).
    pub t: f64,
    /// `(t - t_release) sqrt(2g/L)`: negative while the column settles.
    #[serde(rename = "T")]
    pub t_star: f64,
    /// Front of the water (or the bore on a wet bed) over L
    /// ([`crate::measure::front::case_front`]).
    pub z_over_l: f64,
    /// Back-wall height of the water over H0.
    pub h_over_h0: f64,
    /// The furthest fluid particle over L (a diagnostic: a lone particle moves it).
    pub tip_over_l: f64,
    /// Rms fluid speed over `sqrt(g H0)`.
    pub u_rms: f64,
    /// The first column's floor pressure over hydrostatics (meaningful while it rests).
    pub floor: f64,
    /// The share of interior fluid particles at P = 0
    /// ([`crate::measure::rest::interior_zero_share`]).
    pub interior_p0: f64,
    /// CG iterations of the step.
    pub cg_iters: usize,
}

impl FrontRow {
    /// The header of `front.csv` (units in the names; the dimensionless columns say
    /// what they are divided by).
    pub const HEADER: &'static str =
        "t_s,T,Z_over_L,H_over_H0,Z_tip_over_L,u_rms_over_sqrt_gH0,p_floor_over_rho_g_h,interior_p0_share,cg_iters";

    /// The CSV line of the row, or an error naming the first non-finite column: no
    /// output holds a non-finite number.
    pub fn checked_line(&self) -> Result<String> {
        let values = [
            ("t_s", self.t),
            ("T", self.t_star),
            ("Z_over_L", self.z_over_l),
            ("H_over_H0", self.h_over_h0),
            ("Z_tip_over_L", self.tip_over_l),
            ("u_rms_over_sqrt_gH0", self.u_rms),
            ("p_floor_over_rho_g_h", self.floor),
            ("interior_p0_share", self.interior_p0),
        ];
        if let Some((name, v)) = values.iter().find(|(_, v)| !v.is_finite()) {
            anyhow::bail!("front.csv: `{name}` is {v} at t = {} s", self.t);
        }
        Ok(self.line())
    }

    /// The CSV line of the row.
    pub fn line(&self) -> String {
        format!(
            "{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{}",
            self.t,
            self.t_star,
            self.z_over_l,
            self.h_over_h0,
            self.tip_over_l,
            self.u_rms,
            self.floor,
            self.interior_p0,
            self.cg_iters
        )
    }

    /// Reads a `front.csv` (columns by name; a last row cut short is left out; the
    /// older header `t,T,Z_over_L,H_over_H0,cg_iters` reads with the new columns 0).
    pub fn read(path: &Path) -> Result<Vec<FrontRow>> {
        let t = Table::read(path)?;
        let (time, t_star) = (t.numbers_of(&["t_s", "t"])?, t.numbers_of(&["T"])?);
        let (z, h) = (t.numbers_of(&["Z_over_L"])?, t.numbers_of(&["H_over_H0"])?);
        let cg = t.numbers_of(&["cg_iters"])?;
        // The series' measures interpolate in time: a repeated or earlier row (two runs'
        // rows in one file) would change them silently.
        if let Some(k) = (1..time.len()).find(|&k| time[k] <= time[k - 1]) {
            anyhow::bail!(
                "{} line {}: t = {} s does not follow the row before it (t = {} s): a repeated or out-of-order row",
                path.display(),
                t.line(k),
                time[k],
                time[k - 1]
            );
        }
        let optional = |name: &str| t.numbers_of(&[name]).unwrap_or_else(|_| vec![0.0; t.len()]);
        let (tip, u, floor, p0) = (
            optional("Z_tip_over_L"),
            optional("u_rms_over_sqrt_gH0"),
            optional("p_floor_over_rho_g_h"),
            optional("interior_p0_share"),
        );
        Ok((0..t.len())
            .map(|k| FrontRow {
                t: time[k],
                t_star: t_star[k],
                z_over_l: z[k],
                h_over_h0: h[k],
                tip_over_l: tip[k],
                u_rms: u[k],
                floor: floor[k],
                interior_p0: p0[k],
                cg_iters: cg[k] as usize,
            })
            .collect())
    }
}

/// The header of `digests.csv`.
pub const DIGESTS_HEADER: &str = "step,t_s,digest";

/// A row of `digests.csv`.
pub fn digest_row(step: u64, t: f64, digest: u64) -> String {
    format!("{step},{t:e},{digest:016x}")
}

/// Reads `digests.csv` (`step,t,digest`) into `(step, digest)` pairs.
pub fn read_digests(path: &Path) -> Result<Vec<(u64, String)>> {
    let t = Table::read(path)?;
    let steps = t.column(&["step"])?;
    let digests = t.column(&["digest"])?;
    t.texts(steps)
        .zip(t.texts(digests))
        .map(|(s, d)| {
            let step = s
                .parse()
                .with_context(|| format!("{}: step `{s}` is not a whole number", path.display()))?;
            Ok((step, d.to_string()))
        })
        .collect()
}

/// The first step present in both digest lists whose digests differ, if any, and the
/// number of common steps compared.
pub fn first_divergence(a: &[(u64, String)], b: &[(u64, String)]) -> (Option<u64>, usize) {
    let mut compared = 0;
    for (step, da) in a {
        if let Some((_, db)) = b.iter().find(|(s, _)| s == step) {
            compared += 1;
            if da != db {
                return (Some(*step), compared);
            }
        }
    }
    (None, compared)
}
