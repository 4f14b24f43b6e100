//! `mps check`, `mps cases`, `mps diverge` and `mps bench`: looking at cases, runs and
//! the solver's speed without producing a run.

use crate::case::{Case, BUNDLED};
use crate::run::{first_divergence, read_digests};
use anyhow::Result;
use clap::Args;
use mps_nostd::Capacity;
use mps_nostd::Preconditioner;
use std::path::PathBuf;

/// Arguments of `mps check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Case file or bundled case name.
    case: String,
    /// Particle spacing override.
    #[arg(long, allow_negative_numbers = true)]
    l0: Option<f64>,
    /// Override one case key, as for `mps run` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Fail (exit non-zero) on warnings, such as a Courant estimate above the limit.
    #[arg(long)]
    strict: bool,
}

/// Arguments of `mps diverge`.
#[derive(Debug, Args)]
pub struct DivergeArgs {
    /// `digests.csv` of the first run (or its output folder).
    a: PathBuf,
    /// `digests.csv` of the second run (or its output folder).
    b: PathBuf,
}

/// Arguments of `mps bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Case file or bundled case name.
    #[arg(default_value = "dam_break_dry")]
    case: String,
    /// Spacings to run (m), comma-separated (default: for a 2D case 0.005, 0.0038,
    /// 0.0025, 0.0017, about 3k, 5k, 10k and 20k particles of the dry case; for a 3D case
    /// its own spacing).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    l0: Vec<f64>,
    /// Steps timed at each spacing (after `--warmup`).
    #[arg(long, default_value_t = 100, allow_negative_numbers = true)]
    steps: u64,
    /// CG preconditioner, `deflation` or `jacobi`, spelt as `solver.preconditioner`
    /// (default: the case's).
    #[arg(long, value_parser = preconditioner)]
    preconditioner: Option<Preconditioner>,
    /// CG relative tolerance (default: the case's).
    #[arg(long, allow_negative_numbers = true)]
    tolerance: Option<f64>,
    /// Override one case key, as for `mps run` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Time each PPE scheme (eq. 12, mixed, GC, count, extrapolated walls, HS, ECS) at
    /// the first spacing instead of the spacings.
    #[arg(long)]
    schemes: bool,
    /// Time every bundled case at its own spacing instead, on one thread and on
    /// `--threads` (default 2), over `--span` simulated seconds after `--warmup`: wall
    /// seconds per simulated second, the estimate of a whole run, the speed-up and
    /// whether the thread counts ended on the same digest (CASE is not read).
    #[arg(long, conflicts_with_all = ["schemes", "spmv", "depth", "l0"])]
    cases: bool,
    /// Simulated seconds timed per case with `--cases`.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    span: f64,
    /// Seconds of untimed flow before the timed steps (default 0: from the start).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    warmup: f64,
    /// Time one product of the PPE matrix (after `--steps` steps) against a streaming
    /// copy of the same bytes at each spacing: how far CG is from the bandwidth limit.
    #[arg(long, conflicts_with = "schemes")]
    spmv: bool,
    /// Time the 3D solver instead: the case's column and tank made a box this deep (m),
    /// across the whole depth, with Jacobi CG (a 2D case; a 3D case file is timed as it is).
    #[arg(long, conflicts_with_all = ["schemes", "spmv"], allow_negative_numbers = true)]
    depth: Option<f64>,
    #[command(flatten)]
    threads: super::run::ThreadsArg,
}

