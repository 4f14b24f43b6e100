//! SPHERIC Test 2 (Kleefsman et al. 2005, the MARIN dam break with a box obstacle): a
//! run's water heights H1-H4 (`probes.csv`) against the measurement.
//!
//! Per gauge: the arrival of the surge, the first time the depth reaches
//! [`ARRIVAL_DEPTH_M`] (measured and run alike; a gauge that starts wet, H4 in the
//! reservoir, has none), beside it the run's arrival of water standing on the bed
//! (`hbed_<gauge>`, without the spray that crosses the gauge above a dry bed) and the
//! arrival of the surge's body, the first time the depth reaches [`SURGE_DEPTH_M`]
//! (measured and run alike), and the mean absolute height error `mean |h_run - h_measured|`
//! at the measurement's samples (100 Hz) over the first 2 s and over 6 s (or the run's
//! end, if sooner), also as a share of the gauge's highest measured height over the same
//! window.

use super::{interpolate, kleefsman_heights};
use crate::measure::monitor::Samples;
use anyhow::{Context, Result};

/// The depth (m) whose first crossing is the surge's arrival at a gauge: above the dry
/// gauges' offset (0.1-0.5 mm) and above a few droplets at the spacings run.
pub const ARRIVAL_DEPTH_M: f64 = 0.01;

/// The depth (m) whose first crossing is the arrival of the surge's body: a layer more
/// than a spacing deep at every spacing run (l0 <= 0.046 m), which a few spray particles
/// crossing the gauge's column above a dry bed do not make. The measured depth rises
/// through it 0.02-0.05 s after [`ARRIVAL_DEPTH_M`].
pub const SURGE_DEPTH_M: f64 = 0.05;

/// The gauges, as named in the data file and in the bundled cases.
pub const GAUGES: [&str; 4] = ["H1", "H2", "H3", "H4"];

/// The windows of the mean absolute error (s from the release).
pub const WINDOWS_S: [f64; 2] = [2.0, 6.0];

/// One gauge of a run against the measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct GaugeComparison {
    /// `H1`..`H4`.
    pub name: &'static str,
    /// Measured arrival (s), `None` for a gauge that starts wet.
    pub arrival_measured: Option<f64>,
    /// The run's arrival (s), `None` if it never comes (or the gauge starts wet).
    pub arrival_run: Option<f64>,
    /// Measured arrival of the surge's body ([`SURGE_DEPTH_M`], s), `None` as
    /// `arrival_measured`.
    pub surge_measured: Option<f64>,
    /// The run's arrival of the surge's body (s), `None` as `arrival_run`.
    pub surge_run: Option<f64>,
    /// The run's arrival of water standing on the bed (`hbed_<gauge>`, s): `None` as
    /// `arrival_run`, or when the run has no such column.
    pub arrival_bed: Option<f64>,
    /// Per window of [`WINDOWS_S`]: `(end used, mean |error| (m), highest measured (m))`;
    /// the end is cut to the run's last sample, and a window cut to the end of the one
    /// before it is left out.
    pub errors: Vec<(f64, f64, f64)>,
}

/// The first time of `(ts, hs)` at which the depth reaches `level`, if the series starts
/// below [`ARRIVAL_DEPTH_M`] (a dry gauge).
fn arrival_at(level: f64, ts: &[f64], hs: &[f64]) -> Option<f64> {
    if hs.first().is_none_or(|&h| h >= ARRIVAL_DEPTH_M) {
        return None;
    }
    ts.iter()
        .zip(hs)
        .find(|(_, &h)| h >= level)
        .map(|(&t, _)| t)
}

/// [`arrival_at`] the arrival level, [`ARRIVAL_DEPTH_M`].
fn arrival(ts: &[f64], hs: &[f64]) -> Option<f64> {
    arrival_at(ARRIVAL_DEPTH_M, ts, hs)
}

/// Compares the gauges `h_H1` .. `h_H4` of a run's samples with the measurement.
pub fn compare(samples: &Samples) -> Result<Vec<GaugeComparison>> {
    let t = samples
        .column("t")
        .context("probes.csv has no `t` column")?;
    let end = t.last().copied().unwrap_or(0.0);
    GAUGES
        .iter()
        .map(|&name| {
            let h = samples
                .column(&format!("h_{name}"))
                .with_context(|| format!("probes.csv has no gauge {name} (column `h_{name}_m`)"))?;
            let (mt, mh): (Vec<f64>, Vec<f64>) = kleefsman_heights(name).into_iter().unzip();
            let mut errors: Vec<(f64, f64, f64)> = WINDOWS_S
                .iter()
                .map(|&w| {
                    let to = w.min(end);
                    let (mut sum, mut n, mut peak) = (0.0, 0usize, 0.0f64);
                    for (&tm, &hm) in mt.iter().zip(&mh).filter(|(&tm, _)| tm <= to) {
                        if let Some(hr) = interpolate(&t, &h, tm) {
                            sum += (hr - hm).abs();
                            n += 1;
                            peak = peak.max(hm);
                        }
                    }
                    (to, if n > 0 { sum / n as f64 } else { f64::NAN }, peak)
                })
                .collect();
            // A run that ends before a window's end cuts it to the same window as the
            // one before: that one is reported once.
            errors.dedup_by(|later, earlier| later.0 == earlier.0);
            Ok(GaugeComparison {
                name,
                arrival_measured: arrival(&mt, &mh),
                arrival_run: arrival(&t, &h),
                surge_measured: arrival_at(SURGE_DEPTH_M, &mt, &mh),
                surge_run: arrival_at(SURGE_DEPTH_M, &t, &h),
                arrival_bed: (samples.column(&format!("hbed_{name}")))
                    .and_then(|hb| arrival(&t, &hb)),
                errors,
            })
        })
        .collect()
}

