//! Replays a case that `mps export-core` wrote (`core.json`, `particles.csv`) with the
//! core in this build's precision, writing at every output interval the front `Z / L`,
//! the share of interior fluid particles at `P = 0` and the floor pressure over
//! `rho g h` (the host's definitions, `mps-host/src/measure/rest.rs`); or compares two
//! such files.
//!
//! ```text
//! mps-replay DIR OUT.csv                 run DIR's case, write OUT.csv (t, T, Z/L,
//!                                        interior P = 0 share, floor p / rho g h)
//! mps-replay compare A.csv B.csv T0 T1 [MAX [CHECKS]]
//!                                        largest |Z_A - Z_B| / L over T in [T0, T1],
//!                                        failing above MAX; CHECKS, a comma list:
//!                                        `holes` fails when B's mean interior P = 0
//!                                        share is above A's, `floor` when B's mean
//!                                        floor ratio is further from 1 than A's
//! ```

// `Real` is f64, or f32 with the `f32` feature: the casts to f64 are needed in the one
// build and the same type in the other.
#![allow(clippy::unnecessary_cast)]

use mps_nostd::{Capacity, Kind, Params, Real, Solver};
use serde::Deserialize;
use std::process::ExitCode;

/// What `mps export-core` writes into `core.json`.
#[derive(Deserialize)]
struct CoreFile {
    case: String,
    dimension: usize,
    params: Params,
    end: f64,
    output_interval: f64,
    release: f64,
    length: f64,
    gravity: f64,
    column: Option<[f64; 4]>,
    start_digest: String,
}

/// One particle of `particles.csv`: kind code, position, velocity.
type Particle = (u32, [Real; 3], [Real; 3]);

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let done = match args.as_slice() {
        [cmd, a, b, t0, t1] if cmd == "compare" => compare(a, b, t0, t1, None, ""),
        [cmd, a, b, t0, t1, max] if cmd == "compare" => compare(a, b, t0, t1, Some(max), ""),
        [cmd, a, b, t0, t1, max, checks] if cmd == "compare" => {
            compare(a, b, t0, t1, Some(max), checks)
        }
        [dir, out] => replay(dir, out),
        _ => Err(
            "usage: mps-replay DIR OUT.csv | mps-replay compare A.csv B.csv T0 T1 [MAX [CHECKS]]"
                .into(),
        ),
    };
    match done {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mps-replay: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Reads `path` or says which file could not be read.
fn read(path: &str) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))
}

/// Runs the case of `dir` and writes its front rows to `out`.
fn replay(dir: &str, out: &str) -> Result<(), String> {
    let core: CoreFile = serde_json::from_str(&read(&format!("{dir}/core.json"))?)
        .map_err(|e| format!("{dir}/core.json: {e}"))?;
    let mut particles = Vec::new();
    for (n, line) in read(&format!("{dir}/particles.csv"))?
        .lines()
        .enumerate()
        .skip(1)
    {
        let f: Vec<&str> = line.split(',').collect();
        let bad = || format!("{dir}/particles.csv line {}: {line}", n + 1);
        let num = |k: usize| {
            f.get(k)
                .and_then(|v| v.parse::<Real>().ok())
                .ok_or_else(bad)
        };
        let kind = f
            .first()
            .and_then(|v| v.parse::<u32>().ok())
            .ok_or_else(bad)?;
        particles.push((
            kind,
            [num(1)?, num(2)?, num(3)?],
            [num(4)?, num(5)?, num(6)?],
        ));
    }
    match core.dimension {
        2 => run::<2>(&core, &particles, out),
        3 => run::<3>(&core, &particles, out),
        d => Err(format!("{dir}/core.json: dimension {d}")),
    }
}