pub(super) fn check(a: CheckArgs) -> Result<()> {
    let c = super::load(&a.case, a.l0, &a.sets)?;
    let n = match c.geometry.initial {
        Some(_) => crate::case::Counts::of(c.particles()?.iter().map(|p| p.kind)),
        None => c.counts(),
    };
    let p = c.params();
    let cap = Capacity::for_particles(n.total, &p);
    println!("case {} ({}D): {}", c.name, c.dimension(), c.description);
    println!(
        "particles: fluid {}, wall {}, dummy {}, total {}",
        n.fluid, n.wall, n.dummy, n.total
    );
    let bytes = crate::run::arenas::check_memory(&cap, c.memory_limit())?;
    println!(
        "capacity: {} neighbours/particle, {} grid cells; memory {} ({} bytes per particle; limit {}; a core built in f32: {}, in f32 with u16 indices: {})",
        cap.neighbours,
        cap.cells,
        crate::run::arenas::gigabytes(bytes),
        bytes / n.total.max(1) as u64,
        crate::run::arenas::gigabytes(c.memory_limit()),
        crate::run::arenas::gigabytes(cap.bytes_in(4, 4) as u64),
        small_core(&cap)
    );
    if bytes <= REHEARSE_BYTES {
        // What `run` does before its first step: particles into the solver, lists, n*.
        let mut arenas = crate::run::arenas_for(&c)?;
        match c.dimension() {
            3 => crate::run::start::<3>(&c, &mut arenas).map(|_| ())?,
            _ => crate::run::start::<2>(&c, &mut arenas).map(|_| ())?,
        }
        println!("start: rehearsed (particles placed, neighbour lists built, n* computed)");
    } else {
        match c.dimension() {
            3 => start_without_arenas::<3>(&p, &cap)?,
            _ => start_without_arenas::<2>(&p, &cap)?,
        }
        println!(
            "start: not rehearsed, as the arenas are above the {} that check allocates; \
             the core's parameters and capacities are checked, and `mps run` places the \
             particles before its first step",
            crate::run::arenas::gigabytes(REHEARSE_BYTES)
        );
    }
    let weight = match c.model.density_relaxation_time {
        Some(_) => format!(
            "; density weight dt / T = {:.4} at dt",
            p.density_weight(p.dt)
        ),
        None => String::new(),
    };
    println!("scheme: {}{weight}", c.scheme());
    if let Some(k) = p.collision {
        println!(
            "collision: {} l0 between fluid particles, {} l0 from wall and dummy particles ({}), restitution {}",
            k.distance_ratio,
            k.wall_distance_ratio,
            match k.wall_contact {
                mps_nostd::WallContact::Pairs => "pair by pair",
                mps_nostd::WallContact::Normal => "along the wall normal",
            },
            k.restitution
        );
    }
    if let Some(note) = c.depth_note() {
        if a.strict {
            anyhow::bail!("{note} (--strict)");
        }
        println!("warning: {note}");
    }
    let courant = courant_estimate(&c);
    println!(
        "dt = {:e} s, {} steps to t = {} s; Courant estimate at {:.2} m/s ({}): {:.3} (limit {}); diffusion number nu dt/l0^2 = {:.2e}",
        p.dt,
        (c.time.run_end() / p.dt).round(),
        c.time.run_end(),
        courant.speed,
        courant.of,
        courant.number,
        p.courant_max,
        p.viscosity * p.dt / (p.l0 * p.l0)
    );
    if let Some(note) = c.step_note() {
        if a.strict {
            anyhow::bail!("{note} (--strict)");
        }
        println!("warning: {note}");
    }
    if courant.number > p.courant_max {
        let what = if c.time.adaptive_dt {
            "the run will shorten its steps (`time.adaptive_dt`)"
        } else {
            "the run will stop when the flow gets that fast (set `time.adaptive_dt = true` or a smaller `time.dt`)"
        };
        let msg = format!(
            "the Courant estimate {:.3} exceeds `time.courant_max` = {}: {what}",
            courant.number, p.courant_max
        );
        if a.strict {
            anyhow::bail!("{msg} (--strict)");
        }
        println!("warning: {msg}");
    }
    Ok(())
}

/// The largest arenas `mps check` allocates to rehearse a run's start; above it, it
/// computes what it can without them ([`start_without_arenas`]), so that check itself
/// stays a small process for any case.
const REHEARSE_BYTES: u64 = 24_000_000;

