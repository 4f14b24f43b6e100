//! The front of a dry dam break against Koshizuka & Oka (1996) and Martin & Moyce
//! (1952), and the bore of a wet one against Stoker (1957).

use super::{interpolate, koshizuka_oka_mps, martin_moyce_table2};
use crate::output::rows::FrontRow;
use crate::shallow_water::{stoker, Stoker};

/// How a simulated front compares with the references over `t_range` in T.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrontComparison {
    /// Largest `|Z_sim - Z_KO|` against the Koshizuka & Oka MPS curve.
    pub max_abs_vs_ko: f64,
    /// Mean `(Z_sim - Z_exp) / Z_exp` over the Martin & Moyce Table 2 points.
    pub mean_lead_vs_mm: f64,
    /// Mean `(T_exp - T_sim(Z_exp)) / T_exp`: how much earlier the simulation reaches
    /// each measured front position.
    pub mean_time_lead_vs_mm: f64,
    /// Number of Martin & Moyce points compared.
    pub mm_points: usize,
}

/// Compares a simulated front with both references over `T` in `[t0, t1]`.
pub fn compare_front(front: &[FrontRow], t0: f64, t1: f64) -> FrontComparison {
    let ts: Vec<f64> = front.iter().map(|r| r.t_star).collect();
    let zs: Vec<f64> = front.iter().map(|r| r.z_over_l).collect();
    let mut max_abs: f64 = 0.0;
    for (t, z) in koshizuka_oka_mps() {
        if t >= t0 && t <= t1 {
            if let Some(zsim) = interpolate(&ts, &zs, t) {
                max_abs = max_abs.max((zsim - z).abs());
            }
        }
    }
    // Time at which the simulated (monotone envelope of the) front reaches Z.
    let mut env = zs.clone();
    for k in 1..env.len() {
        env[k] = env[k].max(env[k - 1]);
    }
    let (mut lead, mut tlead, mut n) = (0.0, 0.0, 0usize);
    for (t, z) in martin_moyce_table2() {
        if t >= t0 && t <= t1 {
            if let Some(zsim) = interpolate(&ts, &zs, t) {
                lead += (zsim - z) / z;
                let k = env.partition_point(|&e| e < z);
                if k > 0 && k < env.len() {
                    let tsim =
                        ts[k - 1] + (ts[k] - ts[k - 1]) * (z - env[k - 1]) / (env[k] - env[k - 1]);
                    tlead += (t - tsim) / t;
                }
                n += 1;
            }
        }
    }
    FrontComparison {
        max_abs_vs_ko: max_abs,
        mean_lead_vs_mm: if n > 0 { lead / n as f64 } else { 0.0 },
        mean_time_lead_vs_mm: if n > 0 { tlead / n as f64 } else { 0.0 },
        mm_points: n,
    }
}

/// The time window (s) in which a wet-bed run's bore can be compared with Stoker's,
/// and what ends it.
#[derive(Clone, Debug, PartialEq)]
pub struct StokerWindow {
    /// Start: 0.1 s after the gate is fully open (the bore has formed).
    pub from: f64,
    /// End: the first of the three limits below.
    pub to: f64,
    /// Why it ends there.
    pub ends: &'static str,
}

/// A wet-bed run's bore against Stoker (1957): his solution for the case's reservoir
/// and bed, the window where it holds for the run's `rows`, and the run's bore speed over
/// that window with the rows it took ([`front_speed`]).
pub fn bore_against_stoker(
    case: &crate::case::Case,
    rows: &[FrontRow],
) -> (Stoker, StokerWindow, f64, usize) {
    let (h, bed) = (case.reference_height(), case.geometry.bed_depth);
    let st = stoker(h, bed, case.fluid.gravity);
    let end = rows.last().map_or(0.0, |r| r.t);
    let w = stoker_window(case, &st, end);
    let (speed, n) = front_speed(rows, case.reference_width(), w.from, w.to);
    (st, w, speed, n)
}

/// The valid window of the bore comparison of `case` run to `end` (s), from the Stoker
/// solution `st` for its reservoir (the first column: depth H0, length its width).
pub fn stoker_window(case: &crate::case::Case, st: &Stoker, end: f64) -> StokerWindow {
    let g = &case.geometry;
    let open = case.release_time() + g.gate.as_ref().map_or(0.0, |gate| gate.duration);
    let reservoir = g.columns[0].x + g.columns[0].width;
    let hit = case.release_time()
        + st.reflection_meets_bore(case.reference_height(), reservoir, case.fluid.gravity);
    let wall = case.release_time() + (0.9 * g.tank_width - case.downstream_start()) / st.bore_speed;
    let (to, ends) = [
        (
            hit,
            "the rarefaction reflected from the back wall reaches the bore",
        ),
        (wall, "the bore nears the far wall"),
        (end, "the run ends"),
    ]
    .into_iter()
    .fold((f64::INFINITY, ""), |a, b| if b.0 < a.0 { b } else { a });
    StokerWindow {
        from: open + 0.1,
        to,
        ends,
    }
}

/// Least-squares speed (m/s) of the front `Z/L * l` over the rows with `t` in
/// `[t0, t1]`, with the number of rows used.
pub fn front_speed(front: &[FrontRow], l: f64, t0: f64, t1: f64) -> (f64, usize) {
    let pts: Vec<(f64, f64)> = front
        .iter()
        .filter(|r| r.t >= t0 - 1e-9 && r.t <= t1 + 1e-9)
        .map(|r| (r.t, r.z_over_l * l))
        .collect();
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return (f64::NAN, pts.len());
    }
    let mt = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let mz = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let num: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - mz)).sum();
    let den: f64 = pts.iter().map(|p| (p.0 - mt) * (p.0 - mt)).sum();
    (num / den, pts.len())
}
