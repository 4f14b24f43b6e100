//! `[[geometry.surfaces]]` (3D only): solids bounded by a closed triangulated surface,
//! read from an STL file (ASCII or binary, with the `stl_io` crate), and the 3D solids
//! of a case together ([`Solids3`]): the boxes of `geometry.obstacles` and the surfaces,
//! their lattice nodes, and the wall and dummy particles they become.
//!
//! A surface's nodes are found by casting a ray along +x through every row of lattice
//! nodes `(y_j, z_k)` of its bounding box: the nodes between the first and second
//! crossing, the third and fourth, ..., are inside (the even-odd rule). The ray is moved
//! `1e-7 l0` off the lattice in y and z so that it never runs along an edge.

use super::range::num;
use anyhow::{anyhow, bail, Context, Result};
use mps_nostd::particles::boxes::{BoxSolid, LayeredSolids};
use mps_nostd::particles::solids::node;
use mps_nostd::particles::Vec3;
use mps_nostd::{geometry::TankLayers, Error, Kind};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// Most triangles a surface may have.
pub const MAX_TRIANGLES: usize = 1_000_000;

/// A triangle's corners (m).
pub type Triangle = [Vec3; 3];

/// `[[geometry.surfaces]]`: a solid bounded by the closed surface of an STL file.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    /// The STL file, relative to the case file (absolute once the case is loaded).
    pub file: String,
    /// Added to every vertex (m): where the file's origin lies in the tank.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub offset: Vec3,
    /// The triangles read from `file`, moved by `offset`.
    #[serde(skip)]
    pub triangles: Vec<Triangle>,
    /// The file the triangles were read from, for the run's provenance.
    #[serde(skip)]
    pub read_from: Option<PathBuf>,
}

fn is_zero(v: &Vec3) -> bool {
    *v == [0.0; 3]
}

impl SurfaceSpec {
    /// Reads `file` (relative to `base`): refused, naming `key` and the file, when it is
    /// not a readable STL file, when its surface has holes, zero-area facets or facets
    /// turned the other way (`stl_io`'s `validate`), or when it has more than
    /// [`MAX_TRIANGLES`] facets.
    pub fn load_file(&mut self, key: &str, base: &Path) -> Result<()> {
        let path = std::path::absolute(base.join(&self.file))
            .with_context(|| format!("resolving `{key}.file` = {}", self.file))?;
        let what = || format!("`{key}.file` = {}", self.file);
        let mut f = std::fs::File::open(&path)
            .with_context(|| format!("{}: reading {}", what(), path.display()))?;
        let mesh = stl_io::read_stl(&mut f)
            .map_err(|e| anyhow!("{}: not a readable STL file: {e}", what()))?;
        if mesh.faces.is_empty() || mesh.faces.len() > MAX_TRIANGLES {
            bail!(
                "{}: {} facets; a surface needs 4 to {MAX_TRIANGLES}",
                what(),
                mesh.faces.len()
            );
        }
        mesh.validate().map_err(|e| {
            anyhow!("{}: the surface is not closed and consistently oriented (watertight, no zero-area facets): {e}", what())
        })?;
        let off = self.offset;
        let corner = |v: usize| {
            let p = mesh.vertices[v];
            [0, 1, 2].map(|c| f64::from(p[c]) + off[c])
        };
        self.triangles = mesh.faces.iter().map(|t| t.vertices.map(corner)).collect();
        self.file = path.to_string_lossy().into_owned();
        self.read_from = Some(path);
        Ok(())
    }

    /// The corners of least and greatest x, y, z of the triangles.
    pub fn bounds(&self) -> [Vec3; 2] {
        let mut b = [[f64::MAX; 3], [f64::MIN; 3]];
        for p in self.triangles.iter().flatten() {
            for c in 0..3 {
                b[0][c] = b[0][c].min(p[c]);
                b[1][c] = b[1][c].max(p[c]);
            }
        }
        b
    }
}

/// The lattice index range `[first, last]` of the nodes in `[lo, hi]` along one axis.
fn node_range(lo: f64, hi: f64, l0: f64) -> [i64; 2] {
    [
        (lo / l0 - 0.5).ceil() as i64,
        (hi / l0 - 0.5).floor() as i64,
    ]
}

/// The x at which the ray along +x through `(y, z)` crosses triangle `t`, if it does.
fn crossing(t: &Triangle, y: f64, z: f64) -> Option<f64> {
    let [a, b, c] = t;
    let det = (b[1] - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (b[2] - a[2]);
    if det == 0.0 {
        return None;
    }
    let u = ((y - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (z - a[2])) / det;
    let v = ((b[1] - a[1]) * (z - a[2]) - (y - a[1]) * (b[2] - a[2])) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0).then(|| a[0] + u * (b[0] - a[0]) + v * (c[0] - a[0]))
}

/// The lattice nodes `(i, j, k)` (at `(i + 1/2) l0`, ...) inside the closed surface
/// `triangles` with bounds `b`, by the even-odd rule along +x.
pub fn inside_nodes(triangles: &[Triangle], b: [Vec3; 2], l0: f64) -> HashSet<[i64; 3]> {
    let r = [0, 1, 2].map(|c| node_range(b[0][c], b[1][c], l0));
    let mut inside = HashSet::new();
    let mut xs = Vec::new();
    for k in r[2][0]..=r[2][1] {
        for j in r[1][0]..=r[1][1] {
            let (y, z) = (node(j, l0) + 1.3e-7 * l0, node(k, l0) + 0.7e-7 * l0);
            xs.clear();
            xs.extend(triangles.iter().filter_map(|t| crossing(t, y, z)));
            xs.sort_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                let [i0, i1] = node_range(pair[0], pair[1], l0);
                inside.extend((i0..=i1).map(|i| [i, j, k]));
            }
        }
    }
    inside
}