/// [`replay`] in `D` dimensions.
fn run<const D: usize>(core: &CoreFile, particles: &[Particle], out: &str) -> Result<(), String> {
    let mut p = core.params;
    let floor = mps_nostd::real::DEFAULT_CG_TOLERANCE;
    if core::mem::size_of::<Real>() == 4 && p.cg_tolerance < floor {
        // Below the f32 default the PPE's CG does not converge (tests/firmware/README.md).
        println!(
            "cg_tolerance {} raised to the f32 default {floor}",
            p.cg_tolerance
        );
        p.cg_tolerance = floor;
    }
    let cap = Capacity::for_particles(particles.len(), &p);
    let (mut f, mut u) = (vec![0.0; cap.f64_words()], vec![0; cap.index_words()]);
    let mut s = Solver::<D>::new(p, cap, &mut f, &mut u).map_err(|e| e.to_string())?;
    for &(kind, r, v) in particles {
        s.add_at(Kind::from_code(kind), r, v)
            .map_err(|e| e.to_string())?;
    }
    s.prepare().map_err(|e| e.to_string())?;
    let start = format!("{:016x}", s.digest());
    let precision = core::mem::size_of::<Real>() * 8;
    println!(
        "{}: {} particles, f{precision}, start digest {start} (export: {})",
        core.case,
        s.len(),
        core.start_digest
    );
    let tscale = (2.0 * core.gravity / core.length).sqrt();
    let dt = p.dt as f64;
    let eps = 1e-6 * dt;
    let mut rows = String::from("t,T,front,interior_p0,floor\n");
    let mut next = 0.0;
    let mut record = |s: &Solver<D>| {
        let t = s.time() as f64;
        if t >= next - eps {
            let fluid = || (0..s.len()).filter(|&i| s.kind(i) == Kind::Fluid);
            let front = fluid().map(|i| s.x()[i] as f64).fold(f64::MIN, f64::max);
            let interior: Vec<usize> = fluid().filter(|&i| !s.is_surface(i)).collect();
            let zero = interior.iter().filter(|&&i| s.pressure()[i] == 0.0).count();
            let p0 = zero as f64 / interior.len().max(1) as f64;
            let floor = core.column.map_or(0.0, |c| floor_ratio(s, c, core));
            let t_star = (t - core.release) * tscale;
            let z = front / core.length;
            rows += &format!("{t},{t_star},{z},{p0},{floor}\n");
            next += core.output_interval;
        }
    };
    record(&s);
    while (s.time() as f64) < core.end - eps {
        s.step().map_err(|e| format!("{e} at t = {}", s.time()))?;
        record(&s);
    }
    std::fs::write(out, rows).map_err(|e| format!("{out}: {e}"))?;
    println!(
        "{} steps to t = {}, digest {:016x} -> {out}",
        s.steps(),
        s.time(),
        s.digest()
    );
    Ok(())
}

/// The mean floor pressure over `rho g h` of the fluid particles of the bottom row
/// inside column `[x, y, width, height]`, three spacings in from its sides (the host's
/// `floor_pressure_ratio`).
fn floor_ratio<const D: usize>(s: &Solver<D>, [x0, y0, w, h]: [f64; 4], core: &CoreFile) -> f64 {
    let l0 = core.params.l0 as f64;
    let rho = core.params.density as f64;
    let (mut p, mut hydro) = (0.0, 0.0);
    for i in 0..s.len() {
        let (x, y) = (s.x()[i] as f64, s.y()[i] as f64);
        let inside = x > x0 + 3.0 * l0 && x < x0 + w - 3.0 * l0;
        if s.kind(i) == Kind::Fluid && y < y0 + l0 && inside {
            p += s.pressure()[i] as f64;
            hydro += rho * core.gravity * (y0 + h - y);
        }
    }
    if hydro > 0.0 {
        p / hydro
    } else {
        0.0
    }
}

/// The rows of a replay's file: `[t, T, Z/L, interior P = 0 share, floor ratio]`.
fn table(path: &str) -> Result<Vec<[f64; 5]>, String> {
    let mut v = Vec::new();
    for line in read(path)?.lines().skip(1) {
        let f: Vec<f64> = line.split(',').filter_map(|x| x.parse().ok()).collect();
        match f.as_slice() {
            &[t, ts, z, p0, floor] => v.push([t, ts, z, p0, floor]),
            _ => return Err(format!("{path}: {line}")),
        }
    }
    Ok(v)
}

