//! Builders of the 3D arrangement on the cubic lattice: fluid boxes, an open box tank of
//! wall and dummy layers and box obstacles inside it, the 3D counterparts of
//! [`super::geometry`] and [`super::solids`].
//!
//! Builders write into a sink `FnMut(Kind, [x, y, z]) -> Result<(), Error>`, so the same
//! code counts the particles of a case before any buffer exists and then fills the
//! solver ([`crate::Solver::add_at`]). y is vertical, as in 2D; z runs across the tank.

use crate::error::Error;
use crate::particles::geometry::{lattice_count, TankLayers};
use crate::particles::solids::node;
use crate::particles::{Kind, Vec3};
use crate::real::Real;

/// Fluid particles filling the box `[min, min + size]`, one per lattice cell, at the
/// cell centres `min + (i + 1/2, j + 1/2, k + 1/2) l0`; x fastest, then y, then z.
pub fn fluid_box(
    min: Vec3,
    size: Vec3,
    l0: Real,
    sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>,
) -> Result<(), Error> {
    block(Kind::Fluid, min, size, l0, sink)
}

/// Particles of `kind` at the lattice cell centres of the box `[min, min + size]`, in
/// the order of [`fluid_box`]: a water block, or a plate of wall particles such as a
/// gate (every layer a wall layer, so both faces may touch water).
pub fn block(
    kind: Kind,
    min: Vec3,
    size: Vec3,
    l0: Real,
    sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>,
) -> Result<(), Error> {
    let [nx, ny, nz] = size.map(|s| lattice_count(s, l0));
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let c = [i, j, k].map(|c| c as Real + 0.5);
                sink(
                    kind,
                    [min[0] + c[0] * l0, min[1] + c[1] * l0, min[2] + c[2] * l0],
                )?;
            }
        }
    }
    Ok(())
}

/// How far lattice index `i` lies outside `0..n`, in layers (0 inside).
fn outside(i: i64, n: i64) -> i64 {
    if i < 0 {
        -i
    } else if i >= n {
        i - n + 1
    } else {
        0
    }
}

/// The walls of an open box tank with inner region `[0, width] x [0, height] x [0,
/// depth]` (`size`): a floor and four side walls of `layers` lattice layers each, up to
/// the tank's height, edges and corners filled. A node `m` layers outside the fluid
/// region along its farthest axis (Chebyshev distance, as at the corners of the 2D
/// tank) is in layer `m - 1`: wall particles in the first `layers.wall`, dummies
/// behind. x fastest, then y, then z. `mirror` leaves out the wall at z = 0 (`[0]`)
/// and at z = `depth` (`[1]`) for a mirror plane there ([`crate::Across`]): the floor
/// and end walls stop at the plane, whose ghosts mirror them too.
pub fn tank(
    size: Vec3,
    l0: Real,
    layers: TankLayers,
    mirror: [bool; 2],
    sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>,
) -> Result<(), Error> {
    let [nx, ny, nz] = size.map(|s| lattice_count(s, l0) as i64);
    let nl = layers.total() as i64;
    let [near, far] = mirror.map(|m| if m { 0 } else { nl });
    for k in -near..nz + far {
        for j in -nl..ny {
            for i in -nl..nx + nl {
                let m = outside(i, nx).max(outside(j, ny)).max(outside(k, nz));
                if m == 0 {
                    continue;
                }
                let p = [i, j, k].map(|c| (c as Real + 0.5) * l0);
                sink(layers.kind(m as usize - 1), p)?;
            }
        }
    }
    Ok(())
}

/// The 3D dam break: a tank of `tank` size with a fluid column of `column` size in its
/// corner at the origin (against the walls x = 0 and z = 0, across the whole depth when
/// the column is as deep as the tank).
pub fn dam_break(
    column: Vec3,
    tank_size: Vec3,
    l0: Real,
    layers: TankLayers,
    sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>,
) -> Result<(), Error> {
    fluid_box([0.0; 3], column, l0, sink)?;
    tank(tank_size, l0, layers, [false; 2], sink)
}

/// The Chebyshev distance (in lattice steps) of node `ijk` to the nearest node for which
/// `open` holds, if within `reach`: the layer `d - 1` a solid's node belongs to (wall
/// particles in the first layers, dummies behind) in [`LayeredSolids`].
fn distance_to_open(ijk: [i64; 3], reach: i64, open: &impl Fn([i64; 3]) -> bool) -> Option<i64> {
    let [i, j, k] = ijk;
    (1..=reach).find(|&d| {
        (-d..=d).any(|a| {
            (-d..=d).any(|b| {
                (-d..=d).any(|c| {
                    let far = a.unsigned_abs().max(b.unsigned_abs()).max(c.unsigned_abs());
                    let on_shell = far == d as u64;
                    on_shell && open([i + a, j + b, k + c])
                })
            })
        })
    })
}

/// An axis-aligned box solid, `[min, max]` (m), closed: a node on its face is inside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxSolid {
    /// The corner of least x, y and z.
    pub min: Vec3,
    /// The corner of greatest x, y and z.
    pub max: Vec3,
}

impl BoxSolid {
    /// Whether `p` lies in the box (faces included): within a slack of `1e-9` of the
    /// box's largest extent of a face counts as on it, so that a lattice node on a face
    /// stays inside however the corner was summed (`x + width` rounds either way).
    pub fn contains(&self, p: Vec3) -> bool {
        let extent = (0..3)
            .map(|c| self.max[c] - self.min[c])
            .fold(0.0, Real::max);
        let slack = crate::real::slack(1e-9) * extent;
        (0..3).all(|c| p[c] >= self.min[c] - slack && p[c] <= self.max[c] + slack)
    }

