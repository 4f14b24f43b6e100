//! The dimension of a case: 3D when `geometry.tank_depth` is given (the tank then runs
//! across z from 0 to that depth, y vertical; columns, the bed, obstacles, the gate and
//! the holders become boxes; probes and gauges take a z), the depth and z ranges, and
//! the checks that refuse the keys of one dimension in the other.

use super::range::{num, positive, within};
use super::{Boundary, Case};
use anyhow::{bail, Result};
use mps_nostd::geometry::lattice_count;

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

    /// The first 3D-only key a case gives, named as in the file.
    pub(super) fn first_3d_key(&self) -> Option<String> {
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
    pub(super) fn check_z_extent(
        &self,
        key: &str,
        z: Option<f64>,
        depth: Option<f64>,
    ) -> Result<()> {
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

    /// Probes and gauges give a z inside the tank (a wall probe to within `l0 / 2` of a
    /// side wall's face); a wall load's strip `z0 < z1` lies in the tank.
    pub(super) fn validate_sensors_3d(&self) -> Result<()> {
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
