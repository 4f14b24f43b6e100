//! `mps bench`: particle-steps per second, time per phase and CG iterations per step on
//! a case at several resolutions (single thread); [`spmv`], the PPE's product against
//! the memory-bandwidth limit; [`box3d`], the 3D core on a case's column made a box;
//! [`cases`], wall seconds per simulated second of every bundled case.

pub mod box3d;
pub mod cases;
pub mod spmv;

use crate::case::{Case, ModelSpec, Source};
use crate::run::threads::Threads;
use crate::run::Arenas;
use anyhow::Result;
use mps_nostd::Phase;
use mps_nostd::{GradientVariant, WallPressure};
use std::time::Instant;

/// Figures of one resolution or scheme.
#[derive(Clone, Debug)]
pub struct BenchRow {
    /// What was run: the spacing, or the scheme's name.
    pub label: String,
    /// Spacing (m).
    pub l0: f64,
    /// All particles.
    pub particles: usize,
    /// Steps timed.
    pub steps: u64,
    /// Particle-steps per second.
    pub particle_steps_per_second: f64,
    /// Milliseconds per step.
    pub ms_per_step: f64,
    /// Milliseconds per step of each phase of [`Phase::ALL`].
    pub phase_ms: [f64; Phase::ALL.len()],
    /// Mean CG iterations per step.
    pub cg_iterations: f64,
    /// Mean neighbour-list builds per step.
    pub list_builds: f64,
    /// Share of the wall rows those builds kept as they were
    /// ([`mps_nostd::StepStats::rows_kept`]).
    pub rows_kept: f64,
    /// Why the run stopped before its timed steps ended (a scheme of
    /// [`bench_schemes`] that fails on the case), with nothing timed.
    pub stopped: Option<String>,
}

/// Runs `steps` steps of `case` refined to `l0` and times them.
pub fn bench(case: &Case, l0: f64, steps: u64, exec: &Threads) -> Result<BenchRow> {
    bench_after(case, l0, 0.0, steps, exec)
}

/// The solver of `c` in its dimension `D`, stepped untimed to `warmup` s, then timed.
fn warm_and_time<const D: usize>(
    c: &Case,
    arenas: &mut Arenas,
    warmup: f64,
    steps: u64,
    exec: &Threads,
) -> Result<BenchRow> {
    let mut s = arenas.solver::<D>(c)?;
    while s.time() < warmup {
        s.step_on(exec)?;
    }
    let l0 = c.geometry.l0;
    timed(&mut s, format!("{l0}"), l0, steps, exec)
}

/// Times `steps` steps of `s`, phase by phase.
fn timed<const D: usize>(
    s: &mut mps_nostd::Solver<D>,
    label: String,
    l0: f64,
    steps: u64,
    exec: &Threads,
) -> Result<BenchRow> {
    let mut phase_s = [0.0f64; Phase::ALL.len()];
    let (mut cg, mut builds, mut kept) = (0usize, 0usize, 0usize);
    let walls = (0..s.len())
        .filter(|&i| s.kind(i) == mps_nostd::Kind::Wall)
        .count();
    let started = Instant::now();
    for _ in 0..steps {
        let mut last: Option<(usize, Instant)> = None;
        let mut observe = |p| {
            let now = Instant::now();
            if let Some((k, t)) = last {
                phase_s[k] += (now - t).as_secs_f64();
            }
            last = Phase::ALL.iter().position(|q| *q == p).map(|k| (k, now));
        };
        let st = exec.install(|| s.step_observed_on(exec, &mut observe))?;
        cg += st.cg_iterations;
        (builds, kept) = (builds + st.list_builds, kept + st.rows_kept);
    }
    let wall = started.elapsed().as_secs_f64();
    let n = s.len();
    Ok(BenchRow {
        label,
        l0,
        particles: n,
        steps,
        particle_steps_per_second: n as f64 * steps as f64 / wall,
        ms_per_step: 1e3 * wall / steps as f64,
        phase_ms: phase_s.map(|t| 1e3 * t / steps as f64),
        cg_iterations: cg as f64 / steps as f64,
        list_builds: builds as f64 / steps as f64,
        rows_kept: kept as f64 / (builds * walls).max(1) as f64,
        stopped: None,
    })
}