    /// The lattice cells `[first, last]` along each axis that hold its nodes (a
    /// superset: the caller tests each node).
    pub fn cells(&self, l0: Real) -> [[i64; 2]; 3] {
        let cell = |c: Real| crate::real::floor(c / l0) as i64;
        [0, 1, 2].map(|c| [cell(self.min[c]), cell(self.max[c])])
    }
}

/// The box solids of a 3D tank: obstacles on the fluid's lattice, classified like the
/// 2D solids ([`super::solids::Solids`]): every node inside a box is a particle of the
/// first box holding it, in layer `m - 1` where `m` is its Chebyshev distance to the
/// nearest open node (inside the tank and in no box); `layers.wall` layers of wall
/// particles, dummies behind them, nothing deeper.
#[derive(Clone, Copy, Debug)]
pub struct BoxSolids<'a> {
    /// The boxes.
    pub bodies: &'a [BoxSolid],
    /// The tank's inside `[width, height, depth]`: open nodes lie in it (and above it).
    pub tank: Vec3,
    /// Lattice spacing `l0` (m).
    pub l0: Real,
}

impl BoxSolids<'_> {
    /// The first box containing `p`.
    pub fn owner(&self, p: Vec3) -> Option<usize> {
        self.bodies.iter().position(|b| b.contains(p))
    }

    /// Whether `p` lies in any box: a fluid box leaves such nodes empty.
    pub fn occupied(&self, p: Vec3) -> bool {
        self.owner(p).is_some()
    }

    /// Whether the node of lattice indices `ijk` is open.
    fn open(&self, ijk: [i64; 3]) -> bool {
        let p = ijk.map(|c| node(c, self.l0));
        let inside = p[0] > 0.0 && p[0] < self.tank[0] && p[1] > 0.0;
        inside && p[2] > 0.0 && p[2] < self.tank[2] && !self.occupied(p)
    }

    /// Feeds the particles of every box to `sink`, box by box, x fastest, then y, then
    /// z: the nodes it owns within `layers.total()` of an open node, as wall or dummy by
    /// their layer.
    pub fn particles(
        &self,
        layers: TankLayers,
        sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>,
    ) -> Result<(), Error> {
        let l0 = self.l0;
        let solids = LayeredSolids {
            count: self.bodies.len(),
            range: |k: usize| self.bodies[k].cells(l0),
            owner: |ijk: [i64; 3]| self.owner(ijk.map(|c| node(c, l0))),
            open: |ijk| self.open(ijk),
        };
        solids.particles(layers, l0, sink)
    }
}

/// Solids given node by node, layered like the tank: solid `k` of `0..count` owns the
/// nodes of `range(k)` for which `owner` is `Some(k)`; those within `layers.total()`
/// (Chebyshev) of a node for which `open` holds become particles of their layer. The
/// box obstacles ([`BoxSolids`]) and any solid a caller voxelises (a closed surface)
/// share it.
pub struct LayeredSolids<R, O, P> {
    /// How many solids.
    pub count: usize,
    /// The node index ranges `[first, last]` per axis of solid `k`.
    pub range: R,
    /// The solid owning a node.
    pub owner: O,
    /// Whether a node is open (inside the tank and in no solid).
    pub open: P,
}

impl<R, O, P> LayeredSolids<R, O, P>
where
    R: Fn(usize) -> [[i64; 2]; 3],
    O: Fn([i64; 3]) -> Option<usize>,
    P: Fn([i64; 3]) -> bool,
{
    /// Feeds the particles to `sink`, solid by solid, x fastest, then y, then z.
    pub fn particles(
        &self,
        layers: TankLayers,
        l0: Real,
        sink: &mut impl FnMut(Kind, Vec3) -> Result<(), Error>,
    ) -> Result<(), Error> {
        let reach = layers.total() as i64;
        for solid in 0..self.count {
            let [[i0, i1], [j0, j1], [k0, k1]] = (self.range)(solid);
            for k in k0..=k1 {
                for j in j0..=j1 {
                    for i in i0..=i1 {
                        if (self.owner)([i, j, k]) != Some(solid) {
                            continue;
                        }
                        if let Some(d) = distance_to_open([i, j, k], reach, &self.open) {
                            sink(layers.kind(d as usize - 1), [i, j, k].map(|c| node(c, l0)))?;
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A box of 10 x 6 x 4 nodes on the floor of a tank, away from its walls: layers
    /// grow from its top and four sides, not from the floor.
    #[test]
    fn a_box_on_the_floor_has_a_wall_skin_and_dummies_inside() {
        let bodies = [BoxSolid {
            min: [1.0, 0.0, 1.0],
            max: [2.0, 0.6, 1.4],
        }];
        let s = BoxSolids {
            bodies: &bodies,
            tank: [4.0, 2.0, 3.0],
            l0: 0.1,
        };
        let layers = TankLayers { wall: 1, dummy: 1 };
        let mut count = [0usize; 3];
        s.particles(layers, &mut |kind, p| {
            assert!(bodies[0].contains(p));
            count[kind.code() as usize] += 1;
            Ok(())
        })
        .unwrap();
        // 240 nodes. The skin (an open node one step away) is the top layer and the four
        // sides; the 8 x 5 x 2 core under it is two steps from open water: dummies.
        assert_eq!(count[Kind::Wall.code() as usize], 240 - 8 * 5 * 2);
        assert_eq!(count[Kind::Dummy.code() as usize], 8 * 5 * 2);
        assert_eq!(count[Kind::Fluid.code() as usize], 0);
    }
}
