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
use std::collections::HashSet;
use std::path::Path;

/// Most triangles a surface may have.
pub const MAX_TRIANGLES: usize = 1_000_000;
/// The largest STL file read: [`MAX_TRIANGLES`] facets of 512 bytes of ASCII.
pub const MAX_STL_BYTES: u64 = 84 + 512 * MAX_TRIANGLES as u64;

/// Checks that `mesh` is closed and consistently oriented, every edge met once each way
/// by two facets, and that no facet has zero area: an area below 1e-12 of the square of
/// the mesh's extent (its bounding-box diagonal), so that a fine mesh of a small body
/// passes and a degenerate facet of any mesh does not.
fn watertight(mesh: &stl_io::IndexedMesh) -> Result<()> {
    let v = |k: usize| {
        let p = mesh.vertices[k];
        [f64::from(p[0]), f64::from(p[1]), f64::from(p[2])]
    };
    let (mut lo, mut hi) = ([f64::MAX; 3], [f64::MIN; 3]);
    for k in 0..mesh.vertices.len() {
        let p = v(k);
        for c in 0..3 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    let extent2: f64 = (0..3).map(|c| (hi[c] - lo[c]).powi(2)).sum();
    let mut open = std::collections::BTreeMap::new();
    for (f, t) in mesh.faces.iter().enumerate() {
        let [a, b, c] = t.vertices.map(v);
        let (e1, e2) = (
            [0, 1, 2].map(|k| b[k] - a[k]),
            [0, 1, 2].map(|k| c[k] - a[k]),
        );
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let area = 0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let degenerate = area.is_nan() || area <= 1e-12 * extent2;
        if degenerate {
            bail!(
                "facet {} has zero area ({area:e} m^2 in a mesh {:e} m across)",
                f + 1,
                extent2.sqrt()
            );
        }
        for i in 0..3 {
            let (u, w) = (t.vertices[i], t.vertices[(i + 1) % 3]);
            if open.remove(&(w, u)).is_none() && open.insert((u, w), f).is_some() {
                bail!(
                    "facet {} repeats an edge another facet runs the same way",
                    f + 1
                );
            }
        }
    }
    match open.values().next() {
        Some(f) => bail!(
            "facet {} has an edge no facet meets the other way (a hole)",
            f + 1
        ),
        None => Ok(()),
    }
}

/// Checks that `bytes`, not ASCII, are a binary STL: an 80-byte header, the facet count
/// `N` (at most [`MAX_TRIANGLES`]) and exactly `N` facets of 50 bytes.
fn binary_size(bytes: &[u8]) -> Result<()> {
    let Some(count) = bytes.get(80..84) else {
        bail!(
            "{} bytes: neither an ASCII STL (`solid ...`) nor a binary one (at least 84 bytes)",
            bytes.len()
        );
    };
    let n = u32::from_le_bytes(count.try_into().expect("4 bytes")) as u64;
    if n > MAX_TRIANGLES as u64 {
        bail!("a binary STL of {n} facets; a surface has at most {MAX_TRIANGLES}");
    }
    if bytes.len() as u64 != 84 + 50 * n {
        bail!(
            "a binary STL whose header counts {n} facets ({} bytes) holds {} bytes",
            84 + 50 * n,
            bytes.len()
        );
    }
    Ok(())
}

/// A triangle's corners (m).
pub type Triangle = [Vec3; 3];

use super::schema::SurfaceSpec;

impl SurfaceSpec {
    /// Reads `file` (relative to `base`): refused, naming `key` and the file, when it is
    /// not a readable STL file, when its surface has holes, zero-area facets or facets
    /// turned the other way (`stl_io`'s `validate`), or when it has more than
    /// [`MAX_TRIANGLES`] facets.
    pub fn load_file(&mut self, key: &str, base: &Path) -> Result<()> {
        let path = std::path::absolute(base.join(&self.file))
            .with_context(|| format!("resolving `{key}.file` = {}", self.file))?;
        let what = || format!("`{key}.file` = {}", self.file);
        let bytes = crate::bounded::bytes(&path, MAX_STL_BYTES, &what())?;
        if !bytes.trim_ascii_start().starts_with(b"solid") {
            binary_size(&bytes).map_err(|e| anyhow!("{}: {e}", what()))?;
        }
        let mesh = stl_io::read_stl(&mut std::io::Cursor::new(&bytes))
            .map_err(|e| anyhow!("{}: not a readable STL file: {e}", what()))?;
        if mesh.faces.is_empty() || mesh.faces.len() > MAX_TRIANGLES {
            bail!(
                "{}: {} facets; a surface needs 4 to {MAX_TRIANGLES}",
                what(),
                mesh.faces.len()
            );
        }
        let finite = |v: &usize| (0..3).all(|c| mesh.vertices[*v][c].is_finite());
        if let Some(k) = mesh
            .faces
            .iter()
            .position(|t| !t.vertices.iter().all(finite))
        {
            bail!(
                "{}: facet {} (counted from 1) has a vertex that is not a finite number",
                what(),
                k + 1
            );
        }
        watertight(&mesh).map_err(|e| {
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

/// The facets of a surface within reach of a point ([`SurfaceSpec::face_near`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FacetsNear {
    /// No facet within reach.
    None,
    /// One face: the unit normal of the facets within reach, which agree on it.
    Face(Vec3),
    /// Facets within reach that do not agree on a normal: an edge or a corner.
    Edge,
}

/// Least cosine between a facet's normal and the mean normal of the facets within
/// reach for them to count as one face: 25 degrees, so that a cylinder of 16 facets or
/// more is a face along its side, while a box's edge (90 degrees) is not.
const SAME_FACE_COS: f64 = 0.906;

impl SurfaceSpec {
    /// The facets within `tol` of `p`: their area-weighted mean unit normal when every
    /// one lies within 25 degrees of it ([`FacetsNear::Face`]), else an edge.
    pub fn face_near(&self, p: Vec3, tol: f64) -> FacetsNear {
        let near = || {
            self.triangles
                .iter()
                .filter(move |t| norm(sub(closest_on_triangle(t, p), p)) <= tol)
        };
        let mut sum = [0.0; 3];
        for t in near() {
            let n = area_normal(t);
            sum = [0, 1, 2].map(|c| sum[c] + n[c]);
        }
        let len = norm(sum);
        if near().next().is_none() {
            return FacetsNear::None;
        }
        if len == 0.0 {
            return FacetsNear::Edge;
        }
        let mean = sum.map(|c| c / len);
        let agree = near().all(|t| {
            let n = area_normal(t);
            dot3(n, mean) >= SAME_FACE_COS * norm(n)
        });
        if agree {
            FacetsNear::Face(mean)
        } else {
            FacetsNear::Edge
        }
    }
}

/// `a - b`.
pub(crate) fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot3(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `|a|`.
pub(crate) fn norm(a: Vec3) -> f64 {
    dot3(a, a).sqrt()
}

/// The normal of triangle `t` by its corners' order, twice its area long.
pub(crate) fn area_normal(t: &Triangle) -> Vec3 {
    let (u, v) = (sub(t[1], t[0]), sub(t[2], t[0]));
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

/// The point of triangle `t` closest to `p`: by the region of `p` against the corners
/// and edges (Ericson, *Real-Time Collision Detection*, 2005, section 5.1.5).
fn closest_on_triangle(t: &Triangle, p: Vec3) -> Vec3 {
    let [a, b, c] = *t;
    let at = |s: f64, u: Vec3| [0, 1, 2].map(|k| a[k] + s * u[k]);
    let (ab, ac, ap) = (sub(b, a), sub(c, a), sub(p, a));
    let (d1, d2) = (dot3(ab, ap), dot3(ac, ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = sub(p, b);
    let (d3, d4) = (dot3(ab, bp), dot3(ac, bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return at(d1 / (d1 - d3), ab);
    }
    let cp = sub(p, c);
    let (d5, d6) = (dot3(ab, cp), dot3(ac, cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return at(d2 / (d2 - d6), ac);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return [0, 1, 2].map(|k| b[k] + w * (c[k] - b[k]));
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    [0, 1, 2].map(|k| a[k] + v * ab[k] + w * ac[k])
}

/// The lattice index range `[first, last]` of the nodes in `[lo, hi]` along one axis;
/// a node within rounding (1e-9 l0) of either end is in it.
fn node_range(lo: f64, hi: f64, l0: f64) -> [i64; 2] {
    [
        (lo / l0 - 0.5 - 1e-9).ceil() as i64,
        (hi / l0 - 0.5 + 1e-9).floor() as i64,
    ]
}

/// The x at which the ray along +x through `(y, z)` crosses triangle `t`, if it does.
pub(super) fn crossing(t: &Triangle, y: f64, z: f64) -> Option<f64> {
    let [a, b, c] = t;
    let det = (b[1] - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (b[2] - a[2]);
    if det == 0.0 {
        return None;
    }
    let u = ((y - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (z - a[2])) / det;
    let v = ((b[1] - a[1]) * (z - a[2]) - (y - a[1]) * (b[2] - a[2])) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0).then(|| a[0] + u * (b[0] - a[0]) + v * (c[0] - a[0]))
}

/// Within this fraction of `l0` of a lattice node plane a vertex coordinate is taken
/// as on it: the `f32` coordinates of a binary STL (0.0500000007 for 0.05) then give
/// the particles of the same box as a `[[geometry.obstacles]]` entry.
const ON_NODE_PLANE: f64 = 1e-4;

/// `c` moved onto the node plane `(i + 1/2) l0` it lies within [`ON_NODE_PLANE`] of.
fn snapped(c: f64, l0: f64) -> f64 {
    let s = c / l0 - 0.5;
    let r = s.round();
    if (s - r).abs() < ON_NODE_PLANE {
        (r + 0.5) * l0
    } else {
        c
    }
}

/// The lattice nodes `(i, j, k)` (at `(i + 1/2) l0`, ...) inside the closed surface
/// `triangles` with bounds `b`, by the even-odd rule along +x, with a box's rule on
/// its faces: a node on the surface is inside. Vertices within 1e-4 l0 of a node
/// plane are moved onto it; along x a crossing on a node keeps the node, and across x
/// each row of nodes is cast four times, a hair to either side in y and in z, a node
/// inside by any of them being inside. Each row tests only the facets whose
/// extent in y and z reaches it.
pub fn inside_nodes(triangles: &[Triangle], b: [Vec3; 2], l0: f64) -> HashSet<[i64; 3]> {
    let snap = |t: &Triangle| t.map(|v| v.map(|c| snapped(c, l0)));
    let b = b.map(|v| v.map(|c| snapped(c, l0)));
    let hair = [1.3e-7 * l0, 0.7e-7 * l0];
    let r = [0, 1, 2].map(|c| node_range(b[0][c] - hair[0], b[1][c] + hair[0], l0));
    let rows = |c: usize| (r[c][1] - r[c][0] + 1).max(0) as usize;
    let (nj, nk) = (rows(1), rows(2));
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); nj * nk];
    for (f, t) in triangles.iter().map(snap).enumerate() {
        let span = |c: usize| {
            let lo = t.iter().map(|v| v[c]).fold(f64::INFINITY, f64::min);
            let hi = t.iter().map(|v| v[c]).fold(f64::NEG_INFINITY, f64::max);
            let [a, z] = node_range(lo - hair[0], hi + hair[0], l0);
            (a.max(r[c][0]), z.min(r[c][1]))
        };
        let ((j0, j1), (k0, k1)) = (span(1), span(2));
        for k in k0..=k1 {
            for j in j0..=j1 {
                let at = (j - r[1][0]) as usize + nj * (k - r[2][0]) as usize;
                bins[at].push(f as u32);
            }
        }
    }
    let mut inside = HashSet::new();
    let (mut xs, mut row) = (Vec::new(), Vec::new());
    for k in r[2][0]..=r[2][1] {
        for j in r[1][0]..=r[1][1] {
            let bin = &bins[(j - r[1][0]) as usize + nj * (k - r[2][0]) as usize];
            row.clear();
            row.extend(bin.iter().map(|&f| snap(&triangles[f as usize])));
            for (sy, sz) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                let (y, z) = (node(j, l0) + sy * hair[0], node(k, l0) + sz * hair[1]);
                xs.clear();
                xs.extend(row.iter().filter_map(|t| crossing(t, y, z)));
                xs.sort_by(f64::total_cmp);
                for pair in xs.chunks_exact(2) {
                    let [i0, i1] = node_range(pair[0], pair[1], l0);
                    inside.extend((i0..=i1).map(|i| [i, j, k]));
                }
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
    let b = b.map(|v| v.map(|c| snapped(c, l0)));
    [0, 1, 2].map(|c| node_range(b[0][c], b[1][c], l0))
}

#[cfg(test)]
mod tests {

    /// An octahedron of radius `r` about the origin, its facets turned outwards.
    fn octahedron(r: f32) -> stl_io::IndexedMesh {
        let p = [
            [r, 0.0, 0.0],
            [-r, 0.0, 0.0],
            [0.0, r, 0.0],
            [0.0, -r, 0.0],
            [0.0, 0.0, r],
            [0.0, 0.0, -r],
        ];
        let faces = [
            [0, 2, 4],
            [2, 1, 4],
            [1, 3, 4],
            [3, 0, 4],
            [2, 0, 5],
            [1, 2, 5],
            [3, 1, 5],
            [0, 3, 5],
        ];
        stl_io::IndexedMesh {
            vertices: p.iter().map(|&v| stl_io::Vector::new(v)).collect(),
            faces: faces
                .iter()
                .map(|&vertices| stl_io::IndexedTriangle {
                    normal: stl_io::Vector::new([0.0; 3]),
                    vertices,
                })
                .collect(),
        }
    }

    #[test]
    fn a_small_closed_surface_passes_and_holes_and_degenerate_facets_do_not() {
        // Facets of 1e-10 m^2: below f32::EPSILON, which an absolute threshold refuses.
        let tiny = octahedron(1e-5);
        assert!(
            tiny.validate().is_err(),
            "stl_io's absolute threshold refuses it"
        );
        watertight(&tiny).unwrap();
        watertight(&octahedron(1.0)).unwrap();
        let mut open = octahedron(1.0);
        open.faces.pop();
        assert!(watertight(&open).unwrap_err().to_string().contains("hole"));
        let mut flat = octahedron(1.0);
        flat.vertices[4] = stl_io::Vector::new([0.5, 0.5, 0.0]); // on the plane of 0 and 2
        let e = watertight(&flat).unwrap_err().to_string();
        assert!(e.contains("facet 1 has zero area"), "{e}");
    }
    use super::*;

    fn surface(triangles: Vec<Triangle>) -> SurfaceSpec {
        SurfaceSpec {
            file: String::new(),
            offset: [0.0; 3],
            triangles,
            read_from: None,
        }
    }

    /// The closed cylinder of radius `r` about the z axis, z in [0, 1], with `n`
    /// facets round it, turned outwards.
    fn cylinder(r: f64, n: usize) -> Vec<Triangle> {
        let at = |k: usize, z: f64| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            [r * a.cos(), r * a.sin(), z]
        };
        let mut t = Vec::new();
        for k in 0..n {
            let (a0, a1, b0, b1) = (at(k, 0.0), at(k + 1, 0.0), at(k, 1.0), at(k + 1, 1.0));
            t.push([a0, a1, b1]);
            t.push([a0, b1, b0]);
            t.push([[0.0; 3], a1, a0]);
            t.push([[0.0, 0.0, 1.0], b0, b1]);
        }
        t
    }

    #[test]
    fn the_closest_point_of_a_triangle_is_a_corner_an_edge_or_inside() {
        let t = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let cases = [
            ([0.2, 0.3, 0.5], [0.2, 0.3, 0.0]),
            ([-1.0, -1.0, 0.0], [0.0, 0.0, 0.0]),
            ([2.0, -0.5, 1.0], [1.0, 0.0, 0.0]),
            ([0.5, -2.0, 0.0], [0.5, 0.0, 0.0]),
            ([1.0, 1.0, 0.0], [0.5, 0.5, 0.0]),
            ([-0.5, 0.4, 0.0], [0.0, 0.4, 0.0]),
            ([-0.1, 3.0, 0.0], [0.0, 1.0, 0.0]),
        ];
        for (p, want) in cases {
            let got = closest_on_triangle(&t, p);
            assert!(norm(sub(got, want)) < 1e-12, "{p:?}: {got:?} vs {want:?}");
        }
    }

    #[test]
    fn a_face_away_from_the_edges_gives_its_normal_and_an_edge_none() {
        let s = surface(cylinder(0.1, 32));
        let tol = 0.005;
        // On the side, between two facets' normals: the radial direction to 6 degrees.
        match s.face_near([0.1, 0.0, 0.5], tol) {
            FacetsNear::Face(n) => assert!(n[0] > 0.994 && n[2].abs() < 1e-12, "{n:?}"),
            f => panic!("side: {f:?}"),
        }
        // The top: the normal +z, exactly.
        assert_eq!(
            s.face_near([0.03, 0.02, 1.0], tol),
            FacetsNear::Face([0.0, 0.0, 1.0])
        );
        assert_eq!(s.face_near([0.1, 0.0, 1.0], tol), FacetsNear::Edge, "rim");
        assert_eq!(
            s.face_near([0.0, 0.0, 0.5], tol),
            FacetsNear::None,
            "inside"
        );
        assert_eq!(
            s.face_near([0.2, 0.0, 0.5], tol),
            FacetsNear::None,
            "off it"
        );
        // Four facets round: 90 degrees between neighbours is an edge where two meet.
        let square = surface(cylinder(0.1, 4));
        assert_eq!(square.face_near([0.0, 0.1, 0.5], tol), FacetsNear::Edge);
        match square.face_near([0.05, 0.05, 0.5], tol) {
            FacetsNear::Face(n) => {
                let h = std::f64::consts::FRAC_1_SQRT_2;
                assert!(
                    (n[0] - h).abs() < 1e-12 && (n[1] - h).abs() < 1e-12,
                    "{n:?}"
                );
            }
            f => panic!("square's side: {f:?}"),
        }
    }
}