/// A change of a case's `[model]`.
pub type SchemeChange = fn(&mut ModelSpec);

/// The schemes `mps bench --schemes` times, each a change of the case's `[model]` after
/// [`plain_scheme`]: the paper's, the bundled cases' and each switch on its own.
pub const SCHEMES: &[(&str, SchemeChange)] = &[
    ("eq. (12) (paper)", |m| {
        m.density_relaxation_time = None;
        m.source = Source::Density;
        m.gradient_correction = false;
        m.surface_count = 0.0;
    }),
    ("mixed", |m| {
        m.source = Source::Mixed;
        m.gradient_correction = false;
    }),
    ("mixed + GC (bundled)", |m| {
        m.source = Source::Mixed;
        m.gradient_correction = true;
    }),
    ("mixed + GC + count", |m| {
        m.source = Source::Mixed;
        m.gradient_correction = true;
        m.surface_count = 0.85;
    }),
    ("mixed + GC + extrapolated walls", |m| {
        m.source = Source::Mixed;
        m.gradient_correction = true;
        m.wall_pressure = WallPressure::Extrapolated;
    }),
    ("mixed + GC + SPS (C_s = 0.12)", |m| {
        m.source = Source::Mixed;
        m.gradient_correction = true;
        m.smagorinsky = Some(0.12);
    }),
    ("mixed + GC + spray test 3", |m| {
        m.source = Source::Mixed;
        m.gradient_correction = true;
        m.spray_count = Some(3);
    }),
    ("mixed + GC + scan test + GC on the surface", |m| {
        m.source = Source::Mixed;
        m.gradient_correction = true;
        m.surface_scan = Some(1.0);
        m.gc_surface = true;
    }),
    (
        "mixed + GC + wall-normal divergence + density part inside",
        |m| {
            m.source = Source::Mixed;
            m.gradient_correction = true;
            m.wall_divergence_normal = true;
            m.density_interior = true;
        },
    ),
    ("mixed + GC + higher-order Laplacian", |m| {
        m.source = Source::Mixed;
        m.gradient_correction = true;
        m.higher_order_laplacian = true;
    }),
    ("mixed + plain gradient + GC + scan + DS 0.95", |m| {
        m.source = Source::Mixed;
        m.gradient = GradientVariant::Plain;
        m.gradient_correction = true;
        m.surface_scan = Some(1.0);
        m.gc_surface = true;
        m.stabilization = Some(0.95);
    }),
    ("HS", |m| {
        m.density_relaxation_time = None;
        m.source = Source::Hs;
        m.gradient_correction = false;
    }),
    ("HS + ECS", |m| {
        m.density_relaxation_time = None;
        m.source = Source::Hs;
        m.ecs = true;
        m.gradient_correction = false;
    }),
    ("HS + ECS + GC", |m| {
        m.density_relaxation_time = None;
        m.source = Source::Hs;
        m.ecs = true;
        m.gradient_correction = true;
    }),
];

/// Clears the switches a row of [`SCHEMES`] may add (count and spray tests, extrapolated
/// walls, SPS), so that each row is the scheme its name says whatever the case runs. The
/// density relaxation time stays: the mixed rows keep the case's, the others clear it.
pub fn plain_scheme(m: &mut ModelSpec) {
    m.surface_count = 0.0;
    m.spray_count = None;
    m.surface_scan = None;
    m.gc_surface = false;
    m.density_interior = false;
    m.wall_divergence_normal = false;
    m.higher_order_laplacian = false;
    m.stabilization = None;
    m.wall_pressure = WallPressure::Solved;
    m.smagorinsky = None;
    m.ecs = false;
}

/// Times `steps` steps of `case` at `l0` with each of [`SCHEMES`], after `warmup`
/// seconds of flow so the timing sees a moving, splashing state rather than the lattice.
/// A scheme that stops on the case (its flow outgrows the lists, or goes unstable) is a
/// row with the reason in `stopped`; the others are still timed.
pub fn bench_schemes(
    case: &Case,
    l0: f64,
    warmup: f64,
    steps: u64,
    exec: &Threads,
) -> Result<Vec<BenchRow>> {
    let mut rows = Vec::new();
    for (name, apply) in SCHEMES {
        let mut c = case.clone();
        plain_scheme(&mut c.model);
        apply(&mut c.model);
        c.validate()?;
        let mut row = match bench_after(&c, l0, warmup, steps, exec) {
            Ok(row) => row,
            Err(e) => BenchRow::stopped(l0, format!("{e:#}")),
        };
        row.label = (*name).to_string();
        rows.push(row);
    }
    Ok(rows)
}