/// The mean of column `c` of `rows` with `T` in `[t0, t1]`.
fn mean(rows: &[[f64; 5]], c: usize, (t0, t1): (f64, f64)) -> f64 {
    let inside: Vec<f64> = rows
        .iter()
        .filter(|r| (t0..=t1).contains(&r[1]))
        .map(|r| r[c])
        .collect();
    inside.iter().sum::<f64>() / inside.len().max(1) as f64
}

/// `Z` of the rows `f` at `t`, linear between the two rows around it.
fn at(f: &[(f64, f64)], t: f64) -> Option<f64> {
    let k = f.windows(2).position(|w| w[0].0 <= t && t <= w[1].0)?;
    let ((t0, z0), (t1, z1)) = (f[k], f[k + 1]);
    Some(if t1 > t0 {
        z0 + (z1 - z0) * (t - t0) / (t1 - t0)
    } else {
        z0
    })
}

/// Prints the largest front difference of two runs over `T in [t0, t1]`: at every row of
/// the first, against the second's front interpolated to the same `T` (adaptive steps
/// put the two runs' rows at slightly different times); an error above `max`.
/// A check of `compare`: its name, what it measures, its column, and how far a mean is
/// from the ideal.
type Measure = (&'static str, &'static str, usize, fn(f64) -> f64);

fn compare(
    a: &str,
    b: &str,
    t0: &str,
    t1: &str,
    max: Option<&String>,
    checks: &str,
) -> Result<(), String> {
    let (ta, tb) = (table(a)?, table(b)?);
    let front = |t: &[[f64; 5]]| t.iter().map(|r| (r[1], r[2])).collect::<Vec<_>>();
    let (fa, fb) = (front(&ta), front(&tb));
    let (t0, t1): (f64, f64) = (
        t0.parse().map_err(|_| format!("T0: {t0}"))?,
        t1.parse().map_err(|_| format!("T1: {t1}"))?,
    );
    let (mut worst, mut when, mut n) = (0.0f64, 0.0, 0);
    for &(t, za) in fa.iter().filter(|r| (t0..=t1).contains(&r.0)) {
        let zb = at(&fb, t).ok_or_else(|| format!("{b} has no rows around T = {t}"))?;
        n += 1;
        if (za - zb).abs() > worst {
            (worst, when) = ((za - zb).abs(), t);
        }
    }
    if n == 0 {
        return Err(format!("no rows with T in [{t0}, {t1}]"));
    }
    println!("largest |dZ| / L over T in [{t0}, {t1}] ({n} rows): {worst:.4} at T = {when:.3}");
    let measures: [Measure; 2] = [
        ("holes", "interior P = 0 share", 3, |m| m),
        ("floor", "floor p / rho g h", 4, |m| (m - 1.0).abs()),
    ];
    for check in checks.split(',').filter(|c| !c.is_empty()) {
        if !measures.iter().any(|m| m.0 == check) {
            return Err(format!("CHECKS: {check} is not holes or floor"));
        }
    }
    let mut worse = Vec::new();
    for (check, name, c, off) in measures {
        let (ma, mb) = (mean(&ta, c, (t0, t1)), mean(&tb, c, (t0, t1)));
        println!("{name}, mean over the window: {ma:.4} ({a}), {mb:.4} ({b})");
        if checks.split(',').any(|x| x == check) && off(mb) > off(ma) {
            worse.push(format!("{name} {mb:.4} is worse than {ma:.4}"));
        }
    }
    if !worse.is_empty() {
        return Err(worse.join("; "));
    }
    match max.map(|m| m.parse::<f64>()) {
        Some(Ok(m)) if worst > m => Err(format!("{worst:.4} is above the tolerance {m}")),
        Some(Err(_)) => Err(format!("MAX: {}", max.map_or("", |m| m.as_str()))),
        _ => Ok(()),
    }
}