/// What the core's `Solver::new` checks before it touches its arenas: the parameters,
/// the preconditioner's coarse space and the grid's cells against the capacity.
/// The arenas of a core built with `f32` and `u16` indices (the firmware's build), or
/// why that build cannot hold the capacity.
fn small_core(cap: &Capacity) -> String {
    match cap.check_index_range_of(u16::MAX as usize) {
        Ok(()) => crate::run::arenas::gigabytes(cap.bytes_in(4, 2) as u64),
        Err(e) => format!("not possible ({e})"),
    }
}

fn start_without_arenas<const D: usize>(p: &mps_nostd::Params, cap: &Capacity) -> Result<()> {
    p.validate().map_err(crate::case::core_keys::of_case)?;
    cap.check_preconditioner::<D>(p)
        .map_err(crate::case::core_keys::of_case)?;
    let cells = p.grid().cells();
    if cells > cap.cells {
        anyhow::bail!(
            "the grid needs {cells} cells, the capacity holds {}",
            cap.cells
        );
    }
    Ok(())
}

/// The Courant number `dt v / l0` at the fastest speed a case is expected to reach.
struct Courant {
    /// The speed (m/s).
    speed: f64,
    /// What it is the speed of.
    of: &'static str,
    /// `dt speed / l0`.
    number: f64,
}

/// The larger of the free-fall speed `sqrt(2 g H0)` and the gate's lift speed; 0 for
/// water at rest ([`at_rest`]).
fn courant_estimate(c: &Case) -> Courant {
    if at_rest(c) {
        return Courant {
            speed: 0.0,
            of: "water at rest: its columns fill the tank to one level",
            number: 0.0,
        };
    }
    let fall = (2.0 * c.fluid.gravity * c.reference_height()).sqrt();
    let gate = c
        .geometry
        .gate
        .as_ref()
        .map_or(0.0, |g| g.lift / g.duration);
    let (speed, of) = if gate > fall {
        (gate, "the gate's lift speed")
    } else {
        (fall, "sqrt(2 g H0)")
    };
    Courant {
        speed,
        of,
        number: c.time.dt * speed / c.geometry.l0,
    }
}

/// Whether the case's water starts at rest with nothing to set it moving: no gate, bed or
/// initial file, and every column standing on the floor across the tank's whole width
/// (and depth) up to the same level.
fn at_rest(c: &Case) -> bool {
    let g = &c.geometry;
    let level = g.columns.first().map(|col| col.y + col.height);
    let spans = |col: &crate::case::ColumnSpec| {
        let depth = match (g.tank_depth, col.depth) {
            (Some(d), Some(cd)) => col.z.unwrap_or(0.0) <= 0.0 && col.z.unwrap_or(0.0) + cd >= d,
            _ => col.z.unwrap_or(0.0) <= 0.0,
        };
        col.x <= 0.0
            && col.x + col.width >= g.tank_width
            && col.y <= 0.0
            && depth
            && Some(col.y + col.height) == level
    };
    g.gate.is_none()
        && g.initial.is_none()
        && g.bed_depth == 0.0
        && !g.columns.is_empty()
        && g.columns.iter().all(spans)
}

/// Arguments of `mps cases`.
#[derive(Debug, Args)]
pub struct CasesArgs {
    /// Print this bundled case's TOML (to start a case of your own from:
    /// `mps cases --show zhou_1999 > my_case.toml`).
    #[arg(long, value_name = "NAME")]
    show: Option<String>,
}

pub(super) fn cases(a: CasesArgs) -> Result<()> {
    if let Some(name) = a.show {
        let Some((_, text)) = BUNDLED.iter().find(|(n, _)| *n == name) else {
            let names: Vec<&str> = BUNDLED.iter().map(|(n, _)| *n).collect();
            return Err(crate::exit::tag(
                crate::exit::Exit::BadInput,
                anyhow::anyhow!("no bundled case `{name}` (bundled: {})", names.join(", ")),
            ));
        };
        print!("{text}");
        return Ok(());
    }
    for (name, text) in BUNDLED {
        let d = Case::from_toml(text)
            .map(|c| c.description)
            .unwrap_or_default();
        println!("{name:24} {d}");
    }
    Ok(())
}

