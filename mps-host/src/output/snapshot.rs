//! A particle snapshot: the columns of `particles_NNNNNN.csv` (written with each
//! ParaView `.vtu`), read back by `mps plot` and `mps export-prof`.

use super::csv::Table;
use anyhow::Result;
use mps_nostd::{Kind, Solver};
use std::path::Path;

/// The header of a snapshot CSV.
/// Units in the names (m, m/s, Pa); `n` is the particle number density (1).
pub const HEADER: &str = "id,kind,x_m,y_m,u_m_s,v_m_s,p_Pa,n,surface";

/// The header of a 3D snapshot CSV: [`HEADER`] with z and its velocity `w` after `y`
/// and `v`.
pub const HEADER_3D: &str = "id,kind,x_m,y_m,z_m,u_m_s,v_m_s,w_m_s,p_Pa,n,surface";

/// The largest coordinate (m) a snapshot may hold: [`Snapshot::checked`].
pub const LARGEST_POSITION: f64 = 1e6;
/// The largest velocity component (m/s) a snapshot may hold: [`Snapshot::checked`].
pub const LARGEST_SPEED: f64 = 1e6;

/// The particle columns of one snapshot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Kind of each particle.
    pub kind: Vec<Kind>,
    /// x (m).
    pub x: Vec<f64>,
    /// y (m).
    pub y: Vec<f64>,
    /// z (m): 3D only, empty in 2D.
    pub z: Vec<f64>,
    /// Velocity z (m/s): 3D only, empty in 2D.
    pub w: Vec<f64>,
    /// Velocity x (m/s).
    pub u: Vec<f64>,
    /// Velocity y (m/s).
    pub v: Vec<f64>,
    /// Pressure (Pa).
    pub p: Vec<f64>,
    /// Particle number density.
    pub n: Vec<f64>,
    /// On the free surface.
    pub surface: Vec<bool>,
}

