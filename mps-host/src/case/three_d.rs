//! 3D cases: a case is 3D when `geometry.tank_depth` is given. The tank then runs
//! across z from 0 to that depth (y stays vertical); columns, the bed layer, obstacles,
//! the gate and the settling holders become boxes, built by the core's
//! [`mps_nostd::particles::boxes`]; probes and gauges take a z. This file holds the
//! dimension, the 3D particles and the checks of the keys of one dimension in the other.

use super::range::{num, positive, within};
use super::surfaces::{inside_nodes, ranges_of, Solids3};
use super::{Boundary, Case};
use anyhow::{bail, Result};
use mps_nostd::geometry::lattice_count;
use mps_nostd::particles::boxes::{self, BoxSolid};
use mps_nostd::particles::Vec3;
use mps_nostd::{Across, Error, Kind, Plane};
use serde::{Deserialize, Serialize};

/// Where a builder puts each particle: its kind, position and motion (`Some(0)`: the
/// gate or a holder).
pub type PointSink<'s> = dyn FnMut(Kind, Vec3, Option<usize>) -> Result<(), Error> + 's;

impl Case {
    /// The space dimension: 3 when `geometry.tank_depth` is given, else 2.
    pub fn dimension(&self) -> usize {
        if self.geometry.tank_depth.is_some() {
            3
        } else {
            2
        }
    }

    /// Whether the case is 3D.
    pub fn is_3d(&self) -> bool {
        self.dimension() == 3
    }

    /// The tank's extent in z (m); 0 in 2D.
    pub fn tank_depth(&self) -> f64 {
        self.geometry.tank_depth.unwrap_or(0.0)
    }

    /// The tank's extent in z as its lattice fills it (whole spacings, rounded to the
    /// nearest, as the tank builder places its side walls); 0 in 2D.
    pub fn tank_depth_on_lattice(&self) -> f64 {
        lattice_count(self.tank_depth(), self.geometry.l0) as f64 * self.geometry.l0
    }

    /// What the tank's lattice makes of `geometry.tank_depth` when the spacing does not
    /// divide it (the depth the run has), or `None` when it does (and in 2D).
    pub fn depth_note(&self) -> Option<String> {
        let (d, l0) = (self.tank_depth(), self.geometry.l0);
        let filled = self.tank_depth_on_lattice();
        let off = (filled - d).abs() > 1e-9 * d.max(1.0);
        (self.is_3d() && off).then(|| {
            format!(
                "`geometry.tank_depth` = {} m is {} l0 at l0 = {}: the tank's lattice makes it {} l0 = {} m deep (choose a spacing that divides it for the depth given)",
                num(d),
                num(d / l0),
                num(l0),
                lattice_count(d, l0),
                num(filled)
            )
        })
    }

    /// The z range `[z, z + depth]` of a column or obstacle with the optional keys
    /// `z` and `depth` (defaults: 0 and the rest of the tank's depth).
    pub fn z_range(&self, z: Option<f64>, depth: Option<f64>) -> [f64; 2] {
        let z0 = z.unwrap_or(0.0);
        [z0, z0 + depth.unwrap_or(self.tank_depth() - z0)]
    }

    /// The obstacles as 3D boxes.
    pub fn obstacle_boxes(&self) -> Vec<BoxSolid> {
        let g = &self.geometry;
        g.obstacles
            .iter()
            .map(|o| {
                let [z0, z1] = self.z_range(o.z, o.depth);
                BoxSolid {
                    min: [o.x, o.y, z0],
                    max: [o.x + o.width, o.y + o.height, z1],
                }
            })
            .collect()
    }

    /// The 3D solids: the obstacles' boxes, then the surfaces' inside nodes.
    pub fn solids_3d(&self) -> Solids3 {
        let l0 = self.geometry.l0;
        let surfaces = self.geometry.surfaces.iter().map(|s| {
            let b = s.bounds();
            (inside_nodes(&s.triangles, b, l0), ranges_of(b, l0))
        });
        let g = &self.geometry;
        Solids3 {
            boxes: self.obstacle_boxes(),
            surfaces: surfaces.collect(),
            tank: [g.tank_width, g.tank_height, self.tank_depth()],
            l0,
        }
    }

