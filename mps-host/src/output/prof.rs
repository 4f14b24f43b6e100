//! `.prof` particle files, the plain-text format of the MPS textbook codes:
//!
//! ```text
//! 0.0            <- time (s)
//! 3              <- number of particles N
//! 0 0.1 0.2 0 0 0 0   <- N lines: type x y z u v w
//! ...
//! ```
//!
//! Two numberings of `type` are in use, and they differ only for fluid and ghost
//! particles:
//!
//! | particle | textbook `mps.c` (Koshizuka lab) | MPS-Basic (C++) | `mps` kind |
//! |----------|------------------|-----------------|---------------------|
//! | ghost    | -1               | 0               | `Retired` (3)       |
//! | fluid    | 0                | 1               | `Fluid` (0)         |
//! | wall     | 2                | 2               | `Wall` (1)          |
//! | dummy    | 3                | 3               | `Dummy` (2)         |
//!
//! [`write()`] uses the textbook numbering unless told otherwise. [`read`] recognises
//! the numbering: a file with a type `1` is MPS-Basic (type `0` is then a ghost), any
//! other file is textbook; a file with both `-1` and `1` is refused as ambiguous.
//! `z` and `w` are written as 0 and ignored on reading (the solver is 2-D).

use super::files::write_atomic;
use super::snapshot::Snapshot;
use anyhow::{bail, Context, Result};
use mps_nostd::Kind;
use std::fmt::Write as _;
use std::path::Path;

/// Which numbering of the `type` column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Dialect {
    /// Textbook `mps.c`: ghost -1, fluid 0, wall 2, dummy 3.
    Textbook,
    /// MPS-Basic: ghost 0, fluid 1, wall 2, dummy 3.
    MpsBasic,
}

impl Dialect {
    /// The `type` code of `kind`.
    pub fn code(self, kind: Kind) -> i32 {
        match (self, kind) {
            (Dialect::Textbook, Kind::Fluid) => 0,
            (Dialect::Textbook, Kind::Retired) => -1,
            (Dialect::MpsBasic, Kind::Fluid) => 1,
            (Dialect::MpsBasic, Kind::Retired) => 0,
            (_, Kind::Wall) => 2,
            (_, Kind::Dummy) => 3,
        }
    }

    /// The kind of `type` code `code`.
    pub fn kind(self, code: i32) -> Option<Kind> {
        match (self, code) {
            (Dialect::Textbook, -1) | (Dialect::MpsBasic, 0) => Some(Kind::Retired),
            (Dialect::Textbook, 0) | (Dialect::MpsBasic, 1) => Some(Kind::Fluid),
            (_, 2) => Some(Kind::Wall),
            (_, 3) => Some(Kind::Dummy),
            _ => None,
        }
    }
}

/// One particle of a `.prof` file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Particle {
    /// Kind (ghosts read as [`Kind::Retired`]: skip them when starting a run).
    pub kind: Kind,
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Velocity x (m/s).
    pub u: f64,
    /// Velocity y (m/s).
    pub v: f64,
}

/// The contents of a `.prof` file.
#[derive(Clone, Debug, PartialEq)]
pub struct Prof {
    /// Time (s).
    pub time: f64,
    /// The particles, in file order.
    pub particles: Vec<Particle>,
    /// The numbering the file was read with.
    pub dialect: Dialect,
}

/// The `.prof` text of `particles` at `time`.
pub fn to_string(time: f64, particles: &[Particle], dialect: Dialect) -> String {
    let mut out = String::with_capacity(particles.len() * 80 + 32);
    let _ = writeln!(out, "{time:e}");
    let _ = writeln!(out, "{}", particles.len());
    for p in particles {
        let _ = writeln!(
            out,
            "{} {:e} {:e} 0 {:e} {:e} 0",
            dialect.code(p.kind),
            p.x,
            p.y,
            p.u,
            p.v
        );
    }
    out
}

/// The particles of a CSV snapshot.
pub fn from_snapshot(s: &Snapshot) -> Vec<Particle> {
    (0..s.len())
        .map(|i| Particle {
            kind: s.kind[i],
            x: s.x[i],
            y: s.y[i],
            u: s.u[i],
            v: s.v[i],
        })
        .collect()
}

/// Writes `path` atomically.
pub fn write(path: &Path, time: f64, particles: &[Particle], dialect: Dialect) -> Result<()> {
    write_atomic(path, to_string(time, particles, dialect).as_bytes())
}