/// A surface's inside lattice nodes and their index ranges `[first, last]` per axis.
pub type NodeSet = (HashSet<[i64; 3]>, [[i64; 2]; 3]);

/// The 3D solids of a case: its boxes, then its surfaces' node sets, in key order;
/// a node belongs to the first solid holding it.
pub struct Solids3 {
    /// The obstacles.
    pub boxes: Vec<BoxSolid>,
    /// Each surface's inside nodes and node index ranges.
    pub surfaces: Vec<NodeSet>,
    /// The tank's inside `[width, height, depth]`.
    pub tank: Vec3,
    /// Lattice spacing (m).
    pub l0: f64,
}

impl Solids3 {
    /// The first solid (boxes first) holding node `ijk`.
    pub fn owner(&self, ijk: [i64; 3]) -> Option<usize> {
        let p = ijk.map(|c| node(c, self.l0));
        let boxed = self.boxes.iter().position(|b| b.contains(p));
        let surfaced = || self.surfaces.iter().position(|(s, _)| s.contains(&ijk));
        boxed.or_else(|| surfaced().map(|k| k + self.boxes.len()))
    }

    /// The lattice node of a lattice point `p` (a fluid particle's start).
    pub fn node_of(&self, p: Vec3) -> [i64; 3] {
        p.map(|c| (c / self.l0).floor() as i64)
    }

    /// Whether the lattice point `p` lies in a solid: a fluid box leaves it empty.
    pub fn occupied(&self, p: Vec3) -> bool {
        let ijk = self.node_of(p);
        self.boxes.iter().any(|b| b.contains(p))
            || self.surfaces.iter().any(|(s, _)| s.contains(&ijk))
    }

    /// Node index ranges `[first, last]` per axis of solid `k`.
    pub fn range(&self, k: usize) -> [[i64; 2]; 3] {
        match self.boxes.get(k) {
            Some(b) => b.cells(self.l0),
            None => self.surfaces[k - self.boxes.len()].1,
        }
    }

    /// How many solids.
    pub fn len(&self) -> usize {
        self.boxes.len() + self.surfaces.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether node `ijk` is open: inside the tank (or above it) and in no solid.
    fn open(&self, ijk: [i64; 3]) -> bool {
        let p = ijk.map(|c| node(c, self.l0));
        let inside = p[0] > 0.0 && p[0] < self.tank[0] && p[1] > 0.0;
        inside && p[2] > 0.0 && p[2] < self.tank[2] && self.owner(ijk).is_none()
    }

    /// Feeds every solid's particles to `sink`, solid by solid, x fastest, then y, then
    /// z: the nodes it owns within `layers.total()` of an open node, as wall or dummy by
    /// their layer (the tank's own layering; for boxes alone the same particles as the
    /// core's [`mps_nostd::particles::boxes::BoxSolids`]).
    pub fn particles(
        &self,
        layers: TankLayers,
        sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>,
    ) -> Result<(), Error> {
        let solids = LayeredSolids {
            count: self.len(),
            range: |k| self.range(k),
            owner: |ijk| self.owner(ijk),
            open: |ijk| self.open(ijk),
        };
        solids.particles(layers, self.l0, sink)
    }

    /// The nodes each solid owns; refused, naming both keys, when a node lies in two.
    pub fn check_apart(&self, keys: &[String]) -> Result<()> {
        for k in 0..self.len() {
            let [[i0, i1], [j0, j1], [k0, k1]] = self.range(k);
            let mut owned = 0usize;
            for n in k0..=k1 {
                for j in j0..=j1 {
                    for i in i0..=i1 {
                        let ijk = [i, j, n];
                        if !self.holds(k, ijk) {
                            continue;
                        }
                        owned += 1;
                        if let Some(o) = (0..k).find(|&o| self.holds(o, ijk)) {
                            let p = ijk.map(|c| num(node(c, self.l0)));
                            bail!(
                                "`{}` and `{}` overlap (both hold the lattice node ({}, {}, {})): solids may touch but not overlap",
                                keys[o], keys[k], p[0], p[1], p[2]
                            );
                        }
                    }
                }
            }
            if owned == 0 {
                bail!(
                    "`{}` holds no lattice node of spacing geometry.l0 = {}: it is thinner than l0 and would be no wall",
                    keys[k],
                    self.l0
                );
            }
        }
        Ok(())
    }

    /// Whether solid `k` holds node `ijk`.
    fn holds(&self, k: usize, ijk: [i64; 3]) -> bool {
        match self.boxes.get(k) {
            Some(b) => b.contains(ijk.map(|c| node(c, self.l0))),
            None => self.surfaces[k - self.boxes.len()].0.contains(&ijk),
        }
    }
}

/// The node index ranges of a surface's bounds.
pub fn ranges_of(b: [Vec3; 2], l0: f64) -> [[i64; 2]; 3] {
    [0, 1, 2].map(|c| node_range(b[0][c], b[1][c], l0))
}