    /// The keys of the 3D solids, in the order of [`Case::solids_3d`].
    pub(super) fn solid_keys_3d(&self) -> Vec<String> {
        let g = &self.geometry;
        let boxes = (0..g.obstacles.len()).map(|k| format!("geometry.obstacles[{k}]"));
        let surfaces = (0..g.surfaces.len()).map(|k| format!("geometry.surfaces[{k}]"));
        boxes.chain(surfaces).collect()
    }

    /// The width of the tank one particle's volume is spread over when a depth is read
    /// per unit width (fronts, column height): 1 m in 2D (a particle is `l0^2` per metre),
    /// `tank_depth / l0` spacings in 3D (a particle is `l0^3` over the whole depth), as a
    /// factor on the 2D count: `l0 / tank_depth` in 3D, 1 in 2D.
    pub fn cross_share(&self) -> f64 {
        if self.is_3d() {
            self.geometry.l0 / self.tank_depth()
        } else {
            1.0
        }
    }

    /// Feeds every particle of a 3D case to `sink`: the columns and the bed layer
    /// (around the obstacles), the tank, the obstacles, the gate and the holders (the
    /// last two in motion 0), each as the 2D builder orders them.
    pub(super) fn build_parts_3d(&self, sink: &mut PointSink) -> Result<(), Error> {
        let g = &self.geometry;
        let (l0, d) = (g.l0, self.tank_depth());
        let solids = self.solids_3d();
        let mut water = |k, r| {
            if solids.occupied(r) {
                Ok(())
            } else {
                sink(k, r, None)
            }
        };
        for c in &g.columns {
            let [z0, z1] = self.z_range(c.z, c.depth);
            let (min, size) = ([c.x, c.y, z0], [c.width, c.height, z1 - z0]);
            boxes::fluid_box(min, size, l0, &mut water)?;
        }
        if g.bed_depth > 0.0 {
            let x0 = self.downstream_start();
            let cols = ((g.tank_width - x0) / l0 + 1e-9).floor().max(0.0);
            let size = [cols * l0, g.bed_depth, d];
            boxes::fluid_box([x0, 0.0, 0.0], size, l0, &mut water)?;
        }
        let layers = self.layers();
        let size = [g.tank_width, g.tank_height, d];
        let mirror = self.mirror_sides();
        boxes::tank(size, l0, layers, mirror, &mut |k, r| sink(k, r, None))?;
        solids.particles(layers, &mut |k, r| sink(k, r, None))?;
        let mut moving = |k, r| sink(k, r, Some(0));
        if let (Some(gate), Some(t), Some(h)) = (&g.gate, self.gate_thickness(), self.gate_height())
        {
            boxes::block(Kind::Wall, [gate.x, 0.0, 0.0], [t, h, d], l0, &mut moving)?;
        }
        let t = self.holder_rows() as f64 * l0;
        for (x, fluid_left) in self.holders() {
            let x0 = if fluid_left { x } else { x - t };
            let size = [t, g.tank_height, d];
            boxes::block(Kind::Wall, [x0, 0.0, 0.0], size, l0, &mut moving)?;
        }
        Ok(())
    }

    /// About the particle count of a 3D case: the 2D estimate's fluid and solids times
    /// the depth in spacings, plus the tank's floor and four walls.
    pub(super) fn estimated_particles_3d(&self, fluid_and_solids_2d: f64) -> f64 {
        let g = &self.geometry;
        let nz = self.tank_depth() / g.l0 + 1.0;
        let nl = self.layers().total() as f64;
        let (nx, ny) = (g.tank_width / g.l0 + 2.0 * nl, g.tank_height / g.l0 + nl);
        let nzw = nz + 2.0 * nl;
        let shell = nx * ny * nzw - (nx - 2.0 * nl) * (ny - nl) * (nzw - 2.0 * nl);
        fluid_and_solids_2d * nz + shell
    }