/// The comparison as `mps compare` prints it: one line per gauge.
pub fn report(gauges: &[GaugeComparison]) -> String {
    let fmt = |a: Option<f64>| a.map_or("-".to_string(), |t| format!("{t:.3} s"));
    let mut out = format!(
        "SPHERIC Test 2 heights (Kleefsman et al. 2005); arrival: depth >= {ARRIVAL_DEPTH_M} m; surge: depth >= {SURGE_DEPTH_M} m\n"
    );
    for g in gauges {
        let lag_from = |run: Option<f64>, measured: Option<f64>| match (run, measured) {
            (Some(r), Some(m)) => format!(" ({:+.3} s)", r - m),
            _ => String::new(),
        };
        let lag = |run: Option<f64>| lag_from(run, g.arrival_measured);
        out.push_str(&format!(
            "{}: arrival {} (measured {}){}",
            g.name,
            fmt(g.arrival_run),
            fmt(g.arrival_measured),
            lag(g.arrival_run)
        ));
        if let Some(s) = g.surge_run {
            let surge = format!(
                ", surge {s:.3} s (measured {}){}",
                fmt(g.surge_measured),
                lag_from(Some(s), g.surge_measured)
            );
            out.push_str(&surge);
        }
        if let Some(b) = g.arrival_bed.filter(|_| g.arrival_run.is_some()) {
            let bed = format!(", of water standing on the bed {b:.3} s{}", lag(Some(b)));
            out.push_str(&bed);
        }
        for &(to, err, peak) in &g.errors {
            out.push_str(&format!(
                "; mean |h - h_measured| on [0, {to:.2}] s: {:.4} m = {:.1} % of its peak {peak:.3} m",
                err,
                100.0 * err / peak
            ));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The measurement as a run's samples, up to `end` s.
    fn measured_as_run(end: f64) -> Samples {
        let columns = ["t_s", "h_H1_m", "h_H2_m", "h_H3_m", "h_H4_m"];
        let series: Vec<Vec<(f64, f64)>> = GAUGES.iter().map(|g| kleefsman_heights(g)).collect();
        let rows = (0..series[0].len())
            .filter(|&k| series[0][k].0 <= end)
            .map(|k| {
                let mut r = vec![series[0][k].0];
                r.extend(series.iter().map(|s| s[k].1));
                r
            })
            .collect();
        Samples {
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows,
        }
    }

    /// A run that ends before 2 s has one window per gauge, cut to its end.
    #[test]
    fn a_short_run_reports_one_window() {
        let c = compare(&measured_as_run(1.5)).unwrap();
        for g in &c {
            assert_eq!(g.errors.len(), 1, "{}", g.name);
            assert!((g.errors[0].0 - 1.5).abs() < 0.011, "{:?}", g.errors);
        }
        assert_eq!(compare(&measured_as_run(7.0)).unwrap()[0].errors.len(), 2);
    }

    /// With `hbed_` columns the bed arrival is read from them (here the measurement's
    /// H2 delayed by 0.1 s), and reported beside the arrival.
    #[test]
    fn the_bed_arrival_comes_from_the_bed_columns() {
        let mut s = measured_as_run(f64::INFINITY);
        assert!(compare(&s).unwrap().iter().all(|g| g.arrival_bed.is_none()));
        s.columns.push("hbed_H2_m".into());
        let h2: Vec<f64> = s.rows.iter().map(|r| r[2]).collect();
        let t: Vec<f64> = s.rows.iter().map(|r| r[0]).collect();
        for r in s.rows.iter_mut() {
            r.push(interpolate(&t, &h2, r[0] - 0.1).unwrap_or(0.0));
        }
        let c = compare(&s).unwrap();
        let h2 = c.iter().find(|g| g.name == "H2").unwrap();
        let delay = h2.arrival_bed.unwrap() - h2.arrival_run.unwrap();
        assert!((delay - 0.1).abs() < 0.011, "{delay}");
        assert!(report(&c).contains("of water standing on the bed"));
    }

    /// The measurement compared with itself: no error, the same arrivals.
    #[test]
    fn the_measurement_against_itself_is_exact() {
        let c = compare(&measured_as_run(f64::INFINITY)).unwrap();
        for g in &c {
            assert_eq!(g.arrival_run, g.arrival_measured, "{}", g.name);
            assert_eq!(g.surge_run, g.surge_measured, "{}", g.name);
            for &(_, err, peak) in &g.errors {
                assert!(err.abs() < 1e-12 && peak > 0.05, "{}: {err} {peak}", g.name);
            }
        }
        // The wetting order of the data file's header: H3 first, H1 last; H4 starts wet.
        let at = |n: &str| c.iter().find(|g| g.name == n).unwrap().arrival_measured;
        assert!(at("H4").is_none());
        // The measured depth rises through 5 cm 0.02-0.05 s after 1 cm.
        for g in c.iter().filter(|g| g.name != "H4") {
            let lag = g.surge_measured.unwrap() - g.arrival_measured.unwrap();
            assert!((0.015..=0.055).contains(&lag), "{}: {lag}", g.name);
        }
        assert!(at("H3").unwrap() < at("H2").unwrap() && at("H2").unwrap() < at("H1").unwrap());
        assert!(report(&c).contains("H2: arrival"));
    }
}
