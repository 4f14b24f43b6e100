//! `geometry.side_walls` (3D only): the tank's walls across the depth as particles or
//! as mirror planes of eq. (16), and their checks.

use super::{Case, SideWalls};
use anyhow::{bail, Result};
use mps_nostd::{Across, Plane};

impl Case {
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
    pub(super) fn side_plane_places(&self) -> Vec<(f64, f64)> {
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
    pub(super) fn check_mirror_sides(&self) -> Result<()> {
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
}