    /// Every key of the other dimension is refused, naming it: in 2D the z keys; in 3D
    /// the polygons, mirror walls, a `.prof` start and extrapolated walls. In 3D the z
    /// keys are checked against the tank's depth.
    pub(super) fn validate_dimension(&self) -> Result<()> {
        if !self.is_3d() {
            return match self.first_3d_key() {
                Some(key) => bail!(
                    "`{key}` is a 3D key: give `geometry.tank_depth` to make the case 3D, or drop it"
                ),
                None => Ok(()),
            };
        }
        let g = &self.geometry;
        let why = if !g.polygons.is_empty() {
            Some((
                "geometry.polygons",
                "a polygon is a 2D outline; give the solids as `geometry.obstacles` boxes",
            ))
        } else if self.model.boundary == Boundary::Mirror {
            Some((
                "model.boundary",
                "it makes every wall a mirror line of eq. (16), a 2D model; use \"dummy\" (the side walls across the depth can be mirror planes: `geometry.side_walls = \"mirror\"`)",
            ))
        } else if g.initial.is_some() {
            Some(("geometry.initial", "a .prof file holds 2D particles"))
        } else if self.model.wall_pressure.from_fluid() {
            Some((
                "model.wall_pressure",
                "the extrapolation's wall normal is 2D; use \"solved\"",
            ))
        } else {
            None
        };
        if let Some((key, reason)) = why {
            bail!(
                "`{key}` is 2D only and this case is 3D (`geometry.tank_depth` is given): {reason}"
            );
        }
        self.check_mirror_sides()?;
        let d = self.tank_depth();
        positive("geometry.tank_depth", d, 1e3)?;
        self.check_surfaces_in_tank()?;
        within("geometry.tank_depth / l0", d / g.l0, 2.0, 1e5)?;
        for (k, c) in g.columns.iter().enumerate() {
            self.check_z_extent(&format!("geometry.columns[{k}]"), c.z, c.depth)?;
        }
        for (k, o) in g.obstacles.iter().enumerate() {
            self.check_z_extent(&format!("geometry.obstacles[{k}]"), o.z, o.depth)?;
        }
        self.check_boxes_apart()?;
        self.validate_sensors_3d()
    }

    /// Which of the tank's walls across the depth are mirror planes, `[z = 0, z =
    /// depth]` (`geometry.side_walls`: `"mirror"` both, `"symmetry"` the far one; 3D
    /// only).
    pub fn mirror_sides(&self) -> [bool; 2] {
        if !self.is_3d() {
            return [false; 2];
        }
        match self.geometry.side_walls {
            SideWalls::Particles => [false; 2],
            SideWalls::Mirror => [true; 2],
            SideWalls::Symmetry => [false, true],
        }
    }

    /// The mirror planes across the depth ([`Case::mirror_sides`]) as `(z, normal_z)`:
    /// z = 0 and the tank's depth on the lattice, normals into the tank.
    fn side_plane_places(&self) -> Vec<(f64, f64)> {
        let [near, far] = self.mirror_sides();
        let places = [(near, 0.0, 1.0), (far, self.tank_depth_on_lattice(), -1.0)];
        places
            .into_iter()
            .filter(|p| p.0)
            .map(|p| (p.1, p.2))
            .collect()
    }

    /// The z of each mirror plane across the depth ([`Case::mirror_sides`]).
    pub fn side_plane_zs(&self) -> Vec<f64> {
        self.side_plane_places().into_iter().map(|p| p.0).collect()
    }

    /// The mirror planes across the depth ([`Case::mirror_sides`]).
    pub fn side_planes(&self) -> Vec<Plane> {
        let plane = |(z, normal_z)| Plane {
            a: [0.0; 2],
            b: [0.0; 2],
            normal: [0.0; 2],
            motion: None,
            across: Some(Across { z, normal_z }),
        };
        self.side_plane_places().into_iter().map(plane).collect()
    }