pub(super) fn diverge(a: DivergeArgs) -> Result<()> {
    let file = |p: PathBuf| if p.is_dir() { p.join("digests.csv") } else { p };
    let da = read_digests(&file(a.a))?;
    let db = read_digests(&file(a.b))?;
    match first_divergence(&da, &db) {
        (Some(step), _) => {
            println!("runs diverge first at step {step}");
            anyhow::bail!("digests differ from step {step}")
        }
        (None, n) => {
            println!("identical at all {n} common steps");
            Ok(())
        }
    }
}

pub(super) fn bench(a: BenchArgs) -> Result<()> {
    if a.steps == 0 {
        return Err(crate::exit::tag(
            crate::exit::Exit::BadInput,
            anyhow::anyhow!("--steps 0 times nothing: at least 1 step"),
        ));
    }
    let warmup_ok = a.warmup >= 0.0 && a.warmup.is_finite();
    if !warmup_ok {
        return Err(crate::exit::tag(
            crate::exit::Exit::BadInput,
            anyhow::anyhow!("--warmup {} must be 0 or more seconds", a.warmup),
        ));
    }
    if a.cases {
        if !(a.span > 0.0 && a.span <= 1e3) {
            return Err(crate::exit::tag(
                crate::exit::Exit::BadInput,
                anyhow::anyhow!("--span {}: give 0 < span <= 1000 simulated seconds", a.span),
            ));
        }
        let more = a.threads.count()?.unwrap_or(2);
        let counts: Vec<usize> = if more > 1 { vec![1, more] } else { vec![1] };
        let rows = crate::bench::cases::bench_cases(&counts, a.warmup, a.span)?;
        print!("{}", crate::bench::cases::table(&rows));
        return Ok(());
    }
    let mut c = Case::load_with(&a.case, &a.sets)?;
    if let Some(p) = a.preconditioner {
        c.solver.preconditioner = p;
    }
    if let Some(t) = a.tolerance {
        c.solver.cg_tolerance = t;
    }
    c.validate()?;
    let refuse = |m: &str| crate::exit::tag(crate::exit::Exit::BadInput, anyhow::anyhow!("{m}"));
    if c.is_3d() && (a.spmv || a.depth.is_some()) {
        return Err(refuse("--spmv and --depth are for 2D cases: the case is 3D (`geometry.tank_depth`); time it with `mps bench CASE`"));
    }
    let mut a = a;
    if a.l0.is_empty() {
        a.l0 = if c.is_3d() {
            vec![c.geometry.l0]
        } else {
            vec![0.005, 0.0038, 0.0025, 0.0017]
        };
    }
    if a.spmv {
        let rows: Vec<_> =
            a.l0.iter()
                .map(|&l| crate::bench::spmv::spmv_limit(&c, l, a.steps))
                .collect::<Result<_>>()?;
        crate::bench::spmv::print_table(&rows);
        return Ok(());
    }
    let exec = crate::run::threads::Threads::new(a.threads.count()?.unwrap_or(1))?;
    println!("{} thread(s)", exec.count());
    let mut rows = Vec::new();
    if a.schemes {
        rows = crate::bench::bench_schemes(&c, a.l0[0], a.warmup, a.steps, &exec)?;
    } else if let Some(depth) = a.depth {
        for l in a.l0 {
            rows.push(crate::bench::box3d::bench_box(
                &c,
                (l, depth),
                a.warmup,
                a.steps,
                &exec,
            )?);
        }
    } else {
        for l in a.l0 {
            rows.push(crate::bench::bench_after(&c, l, a.warmup, a.steps, &exec)?);
        }
    }
    crate::bench::print_table(&rows);
    Ok(())
}

/// `--preconditioner` read as `solver.preconditioner` is in a case file.
fn preconditioner(s: &str) -> Result<Preconditioner, String> {
    use serde::de::{value::StrDeserializer, Deserialize};
    let de = StrDeserializer::<serde::de::value::Error>::new(s);
    Preconditioner::deserialize(de).map_err(|e| e.to_string())
}
