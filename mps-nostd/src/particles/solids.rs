//! Solid bodies inside the tank, turned into wall and dummy particles on the fluid's
//! lattice (section 3.5): obstacles (rectangles) and polygons (sloped beds, walls of any
//! shape).
//!
//! A solid is a closed region of the plane. Every lattice node (the cell centres
//! `((i + 1/2) l0, (j + 1/2) l0)` the fluid blocks and the tank use) that lies inside a
//! solid becomes a particle of that solid; its layer is its lattice distance to the
//! nearest open node, `max(|di|, |dj|) - 1` (the open nodes are those inside the tank
//! and outside every solid), exactly as the tank's corners are layered. Layers below
//! `wall` are wall particles, the next `dummy` layers dummy particles, and nodes deeper
//! inside are left out: nothing within the largest kernel radius of the fluid is
//! missing. A face that is not a lattice line becomes a staircase of nodes, the usual
//! wall of a particle method on a fixed lattice.

use crate::error::Error;
use crate::particles::geometry::TankLayers;
use crate::particles::Kind;
use crate::real::Real;

/// A solid body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solid<'a> {
    /// The rectangle `[x0, x1] x [y0, y1]` (an obstacle).
    Rect {
        /// Left edge (m).
        x0: Real,
        /// Bottom edge (m).
        y0: Real,
        /// Right edge (m).
        x1: Real,
        /// Top edge (m).
        y1: Real,
    },
    /// The inside of the closed polygon through `vertices` (the last joins the first),
    /// by the even-odd rule.
    Polygon(&'a [[Real; 2]]),
}

impl Solid<'_> {
    /// Whether `(x, y)` lies in the solid. Rectangles are closed; a polygon takes each
    /// edge half-open in `y` (the crossing rule), so two polygons that share an edge
    /// never both contain a point of it.
    pub fn contains(&self, x: Real, y: Real) -> bool {
        match *self {
            Solid::Rect { x0, y0, x1, y1 } => x >= x0 && x <= x1 && y >= y0 && y <= y1,
            Solid::Polygon(v) => {
                let mut inside = false;
                for (k, a) in v.iter().enumerate() {
                    let b = v[(k + 1) % v.len()];
                    if (a[1] > y) != (b[1] > y) {
                        let xc = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                        if x < xc {
                            inside = !inside;
                        }
                    }
                }
                inside
            }
        }
    }

    /// The lattice cells `(i, j)` of spacing `l0` that cover the bounding box, rows from
    /// the bottom; their nodes are at [`node`]`(i, l0)`, [`node`]`(j, l0)`.
    pub fn cells(&self, l0: Real) -> impl Iterator<Item = (i64, i64)> {
        let [x0, y0, x1, y1] = self.bounds();
        let cell = |c: Real| crate::real::floor(c / l0) as i64;
        let (i0, i1, j0, j1) = (cell(x0), cell(x1), cell(y0), cell(y1));
        (j0..=j1).flat_map(move |j| (i0..=i1).map(move |i| (i, j)))
    }

    /// The bounding box `[xmin, ymin, xmax, ymax]`.
    pub fn bounds(&self) -> [Real; 4] {
        match *self {
            Solid::Rect { x0, y0, x1, y1 } => [x0, y0, x1, y1],
            Solid::Polygon(v) => v.iter().fold(
                [
                    Real::INFINITY,
                    Real::INFINITY,
                    Real::NEG_INFINITY,
                    Real::NEG_INFINITY,
                ],
                |b, p| {
                    [
                        b[0].min(p[0]),
                        b[1].min(p[1]),
                        b[2].max(p[0]),
                        b[3].max(p[1]),
                    ]
                },
            ),
        }
    }
}

/// The solids of a case, in order: a node inside several belongs to the first.
#[derive(Clone, Copy, Debug)]
pub struct Solids<'a> {
    /// The bodies.
    pub bodies: &'a [Solid<'a>],
    /// The tank's inner region `[0, width] x [0, height]`: the open nodes lie inside
    /// it (and above it, where the tank is open).
    pub tank: [Real; 2],
    /// Lattice spacing `l0` (m).
    pub l0: Real,
}