    /// Mirror side walls take the tank's water and box obstacles: the planes mirror
    /// every particle near them, and a box's layers beside a plane are those of the
    /// whole box it is half of (an open node across the plane has an image on this side
    /// at least as near). Surface solids, a gate and holders are refused, untested. A
    /// wall probe needs wall particles, so not on a plane; a gauge's column counts the
    /// images across one plane, so it may not reach past both.
    fn check_mirror_sides(&self) -> Result<()> {
        let [near, far] = self.mirror_sides();
        if !near && !far {
            return Ok(());
        }
        let g = &self.geometry;
        let value = g.side_walls.name();
        let other = if !g.surfaces.is_empty() {
            Some("geometry.surfaces")
        } else if g.gate.is_some() {
            Some("geometry.gate")
        } else if !self.holders().is_empty() {
            Some("time.settle (its holders)")
        } else {
            None
        };
        if let Some(key) = other {
            bail!(
                "`geometry.side_walls` = \"{value}\" takes the tank's water and box obstacles, and `{key}` is given; use \"particles\""
            );
        }
        let (l0, d) = (g.l0, self.tank_depth());
        for (k, p) in self.probes.iter().enumerate() {
            let on_wall = matches!(p.on, super::ProbeOn::Wall | super::ProbeOn::Wall2);
            let z = p.z.unwrap_or(0.5 * d);
            if on_wall && ((near && z < 0.5 * l0) || (far && z > d - 0.5 * l0)) {
                bail!(
                    "`probe[{k}].z` = {z} puts a wall probe on a side wall that `geometry.side_walls` = \"{value}\" makes a mirror plane, without wall particles to read; move it at least l0/2 = {} m off it",
                    0.5 * l0
                );
            }
        }
        for (k, h) in self.gauges.iter().enumerate() {
            let z = h.z.unwrap_or(0.5 * d);
            if near && far && z < 2.0 * l0 && z > d - 2.0 * l0 {
                bail!(
                    "`gauge[{k}].z` = {z}: the gauge's column, 4 l0 = {} m across, reaches past both mirror side walls of a tank {d} m deep (`geometry.side_walls` = \"mirror\"); it counts the images across one plane only",
                    4.0 * l0
                );
            }
        }
        Ok(())
    }

    /// The first 3D-only key a case gives, named as in the file.
    fn first_3d_key(&self) -> Option<String> {
        let g = &self.geometry;
        if !g.surfaces.is_empty() {
            return Some("geometry.surfaces".into());
        }
        if !g.side_walls.is_particles() {
            return Some("geometry.side_walls".into());
        }
        let column = g.columns.iter().enumerate().find_map(|(k, c)| {
            let f = if c.z.is_some() { "z" } else { "depth" };
            (c.z.is_some() || c.depth.is_some()).then(|| format!("geometry.columns[{k}].{f}"))
        });
        let obstacle = g.obstacles.iter().enumerate().find_map(|(k, o)| {
            let f = if o.z.is_some() { "z" } else { "depth" };
            (o.z.is_some() || o.depth.is_some()).then(|| format!("geometry.obstacles[{k}].{f}"))
        });
        let probe = self.probes.iter().position(|p| p.z.is_some());
        let gauge = self.gauges.iter().position(|h| h.z.is_some());
        let load = self
            .wall_loads
            .iter()
            .position(|w| w.z0.is_some() || w.z1.is_some());
        column
            .or(obstacle)
            .or(probe.map(|k| format!("probe[{k}].z")))
            .or(gauge.map(|k| format!("gauge[{k}].z")))
            .or(load.map(|k| format!("wall_load[{k}].z0")))
    }

    /// A box's `z` and `depth` leave it inside the tank's depth, at least a spacing
    /// deep, on whole spacings.
    fn check_z_extent(&self, key: &str, z: Option<f64>, depth: Option<f64>) -> Result<()> {
        let (l0, d) = (self.geometry.l0, self.tank_depth());
        let [z0, z1] = self.z_range(z, depth);
        within(&format!("{key}.z"), z0, 0.0, d - l0)?;
        within(&format!("{key}.depth"), z1 - z0, l0, d - z0)?;
        let filled = lattice_count(z1 - z0, l0) as f64 * l0;
        // The tank's own lattice may round its depth up: a box may fill that.
        let room = d.max(self.tank_depth_on_lattice());
        if z0 + filled > room + 1e-9 * d.max(1.0) {
            bail!(
                "`{key}.depth` = {} at l0 = {}: its lattice fills {} m from z = {}, past the tank's depth {} m; choose a spacing that divides it",
                num(z1 - z0),
                num(l0),
                num(filled),
                num(z0),
                num(d)
            );
        }
        Ok(())
    }

    /// No lattice node lies in two solids (they may touch), each holds one, no column
    /// lies wholly inside them.
    fn check_boxes_apart(&self) -> Result<()> {
        let solids = self.solids_3d();
        solids.check_apart(&self.solid_keys_3d())?;
        for (k, c) in self.geometry.columns.iter().enumerate() {
            let [z0, z1] = self.z_range(c.z, c.depth);
            let mut room = 0usize;
            let size = [c.width, c.height, z1 - z0];
            let _ = boxes::fluid_box([c.x, c.y, z0], size, self.geometry.l0, &mut |_, r| {
                room += usize::from(!solids.occupied(r));
                Ok(())
            });
            if room == 0 {
                bail!("`geometry.columns[{k}]` lies inside the solids: it leaves no room for a single fluid particle");
            }
        }
        Ok(())
    }

