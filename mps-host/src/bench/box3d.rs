//! `mps bench --depth D`: the 3D core (`Solver<3>`) on a case's column and tank made a
//! box `D` deep, with the core's 3D builders ([`mps_nostd::particles::boxes`]). Case
//! files are 2D; this times the 3D step on the same flow before 3D cases exist.

use super::{timed, BenchRow};
use crate::case::{Case, ColumnSpec};
use crate::run::threads::Threads;
use crate::run::Arenas;
use anyhow::{bail, Result};
use mps_nostd::geometry::TankLayers;
use mps_nostd::particles::{boxes, Vec3};
use mps_nostd::{Capacity, Error, Kind, Params, Solver};

/// Where a builder puts each particle.
type Sink<'s> = dyn FnMut(Kind, Vec3) -> Result<(), Error> + 's;

/// A case's column across a box tank's whole depth.
struct BoxCase {
    column: ColumnSpec,
    tank: Vec3,
    l0: f64,
    layers: TankLayers,
}

impl BoxCase {
    /// Feeds the column's particles, then the tank's, to `sink`.
    fn build(&self, sink: &mut Sink) -> Result<(), Error> {
        let c = &self.column;
        let (min, size) = ([c.x, c.y, 0.0], [c.width, c.height, self.tank[2]]);
        boxes::fluid_box(min, size, self.l0, &mut |k, r| sink(k, r))?;
        boxes::tank(self.tank, self.l0, self.layers, [false; 2], &mut |k, r| {
            sink(k, r)
        })
    }
}

/// The 3D parameters and the particles of `c` (already refined) made `depth` deep: its
/// one column across the whole depth in its tank, the case's own preconditioner.
fn box_of(c: &Case, depth: f64) -> Result<(Params, BoxCase)> {
    let g = &c.geometry;
    let plain = g.columns.len() == 1 && g.gate.is_none() && g.bed_depth == 0.0;
    if !plain || c.has_solids() || c.mirror() || g.initial.is_some() {
        bail!(
            "--depth builds one column and the tank in 3D; case `{}` has more (a gate, a bed, solids, mirror walls, several columns or an initial file)",
            c.name
        );
    }
    if !(depth > 0.0 && depth.is_finite()) {
        bail!("--depth {depth} must be a positive length in metres");
    }
    let mut p = c.params();
    if p.wall_pressure.from_fluid() {
        bail!("--depth: `model.wall_pressure = \"extrapolated\"` is 2D only");
    }
    let margin = -p.domain_min[0];
    p.depth = Some([-margin, depth + margin]);
    let case = BoxCase {
        column: g.columns[0].clone(),
        tank: [g.tank_width, g.tank_height, depth],
        l0: g.l0,
        layers: c.layers(),
    };
    Ok((p, case))
}

/// Times `steps` steps of `case` at `l0` as a 3D box `depth` deep, after `warmup`
/// seconds of untimed flow; prints the particles and the arena bytes per particle.
pub fn bench_box(
    case: &Case,
    (l0, depth): (f64, f64),
    warmup: f64,
    steps: u64,
    exec: &Threads,
) -> Result<BenchRow> {
    let mut c = case.clone();
    c.refine(l0)?;
    let (p, case_3d) = crate::exit::bad_input(box_of(&c, depth))?;
    let mut n = 0;
    case_3d.build(&mut |_, _| {
        n += 1;
        Ok(())
    })?;
    let capacity = Capacity::for_particles(n, &p);
    let mut arenas = Arenas::allocate(capacity, c.memory_limit())?;
    println!(
        "3D box {depth} m deep at l0 = {l0}: {n} particles, {} neighbour slots, {} cells, {} bytes ({} per particle)",
        capacity.neighbours,
        capacity.cells,
        capacity.bytes(),
        capacity.bytes() / n.max(1)
    );
    let mut s = Solver::<3>::new(p, capacity, &mut arenas.f64s, &mut arenas.u32s)?;
    case_3d.build(&mut |k, r| s.add_at(k, r, [0.0; 3]))?;
    s.prepare()?;
    while s.time() < warmup {
        exec.install(|| s.step_on(exec))?;
    }
    timed(&mut s, format!("{l0} x {depth} m (3D)"), l0, steps, exec)
}
