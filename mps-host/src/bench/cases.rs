//! `mps bench --cases`: wall seconds per simulated second of every bundled case, on
//! one thread and on more, over the same window of simulated time, with the digests
//! that show the thread counts gave the same bits.

use crate::case::Case;
use crate::run::threads::Threads;
use crate::run::Arenas;
use anyhow::Result;
use std::time::Instant;

/// One case timed at one thread count.
#[derive(Clone, Debug)]
pub struct CaseTiming {
    /// Steps taken over the window.
    pub steps: u64,
    /// Simulated seconds the window covered.
    pub simulated: f64,
    /// Wall seconds of those steps.
    pub wall: f64,
    /// The state's digest at the window's end.
    pub digest: u64,
}

impl CaseTiming {
    /// Wall seconds per simulated second.
    pub fn wall_per_simulated(&self) -> f64 {
        self.wall / self.simulated.max(f64::MIN_POSITIVE)
    }
}

/// A bundled case timed at each thread count.
#[derive(Clone, Debug)]
pub struct CaseRow {
    /// The case's name.
    pub name: String,
    /// 2 or 3.
    pub dimension: usize,
    /// All particles.
    pub particles: usize,
    /// The case's end time (s), for the estimate of a whole run.
    pub end: f64,
    /// One timing per thread count, in the order asked.
    pub timings: Vec<(usize, CaseTiming)>,
}

/// Steps `case` untimed to `warmup` s, then times the steps over the next `span` s of
/// simulated time.
pub fn time_case(case: &Case, warmup: f64, span: f64, exec: &Threads) -> Result<CaseTiming> {
    let mut arenas = Arenas::for_case(case)?;
    match case.dimension() {
        3 => window::<3>(case, &mut arenas, (warmup, span), exec),
        _ => window::<2>(case, &mut arenas, (warmup, span), exec),
    }
}

fn window<const D: usize>(
    case: &Case,
    arenas: &mut Arenas,
    (warmup, span): (f64, f64),
    exec: &Threads,
) -> Result<CaseTiming> {
    let mut s = arenas.solver::<D>(case)?;
    let eps = 1e-6 * case.time.dt;
    while s.time() < warmup - eps {
        exec.install(|| s.step_on(exec))?;
    }
    let (t0, started) = (s.time(), Instant::now());
    let mut steps = 0;
    while s.time() < t0 + span - eps {
        exec.install(|| s.step_on(exec))?;
        steps += 1;
    }
    Ok(CaseTiming {
        steps,
        simulated: s.time() - t0,
        wall: started.elapsed().as_secs_f64(),
        digest: s.digest(),
    })
}

/// Every bundled case timed at each of `threads`.
pub fn bench_cases(threads: &[usize], warmup: f64, span: f64) -> Result<Vec<CaseRow>> {
    let mut rows = Vec::new();
    for (name, _) in crate::case::BUNDLED {
        let case = Case::load_with(name, &[])?;
        let mut timings = Vec::new();
        for &t in threads {
            let exec = Threads::new(t)?;
            timings.push((t, time_case(&case, warmup, span, &exec)?));
        }
        rows.push(CaseRow {
            name: name.to_string(),
            dimension: case.dimension(),
            particles: case.counts().total,
            end: case.time.run_end(),
            timings,
        });
    }
    Ok(rows)
}

/// The Markdown table of [`bench_cases`] rows: per thread count the wall seconds per
/// simulated second, the estimate of a whole run (that times the case's end time), the
/// speed-up over the first count, and whether every count ended on the same digest.
pub fn table(rows: &[CaseRow]) -> String {
    use std::fmt::Write as _;
    let Some(first) = rows.first() else {
        return String::new();
    };
    let mut out = String::from("| case | D | particles | steps |");
    for (t, _) in &first.timings {
        let threads = if *t == 1 {
            "1 thread".into()
        } else {
            format!("{t} threads")
        };
        let _ = write!(out, " {threads}: wall s / simulated s | whole run (est.) |");
    }
    out.push_str(" speed-up | same digest |\n|---|---|---|---|");
    for _ in &first.timings {
        out.push_str("---|---|");
    }
    out.push_str("---|---|\n");
    for r in rows {
        let base = &r.timings[0].1;
        let _ = write!(
            out,
            "| {} | {} | {} | {} |",
            r.name, r.dimension, r.particles, base.steps
        );
        for (_, t) in &r.timings {
            let whole = t.wall_per_simulated() * r.end;
            let _ = write!(out, " {:.1} | {} |", t.wall_per_simulated(), minutes(whole));
        }
        let last = &r.timings[r.timings.len() - 1].1;
        let same = r.timings.iter().all(|(_, t)| t.digest == base.digest);
        let _ = writeln!(
            out,
            " {:.2}x | {} |",
            base.wall / last.wall.max(f64::MIN_POSITIVE),
            if same { "yes" } else { "NO" }
        );
    }
    out
}

/// `seconds` as `1 min 58 s` or `13 s`.
fn minutes(seconds: f64) -> String {
    let s = seconds.round() as u64;
    if s >= 60 {
        format!("{} min {} s", s / 60, s % 60)
    } else {
        format!("{s} s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_window_covers_its_span_and_two_threads_give_the_same_bits() {
        let case = Case::load_with("dam_break_dry", &[]).unwrap();
        let one = time_case(&case, 0.0, 0.01, &Threads::new(1).unwrap()).unwrap();
        let two = time_case(&case, 0.0, 0.01, &Threads::new(2).unwrap()).unwrap();
        assert!(one.simulated >= 0.01 - 1e-9 && one.steps > 0, "{one:?}");
        assert_eq!((one.steps, one.digest), (two.steps, two.digest));
        let row = CaseRow {
            name: "dam_break_dry".into(),
            dimension: 2,
            particles: case.counts().total,
            end: case.time.run_end(),
            timings: vec![(1, one), (2, two)],
        };
        let t = table(&[row]);
        assert!(
            t.contains("| dam_break_dry | 2 |") && t.ends_with("| yes |\n"),
            "{t}"
        );
        assert!(
            t.contains("1 thread: wall s") && t.contains("2 threads: wall s"),
            "{t}"
        );
    }
}