    /// Every surface lies inside the tank, clear of the gate's path and the holders.
    fn check_surfaces_in_tank(&self) -> Result<()> {
        let g = &self.geometry;
        let top = [g.tank_width, g.tank_height, self.tank_depth()];
        for (k, s) in g.surfaces.iter().enumerate() {
            let b = s.bounds();
            for (c, axis) in ["x", "y", "z"].iter().enumerate() {
                let key = format!(
                    "geometry.surfaces[{k}] ({axis} from {} to {})",
                    num(b[0][c]),
                    num(b[1][c])
                );
                within(&key, b[0][c], 0.0, top[c])?;
                within(&key, b[1][c], b[0][c], top[c])?;
            }
            let t = self.holder_rows() as f64 * g.l0;
            let mut moving: Vec<[f64; 2]> =
                g.gate.iter().map(|gate| [gate.x, gate.x + t]).collect();
            moving.extend(
                self.holders()
                    .iter()
                    .map(|&(x, left)| if left { [x, x + t] } else { [x - t, x] }),
            );
            if let Some(m) = moving.iter().find(|m| b[0][0] < m[1] && b[1][0] > m[0]) {
                bail!(
                    "`geometry.surfaces[{k}]` reaches into a moving wall (the gate or a settling holder, x in [{}, {}]): a moving wall may not pass through a solid",
                    num(m[0]),
                    num(m[1])
                );
            }
        }
        Ok(())
    }

    /// Probes and gauges give a z inside the tank (a wall probe to within `l0 / 2` of a
    /// side wall's face); a wall load's strip `z0 < z1` lies in the tank.
    fn validate_sensors_3d(&self) -> Result<()> {
        let (l0, d) = (self.geometry.l0, self.tank_depth());
        for (k, p) in self.probes.iter().enumerate() {
            let Some(z) = p.z else {
                bail!("`probe[{k}].z` is missing: a 3D case's probe needs its position across the tank");
            };
            let (lo, hi) = match p.on {
                super::ProbeOn::Wall | super::ProbeOn::Wall2 => (-0.5 * l0, d + 0.5 * l0),
                _ => (-l0, d + l0),
            };
            within(&format!("probe[{k}].z"), z, lo, hi)?;
        }
        for (k, h) in self.gauges.iter().enumerate() {
            let Some(z) = h.z else {
                bail!("`gauge[{k}].z` is missing: a 3D case's gauge needs its position across the tank");
            };
            within(&format!("gauge[{k}].z"), z, 0.0, d)?;
        }
        for (k, w) in self.wall_loads.iter().enumerate() {
            let (z0, z1) = (w.z0.unwrap_or(0.0), w.z1.unwrap_or(d));
            within(&format!("wall_load[{k}].z0"), z0, 0.0, d - l0)?;
            within(&format!("wall_load[{k}].z1"), z1, z0 + l0, d)?;
        }
        Ok(())
    }
}

/// `geometry.side_walls` (3D only): what the tank's walls across the depth are.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum SideWalls {
    /// `"particles"`: wall and dummy particles, as the floor and end walls (the default).
    #[default]
    Particles,
    /// `"mirror"`: the mirror planes of eq. (16) (`mps_nostd::Across`), free slip or
    /// no slip as `model.wall`: the side walls of a narrow tank without their drag, or
    /// planes of symmetry.
    Mirror,
    /// `"symmetry"`: particles at z = 0 and a mirror plane at z = depth, a plane of
    /// symmetry: the case is the half of a tank twice as deep whose flow is symmetric
    /// about its centre plane, run at half the particles.
    Symmetry,
}

impl SideWalls {
    /// Whether this is the default, [`SideWalls::Particles`].
    pub fn is_particles(&self) -> bool {
        *self == SideWalls::Particles
    }

    /// The value as the case file spells it.
    pub fn name(&self) -> &'static str {
        match self {
            SideWalls::Particles => "particles",
            SideWalls::Mirror => "mirror",
            SideWalls::Symmetry => "symmetry",
        }
    }
}
