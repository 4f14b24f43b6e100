//! `[[geometry.polygons]]`: a solid bounded by a closed polyline, its vertices inline or
//! from a CSV file, and the checks of its shape; the case's use of the solids is in
//! `case/bodies.rs`.

use crate::case::range::{num, within};
use crate::output::csv::Table;
use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Most vertices a polygon may have.
pub const MAX_VERTICES: usize = 10_000;

/// `[[geometry.polygons]]`: a solid bounded by the closed polyline through `points`
/// (the last point joins the first): a sloped bed, a breakwater, a wall of any shape.
/// The vertices are given inline or in a CSV `file` (columns `x`, `y` or `x_m`, `y_m`;
/// `#` comments), which [`PolygonSpec::load_file`] reads into `points` when the case
/// is loaded.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PolygonSpec {
    /// Vertices `[x, y]` (m), in order around the solid.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<[f64; 2]>,
    /// A CSV file of the vertices, relative to the case file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// The file the points were read from (absolute), for the run's provenance.
    #[serde(skip)]
    pub read_from: Option<PathBuf>,
}

impl PolygonSpec {
    /// Reads `file` (relative to `base`) into `points` and clears it, so that the case
    /// written with a run holds its vertices inline; `key` names the polygon. A polygon
    /// must have exactly one of `points` and `file`.
    pub fn load_file(&mut self, key: &str, base: &Path) -> Result<()> {
        let Some(file) = self.file.take() else {
            return Ok(());
        };
        if !self.points.is_empty() {
            bail!("`{key}` has both `points` and `file`: give one of them");
        }
        let path = std::path::absolute(base.join(&file))
            .with_context(|| format!("resolving `{key}.file` = {file}"))?;
        let read = || -> Result<Vec<[f64; 2]>> {
            let mut text =
                crate::bounded::text(&path, crate::bounded::TEXT, &format!("`{key}.file`"))?;
            // A hand-written file may end without a newline: its last vertex counts.
            if !text.ends_with('\n') {
                text.push('\n');
            }
            let t = Table::parse(&text, &path.display().to_string())?;
            let xs = t.numbers_of(&["x", "x_m"])?;
            let ys = t.numbers_of(&["y", "y_m"])?;
            Ok(xs.into_iter().zip(ys).map(|(x, y)| [x, y]).collect())
        };
        self.points = read().with_context(|| format!("`{key}.file` = {file}"))?;
        self.read_from = Some(path);
        Ok(())
    }
}

/// A polygon is 3 to [`MAX_VERTICES`] finite points inside the tank, encloses at least
/// `l0^2`, and no two of its edges cross.
pub(crate) fn check_polygon(key: &str, p: &[[f64; 2]], w: f64, h: f64, l0: f64) -> Result<()> {
    if p.is_empty() {
        bail!("`{key}` has no vertices: give `points = [[x, y], ...]` or `file = \"PATH.csv\"`");
    }
    if p.len() < 3 || p.len() > MAX_VERTICES {
        bail!(
            "`{key}.points` has {} points: a polygon needs 3 to {MAX_VERTICES}",
            p.len()
        );
    }
    for (k, v) in p.iter().enumerate() {
        within(&format!("{key}.points[{k}][0]"), v[0], 0.0, w)?;
        within(&format!("{key}.points[{k}][1]"), v[1], 0.0, h)?;
    }
    let n = p.len();
    for a in 0..n {
        for b in a + 1..n {
            let adjacent = b == a + 1 || (a == 0 && b == n - 1);
            if !adjacent && crosses(p[a], p[(a + 1) % n], p[b], p[(b + 1) % n]) {
                bail!(
                    "`{key}.points`: edge {a}-{} crosses edge {b}-{}: the polygon must not cross itself",
                    (a + 1) % n,
                    (b + 1) % n
                );
            }
        }
    }
    let area = 0.5
        * (0..n)
            .map(|k| {
                let (a, b) = (p[k], p[(k + 1) % n]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum::<f64>();
    if area.abs() < l0 * l0 {
        bail!(
            "`{key}.points` enclose {} m^2: less than l0^2 = {} m^2 (points on one line?)",
            num(area.abs()),
            num(l0 * l0)
        );
    }
    Ok(())
}

/// Whether segments `ab` and `cd` share a point.
fn crosses(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        let v = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
        v.partial_cmp(&0.0).map_or(0, |o| o as i32)
    };
    let on = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        r[0] >= p[0].min(q[0])
            && r[0] <= p[0].max(q[0])
            && r[1] >= p[1].min(q[1])
            && r[1] <= p[1].max(q[1])
    };
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    if o1 != o2 && o3 != o4 {
        return true;
    }
    (o1 == 0 && on(a, b, c))
        || (o2 == 0 && on(a, b, d))
        || (o3 == 0 && on(c, d, a))
        || (o4 == 0 && on(c, d, b))
}