/// Parses `.prof` text with the numbering recognised as described in the module docs,
/// or with `dialect` if given.
pub fn parse(text: &str, dialect: Option<Dialect>) -> Result<Prof> {
    // Tokens with their line numbers; blank lines are allowed anywhere.
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, first) = lines.next().context(".prof file is empty: no time line")?;
    let time: f64 = first
        .trim()
        .parse()
        .with_context(|| format!("line 1: time `{}` is not a number", first.trim()))?;
    if !time.is_finite() {
        bail!("line 1: time {time} is not finite");
    }
    let (k, second) = lines
        .next()
        .context(".prof file has no particle-count line")?;
    let count: usize = second.trim().parse().with_context(|| {
        format!(
            "line {}: particle count `{}` is not a non-negative integer",
            k + 1,
            second.trim()
        )
    })?;
    let most = crate::bounded::MAX_PARTICLES;
    if count > most {
        bail!(
            "line {}: {count} particles; a run takes at most {most}",
            k + 1
        );
    }
    let mut rows: Vec<(usize, i32, [f64; 4])> = Vec::with_capacity(count.min(1 << 24));
    for (k, line) in lines {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() < 7 {
            bail!(
                "line {}: {} fields, expected 7 (type x y z u v w)",
                k + 1,
                f.len()
            );
        }
        let code: i32 = f[0]
            .parse()
            .with_context(|| format!("line {}: type `{}` is not an integer", k + 1, f[0]))?;
        let mut v = [0.0f64; 4];
        for (slot, c) in v.iter_mut().zip([1usize, 2, 4, 5]) {
            *slot = f[c]
                .parse()
                .with_context(|| format!("line {}: `{}` is not a number", k + 1, f[c]))?;
            if !slot.is_finite() {
                bail!("line {}: value {} is not finite", k + 1, f[c]);
            }
        }
        for (c, name) in [(3, "z"), (6, "w")] {
            let zero = f[c].parse::<f64>().is_ok_and(|z| z == 0.0);
            if !zero {
                bail!(
                    "line {}: {name} = `{}`: the particles of a 2D run lie in z = 0 and move in x-y",
                    k + 1,
                    f[c]
                );
            }
        }
        rows.push((k + 1, code, v));
    }
    if rows.len() != count {
        bail!(
            "the count line says {count} particles but {} lines follow",
            rows.len()
        );
    }
    let dialect = match dialect {
        Some(d) => d,
        None => {
            let has = |c: i32| rows.iter().any(|r| r.1 == c);
            match (has(-1), has(1)) {
                (true, true) => bail!(
                    "types -1 (textbook ghost) and 1 (MPS-Basic fluid) both occur: numbering unknown"
                ),
                (false, true) => Dialect::MpsBasic,
                _ => Dialect::Textbook,
            }
        }
    };
    let particles = rows
        .into_iter()
        .map(|(line, code, [x, y, u, v])| {
            let kind = dialect.kind(code).with_context(|| {
                format!(
                    "line {line}: type {code} is not a particle type in the {dialect:?} numbering"
                )
            })?;
            Ok(Particle { kind, x, y, u, v })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Prof {
        time,
        particles,
        dialect,
    })
}

/// Reads a `.prof` file (numbering recognised, see the module docs).
pub fn read(path: &Path) -> Result<Prof> {
    let text = crate::bounded::text(path, crate::bounded::PARTICLES, "particle file")?;
    parse(&text, None).with_context(|| format!("in {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<Particle> {
        let kinds = [
            Kind::Fluid,
            Kind::Wall,
            Kind::Dummy,
            Kind::Retired,
            Kind::Fluid,
        ];
        kinds
            .iter()
            .enumerate()
            .map(|(i, &kind)| Particle {
                kind,
                x: 0.1 * i as f64 + 1.0 / 3.0,
                y: -0.05 * i as f64,
                u: 1e-9 * i as f64,
                v: -std::f64::consts::PI * i as f64,
            })
            .collect()
    }

    #[test]
    fn round_trip_both_dialects() {
        for d in [Dialect::Textbook, Dialect::MpsBasic] {
            let text = to_string(0.375, &sample(), d);
            let back = parse(&text, None).unwrap();
            assert_eq!(back.time, 0.375);
            assert_eq!(back.dialect, d);
            assert_eq!(back.particles, sample(), "{d:?}");
        }
    }

    #[test]
    fn round_trip_through_file() {
        let path = std::env::temp_dir().join(format!("mps-prof-{}.prof", std::process::id()));
        write(&path, 1.5, &sample(), Dialect::Textbook).unwrap();
        let back = read(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(back.time, 1.5);
        assert_eq!(back.particles, sample());
    }

    #[test]
    fn textbook_file_reads() {
        let text = "0.0\n3\n0 0.1 0.2 0.0 1.0 2.0 0.0\n2 0 0 0 0 0 0\n3 -0.1 -0.1 0 0 0 0\n";
        let p = parse(text, None).unwrap();
        assert_eq!(p.dialect, Dialect::Textbook);
        let kinds: Vec<Kind> = p.particles.iter().map(|p| p.kind).collect();
        assert_eq!(kinds, [Kind::Fluid, Kind::Wall, Kind::Dummy]);
        assert_eq!(p.particles[0].u, 1.0);
        assert_eq!(p.particles[0].v, 2.0);
    }

    #[test]
    fn bad_files_are_refused() {
        assert!(parse("", None).is_err());
        assert!(parse("0\n", None).is_err());
        assert!(parse("0\n2\n0 0 0 0 0 0 0\n", None).is_err(), "count");
        assert!(parse("0\n1\n0 0 0 0 0 0\n", None).is_err(), "fields");
        assert!(parse("0\n1\n7 0 0 0 0 0 0\n", None).is_err(), "type");
        assert!(parse("0\n1\n0 nan 0 0 0 0 0\n", None).is_err(), "nan");
        assert!(parse("0\n2\n-1 0 0 0 0 0 0\n1 0 0 0 0 0 0\n", None).is_err());
        assert!(parse("x\n0\n", None).is_err());
        assert!(parse("0\n-3\n", None).is_err());
        let e = parse("0\n1\n0 0 0 0.5 0 0 0\n", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("z = `0.5`"), "{e}");
        let e = parse("0\n1\n0 0 0 0 0 0 1e-3\n", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("w = `1e-3`"), "{e}");
        let e = parse("0\n4000001\n", None).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("at most 4000000"), "{e}");
    }
}