impl BenchRow {
    /// A row with nothing timed: the run stopped, for `why`.
    fn stopped(l0: f64, why: String) -> Self {
        BenchRow {
            label: String::new(),
            l0,
            particles: 0,
            steps: 0,
            particle_steps_per_second: 0.0,
            ms_per_step: 0.0,
            phase_ms: [0.0; Phase::ALL.len()],
            cg_iterations: 0.0,
            list_builds: 0.0,
            rows_kept: 0.0,
            stopped: Some(why),
        }
    }
}

/// [`bench()`] after `warmup` seconds of untimed steps.
pub fn bench_after(
    case: &Case,
    l0: f64,
    warmup: f64,
    steps: u64,
    exec: &Threads,
) -> Result<BenchRow> {
    let mut c = case.clone();
    c.refine(l0)?;
    let mut arenas = Arenas::for_case(&c)?;
    match c.dimension() {
        3 => warm_and_time::<3>(&c, &mut arenas, warmup, steps, exec),
        _ => warm_and_time::<2>(&c, &mut arenas, warmup, steps, exec),
    }
}

/// Prints the table of [`bench()`] rows as Markdown.
pub fn print_table(rows: &[BenchRow]) {
    print!("{}", table(rows));
}

/// The Markdown table of [`bench()`] rows: a stopped row names its reason.
pub fn table(rows: &[BenchRow]) -> String {
    use std::fmt::Write as _;
    let mut out = String::from("| run | particles | particle-steps/s | ms/step | CG it/step |");
    for p in Phase::ALL {
        let _ = write!(out, " {} ms |", p.name());
    }
    out.push_str(" list builds/step | wall rows kept |\n|---|---|---|---|---|");
    for _ in Phase::ALL {
        out.push_str("---|");
    }
    out.push_str("---|---|\n");
    for r in rows {
        if let Some(why) = &r.stopped {
            let _ = writeln!(out, "| {} | stopped: {} |", r.label, why.replace('|', "/"));
            continue;
        }
        let _ = write!(
            out,
            "| {} | {} | {:.3e} | {:.2} | {:.1} |",
            r.label, r.particles, r.particle_steps_per_second, r.ms_per_step, r.cg_iterations
        );
        for t in r.phase_ms {
            let _ = write!(out, " {t:.2} |");
        }
        let _ = writeln!(
            out,
            " {:.2} | {:.0} % |",
            r.list_builds,
            100.0 * r.rows_kept
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stopped_scheme_is_a_row_with_its_reason() {
        let mut stopped = BenchRow::stopped(0.01, "neighbours per particle | 97 > 96".into());
        stopped.label = "eq. (12) (paper)".into();
        let text = table(&[stopped]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3, "{text}");
        assert_eq!(
            lines[2],
            "| eq. (12) (paper) | stopped: neighbours per particle / 97 > 96 |"
        );
        assert_eq!(lines[0].matches('|').count(), lines[1].matches('|').count());
    }

    #[test]
    fn each_scheme_row_is_the_scheme_its_name_says_on_a_case_with_switches_of_its_own() {
        // The Zhou case runs SPS and a relaxation time, the dry cases mixed + GC alone.
        for case in ["zhou_1999", "dam_break_dry", "dam_break_dry_gate"] {
            let base = Case::load(case).unwrap();
            for (name, apply) in SCHEMES {
                let mut c = base.clone();
                plain_scheme(&mut c.model);
                apply(&mut c.model);
                c.validate()
                    .unwrap_or_else(|e| panic!("{case}, {name}: {e:#}"));
                let scheme = c.scheme();
                for (word, said) in [
                    ("SPS", "SPS"),
                    ("count", "count test"),
                    ("spray", "spray test"),
                    ("extrapolated", "extrapolated walls"),
                    ("ECS", "ECS"),
                    ("GC", "GC"),
                ] {
                    assert_eq!(
                        name.contains(word),
                        scheme.contains(said),
                        "{case}, {name}: {scheme}"
                    );
                }
            }
        }
    }
}