impl Solids<'_> {
    /// The first solid containing `(x, y)`.
    pub fn owner(&self, x: Real, y: Real) -> Option<usize> {
        self.bodies.iter().position(|s| s.contains(x, y))
    }

    /// Whether `(x, y)` lies in any solid: a fluid block leaves such nodes empty.
    pub fn occupied(&self, x: Real, y: Real) -> bool {
        self.owner(x, y).is_some()
    }

    /// Whether the node `(x, y)` is open: inside the tank's walls and in no solid.
    fn open(&self, x: Real, y: Real) -> bool {
        x > 0.0 && x < self.tank[0] && y > 0.0 && !self.occupied(x, y)
    }

    /// The centre of lattice cell `i` along an axis.
    fn node(&self, i: i64) -> Real {
        node(i, self.l0)
    }

    /// The lattice distance of node `(i, j)` to the nearest open node, `max(|di|, |dj|)`,
    /// if one lies within `reach`.
    fn distance_to_open(&self, i: i64, j: i64, reach: i64) -> Option<i64> {
        (1..=reach).find(|&d| {
            (-d..=d).any(|a| {
                [(a, -d), (a, d), (-d, a), (d, a)]
                    .iter()
                    .any(|&(di, dj)| self.open(self.node(i + di), self.node(j + dj)))
            })
        })
    }

    /// Feeds the particles of every solid to `sink`, solid by solid, rows from the
    /// bottom: the nodes it owns within `layers.total()` of an open node, as wall or
    /// dummy by their layer (see the module notes).
    pub fn particles(
        &self,
        layers: TankLayers,
        sink: &mut impl FnMut(Kind, Real, Real) -> Result<(), Error>,
    ) -> Result<(), Error> {
        let reach = layers.total() as i64;
        for (k, s) in self.bodies.iter().enumerate() {
            for (i, j) in s.cells(self.l0) {
                let (x, y) = (self.node(i), self.node(j));
                if self.owner(x, y) != Some(k) {
                    continue;
                }
                if let Some(d) = self.distance_to_open(i, j, reach) {
                    let layer = (d - 1) as usize;
                    let kind = if layer < layers.wall {
                        Kind::Wall
                    } else {
                        Kind::Dummy
                    };
                    sink(kind, x, y)?;
                }
            }
        }
        Ok(())
    }
}

/// The centre `(i + 1/2) l0` of lattice cell `i` along an axis: where the fluid blocks,
/// the tank and the solids put their particles.
pub fn node(i: i64, l0: Real) -> Real {
    (i as Real + 0.5) * l0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collect(s: &Solids, layers: TankLayers) -> ([usize; 3], [Real; 4]) {
        let mut count = [0usize; 3];
        let mut b = [
            Real::INFINITY,
            Real::INFINITY,
            Real::NEG_INFINITY,
            Real::NEG_INFINITY,
        ];
        s.particles(layers, &mut |k, x, y| {
            count[k.code() as usize] += 1;
            b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
            Ok(())
        })
        .unwrap();
        (count, b)
    }

    #[test]
    fn a_box_on_the_floor_has_a_wall_skin_and_dummies_inside() {
        // 10 x 6 nodes standing on the floor in a tank of 40 x 20 cells.
        let bodies = [Solid::Rect {
            x0: 1.0,
            y0: 0.0,
            x1: 2.0,
            y1: 0.6,
        }];
        let s = Solids {
            bodies: &bodies,
            tank: [4.0, 2.0],
            l0: 0.1,
        };
        let layers = TankLayers { wall: 2, dummy: 2 };
        let (count, b) = collect(&s, layers);
        // The floor side is closed: layers grow from the left, top and right faces.
        // Walls: 2 rows under the top (2 x 10) and 2 columns on each side below them
        // (2 x 2 x 4); dummies: the next ring, rows 3-4 from the top (2 x 6) and columns
        // 3-4 on each side below (2 x 2 x 2); the 2 x 2 core is deeper than 4 layers.
        assert_eq!(count, [0, 20 + 16, 12 + 8]);
        let close = |a: Real, e: Real| crate::real::fabs(a - e) < 1e-12;
        assert!(close(b[0], 1.05) && close(b[1], 0.05) && close(b[2], 1.95) && close(b[3], 0.55));
    }

    #[test]
    fn a_slope_is_a_staircase_of_nodes_below_its_line() {
        // The triangle under y = x / 2 from x = 0 to 2 against the right wall at 2.
        let tri = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]];
        let bodies = [Solid::Polygon(&tri)];
        let s = Solids {
            bodies: &bodies,
            tank: [2.0, 2.0],
            l0: 0.1,
        };
        let layers = TankLayers { wall: 1, dummy: 0 };
        let mut nodes = 0;
        s.particles(layers, &mut |k, x, y| {
            assert_eq!(k, Kind::Wall);
            assert!(y < 0.5 * x, "({x}, {y}) is above the slope");
            // One layer: the open node above is at most one step away.
            assert!(y + 0.1 >= 0.5 * x - 0.1 - 1e-12, "({x}, {y}) is too deep");
            nodes += 1;
            Ok(())
        })
        .unwrap();
        assert!(nodes >= 20, "{nodes} wall nodes");
    }

    #[test]
    fn shared_edges_belong_to_one_polygon() {
        let left = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let right = [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]];
        let (a, b) = (Solid::Polygon(&left), Solid::Polygon(&right));
        for y in [0.05, 0.5, 0.95] {
            assert!(a.contains(1.0, y) != b.contains(1.0, y));
        }
        assert!(a.contains(0.5, 0.5) && !a.contains(1.5, 0.5) && b.contains(1.5, 0.5));
    }
}