impl Snapshot {
    /// The current state of `s`.
    pub fn from_solver<const D: usize>(s: &Solver<D>) -> Self {
        let n = s.len();
        let third = |a: &[f64]| if D == 3 { a[..n].to_vec() } else { Vec::new() };
        Snapshot {
            kind: (0..n).map(|i| s.kind(i)).collect(),
            x: s.x()[..n].to_vec(),
            y: s.y()[..n].to_vec(),
            z: third(s.z()),
            w: third(s.w()),
            u: s.u()[..n].to_vec(),
            v: s.v()[..n].to_vec(),
            p: s.pressure()[..n].to_vec(),
            n: s.number_density()[..n].to_vec(),
            surface: (0..n).map(|i| s.is_surface(i)).collect(),
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.kind.len()
    }

    /// No particles.
    pub fn is_empty(&self) -> bool {
        self.kind.is_empty()
    }

    /// A five-particle snapshot of every kind, for tests.
    #[cfg(test)]
    pub(crate) fn sample() -> Self {
        Snapshot {
            kind: vec![
                Kind::Fluid,
                Kind::Wall,
                Kind::Dummy,
                Kind::Retired,
                Kind::Fluid,
            ],
            x: vec![0.0, 0.1, 0.2, 0.3, 0.4],
            y: vec![1.0, 1.1, 1.2, 1.3, 1.4],
            z: Vec::new(),
            w: Vec::new(),
            u: vec![0.5, -0.5, 0.0, 0.0, 2.0],
            v: vec![-1.0, 0.0, 0.0, 0.0, 3.0],
            p: vec![100.0, 200.0, 0.0, 0.0, 0.0],
            n: vec![6.5, 6.6, 6.7, 0.0, 3.0],
            surface: vec![false, false, false, false, true],
        }
    }

    /// Writes the CSV of the state of `s` into `out`, row by row (header [`HEADER`],
    /// one row per particle; in 3D [`HEADER_3D`]).
    pub fn write_csv<const D: usize>(
        s: &Solver<D>,
        out: &mut dyn std::io::Write,
    ) -> std::io::Result<()> {
        let (x, y, z) = (s.x(), s.y(), s.z());
        let (u, v, w) = (s.u(), s.v(), s.w());
        let (p, n) = (s.pressure(), s.number_density());
        writeln!(out, "{}", if D == 3 { HEADER_3D } else { HEADER })?;
        for i in 0..s.len() {
            let (k, f) = (s.kind(i).code(), u8::from(s.is_surface(i)));
            if D == 3 {
                writeln!(
                    out,
                    "{i},{k},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{f}",
                    x[i], y[i], z[i], u[i], v[i], w[i], p[i], n[i]
                )?;
            } else {
                writeln!(
                    out,
                    "{i},{k},{:e},{:e},{:e},{:e},{:e},{:e},{f}",
                    x[i], y[i], u[i], v[i], p[i], n[i]
                )?;
            }
        }
        Ok(())
    }

    /// Parses the text of a snapshot CSV (columns found by name; `z` and `w` when the
    /// file has them).
    pub fn parse_csv(text: &str, source: &str) -> Result<Self> {
        let t = Table::parse(text, source)?;
        let kinds = t.numbers_of(&["kind"])?;
        let mut kind = Vec::with_capacity(kinds.len());
        for (k, code) in kinds.into_iter().enumerate() {
            if !(0.0..=3.0).contains(&code) || code.fract() != 0.0 {
                anyhow::bail!("{source}: row {}: kind {code} is not 0, 1, 2 or 3", k + 1);
            }
            kind.push(Kind::from_code(code as u32));
        }
        let has = |c: &str| t.columns().iter().any(|h| h == c);
        let (z, w) = if has("z_m") && has("w_m_s") {
            (t.numbers_of(&["z_m"])?, t.numbers_of(&["w_m_s"])?)
        } else {
            (Vec::new(), Vec::new())
        };
        Ok(Snapshot {
            kind,
            x: t.numbers_of(&["x", "x_m"])?,
            y: t.numbers_of(&["y", "y_m"])?,
            z,
            w,
            u: t.numbers_of(&["u", "u_m_s"])?,
            v: t.numbers_of(&["v", "v_m_s"])?,
            p: t.numbers_of(&["p", "p_Pa"])?,
            n: t.numbers_of(&["n"])?,
            surface: t
                .numbers_of(&["surface"])?
                .into_iter()
                .map(|s| s != 0.0)
                .collect(),
        })
    }

    /// Reads a snapshot CSV; a file cut short (its last line without a newline: mps
    /// writes every snapshot whole) is refused, and so is what [`Snapshot::checked`]
    /// refuses.
    pub fn read_csv(path: &Path) -> Result<Self> {
        let text = crate::bounded::text(path, crate::bounded::PARTICLES, "snapshot")?;
        let source = path.display().to_string();
        if !text.is_empty() && !text.ends_with('\n') {
            anyhow::bail!("{source}: the last line has no newline: the file is cut short");
        }
        Snapshot::parse_csv(&text, &source)?.checked(&source)
    }

    /// `self` when every value is one a run writes: finite, positions within
    /// [`LARGEST_POSITION`] and speeds within [`LARGEST_SPEED`] (a run retires a
    /// particle that leaves its domain and stops when its step cannot hold the
    /// flow); otherwise an error naming `source`, the particle and the field.
    pub fn checked(self, source: &str) -> Result<Self> {
        let fields: [(&str, &[f64], f64); 8] = [
            ("x", &self.x, LARGEST_POSITION),
            ("y", &self.y, LARGEST_POSITION),
            ("z", &self.z, LARGEST_POSITION),
            ("u", &self.u, LARGEST_SPEED),
            ("v", &self.v, LARGEST_SPEED),
            ("w", &self.w, LARGEST_SPEED),
            ("p", &self.p, f64::MAX),
            ("n", &self.n, f64::MAX),
        ];
        for (name, values, largest) in fields {
            if let Some(i) = values
                .iter()
                .position(|v| !v.is_finite() || v.abs() > largest)
            {
                anyhow::bail!(
                    "{source}: particle {i}: {name} = {:e} is not a value a run writes (finite, at most {largest:e} in size)",
                    values[i]
                );
            }
        }
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip() {
        let snap = Snapshot::sample();
        let mut text = format!("{HEADER}\n");
        for i in 0..snap.len() {
            text += &format!(
                "{},{},{:e},{:e},{:e},{:e},{:e},{:e},{}\n",
                i,
                snap.kind[i].code(),
                snap.x[i],
                snap.y[i],
                snap.u[i],
                snap.v[i],
                snap.p[i],
                snap.n[i],
                u8::from(snap.surface[i])
            );
        }
        assert_eq!(Snapshot::parse_csv(&text, "s").unwrap(), snap);
        assert!(Snapshot::parse_csv("id,kind,x\n0,0,1\n", "s").is_err());
        assert!(Snapshot::parse_csv(&text.replace("\n1,1,", "\n1,7,"), "s").is_err());
    }
}
