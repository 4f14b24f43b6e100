//! Flows of the 3D solver: still water in a box and over a box obstacle, the dry dam
//! break against the 2D run and Koshizuka & Oka's curve, and a gate that lifts.

use super::three_d::{arenas, params_3d, with_solver, Sink};
use mps_nostd::geometry::TankLayers;
use mps_nostd::particles::boxes;
use mps_nostd::{Capacity, Error, Kind, Params, Preconditioner, Solver};

/// The bundled scheme (mixed source, gradient correction, PPE radius 3.1 l0) for still
/// water `h` deep in a box `side` wide, with the domain around it.
fn still_params(l0: f64, h: f64, side: f64) -> (Params, TankLayers) {
    let layers = TankLayers::filling(2, 3.1 * l0, l0);
    let out = (layers.total() as f64 + 1.0) * l0;
    let mut p = params_3d(l0, 1e-3, [-out; 3], [side + out, h + 0.1, side + out]);
    p.source = mps_nostd::PpeSource::mixed(0.01);
    p.gradient_correction = true;
    (p, layers)
}

/// What [`still_water`] measured: the probe particles' mean pressure over `rho g (h -
/// y)`, the rms speed over `sqrt(g h)` (both over the second half of the steps) and the
/// CG iterations a step.
struct Still {
    ratio: f64,
    vrms: f64,
    iterations: f64,
}

/// Steps `s` (still water `h` deep) `steps` times, calling `check(s, step)` after each.
fn still_water(
    s: &mut Solver<3>,
    (h, steps): (f64, usize),
    probe: &[usize],
    mut check: impl FnMut(&Solver<3>, usize),
) -> Still {
    let fluid: Vec<usize> = (0..s.len()).filter(|&i| s.kind(i) == Kind::Fluid).collect();
    let (mut sum, mut exact, mut v2, mut samples, mut iterations) = (0.0, 0.0, 0.0, 0, 0);
    for k in 0..steps {
        iterations += s.step().unwrap().cg_iterations;
        check(s, k);
        if k >= steps / 2 {
            for &i in probe {
                sum += s.pressure()[i];
                exact += 1000.0 * 9.81 * (h - s.y()[i]);
            }
            for &i in &fluid {
                v2 += s.u()[i].powi(2) + s.v()[i].powi(2) + s.w()[i].powi(2);
            }
            samples += 1;
        }
    }
    assert_eq!(s.retired(), 0);
    Still {
        ratio: sum / exact,
        vrms: (v2 / (samples * fluid.len()) as f64).sqrt() / (9.81 * h).sqrt(),
        iterations: iterations as f64 / steps as f64,
    }
}

/// The fluid particles of `s` at `r` for which `keep(r)`.
fn fluid_where(s: &Solver<3>, keep: impl Fn([f64; 3]) -> bool) -> Vec<usize> {
    (0..s.len())
        .filter(|&i| s.kind(i) == Kind::Fluid && keep([s.x()[i], s.y()[i], s.z()[i]]))
        .collect()
}

/// Water 0.2 m deep at rest in a box 0.1 x 0.1 m (l0 = 0.01 m, 8896 particles, the
/// bundled scheme), 0.5 s undamped: the floor pressure within 2 % of `rho g h`
/// (measured 0.983; 0.973 at 0.1 m deep, so the deficit is the surface's, about 0.35 l0
/// of depth) and the jitter below 0.03 sqrt(g h) (measured 0.020). With 4.0 l0 at 0.1 m:
/// 0.997 and 0.046; eq. (12): 1.009 and 0.092.
#[test]
fn hydrostatic_box_in_3d() {
    let (l0, h, side) = (0.01, 0.2, 0.1);
    let (p, layers) = still_params(l0, h, side);
    let build = move |sink: &mut Sink| {
        boxes::fluid_box([0.0; 3], [side, h, side], l0, &mut |k, r| sink(k, r))?;
        boxes::tank(
            [side, h + 0.05, side],
            l0,
            layers,
            [false; 2],
            &mut |k, r| sink(k, r),
        )
    };
    with_solver(p, build, |s| {
        let inner = |c: f64| c > 3.0 * l0 && c < side - 3.0 * l0;
        let bottom = fluid_where(s, |r| r[1] < l0 && inner(r[0]) && inner(r[2]));
        let m = still_water(s, (h, 500), &bottom, |_, _| ());
        eprintln!(
            "3D hydrostatic box: {} particles, floor pressure / rho g h = {:.4}, rms speed {:.4} sqrt(g h), {:.1} CG iterations a step",
            s.len(),
            m.ratio,
            m.vrms,
            m.iterations
        );
        assert!(
            (m.ratio - 1.0).abs() < 0.02,
            "floor pressure ratio {}",
            m.ratio
        );
        assert!(m.vrms < 0.03, "rms speed {} sqrt(g h)", m.vrms);
    });
}

/// Still water 0.12 m deep over a box obstacle 0.04 x 0.05 x 0.04 m on the floor of a
/// 0.1 x 0.1 m tank (the 3D solids on the fluid's lattice), 0.3 s: no fluid particle
/// gets into the box, the water stays at rest (measured 0.028 sqrt(g h)), and the fluid
/// just above the box's top reads the hydrostatic pressure of the 7 layers over it
/// (measured 0.959: the surface's deficit of about 0.35 l0, as in the open box).
#[test]
fn still_water_over_a_box_obstacle_in_3d() {
    let (l0, h, side) = (0.01, 0.12, 0.1);
    let (p, layers) = still_params(l0, h, side);
    let bodies = [boxes::BoxSolid {
        min: [0.03, 0.0, 0.03],
        max: [0.07, 0.05, 0.07],
    }];
    let solids = boxes::BoxSolids {
        bodies: &bodies,
        tank: [side, h + 0.05, side],
        l0,
    };
    let build = move |sink: &mut Sink| {
        boxes::fluid_box([0.0; 3], [side, h, side], l0, &mut |k, r| {
            if solids.occupied(r) {
                Ok(())
            } else {
                sink(k, r)
            }
        })?;
        boxes::tank(solids.tank, l0, layers, [false; 2], &mut |k, r| sink(k, r))?;
        solids.particles(layers, &mut |k, r| sink(k, r))
    };
    // More than l0/2 inside the box.
    let deep = boxes::BoxSolid {
        min: bodies[0].min.map(|c| c + 0.5 * l0),
        max: bodies[0].max.map(|c| c - 0.5 * l0),
    };
    with_solver(p, build, |s| {
        let over = |c: f64| c > 0.04 && c < 0.06;
        let above = fluid_where(s, |r| {
            r[1] > 0.05 && r[1] < 0.05 + l0 && over(r[0]) && over(r[2])
        });
        assert!(!above.is_empty());
        let m = still_water(s, (h, 300), &above, |s, k| {
            let inside = fluid_where(s, |r| deep.contains(r));
            assert!(inside.is_empty(), "step {k}: fluid in the box: {inside:?}");
        });
        eprintln!(
            "3D water over a box: {} particles, pressure over the top / rho g (h - y) = {:.4}, rms speed {:.4} sqrt(g h)",
            s.len(),
            m.ratio,
            m.vrms
        );
        assert!(
            (m.ratio - 1.0).abs() < 0.06,
            "pressure over the box {}",
            m.ratio
        );
        assert!(m.vrms < 0.04, "rms speed {} sqrt(g h)", m.vrms);
    });
}

/// The furthest x (in `l0` bins from x = 0) reached through contiguous bins of water at
/// least one particle layer deep: `layers` particles per bin per layer of depth (1 in
/// 2D, the tank's depth in `l0` in 3D).
fn water_front(x: &[f64], fluid: &[bool], l0: f64, layers: usize) -> f64 {
    let bins = 200;
    let mut count = vec![0usize; bins];
    for (i, &xi) in x.iter().enumerate() {
        if fluid[i] && xi >= 0.0 {
            let b = (xi / l0) as usize;
            if b < bins {
                count[b] += 1;
            }
        }
    }
    let reached = count.iter().take_while(|&&c| c >= layers).count();
    reached as f64 * l0
}

/// The dry dam break (column L = 0.15 m by 2L, tank 4L, free-slip walls, the bundled
/// scheme at 3.1 l0, Jacobi CG) at l0 = L/15 in 2D and as a 3D box 3 l0 deep (31k
/// particles): at T = t sqrt(2g/L) = 1, 1.5, 2 and 2.5 the 3D water front is within
/// 0.15 L of Koshizuka & Oka's MPS curve, and up to T = 2 within one bin (l0 = 0.067 L)
/// of the 2D one. Measured: 3D 1.467 / 2.000 / 2.600 / 3.200 L, 2D 1.533 / 2.067 /
/// 2.667 / 3.400 L, K&O 1.550 / 2.053 / 2.629 / 3.321 L. At T = 2.5 the 3D front is
/// 0.20 L behind the 2D one (0.13 L with the box 6 l0 deep): the side walls of a narrow
/// box still hold it back.
#[test]
fn the_3d_dam_break_front_follows_the_2d_one() {
    let (l0, width, height, tank, depth) = (0.01, 0.15f64, 0.30, [0.6, 0.45], 0.03);
    let layers = TankLayers::filling(2, 3.1 * l0, l0);
    let out = (layers.total() as f64 + 1.0) * l0;
    let mut p2 = Params::water(l0, 5e-4, [-out, -out], [tank[0] + out, tank[1] + 0.1]);
    p2.re_large_ratio = 3.1;
    p2.source = mps_nostd::PpeSource::mixed(0.01);
    p2.gradient_correction = true;
    p2.adaptive_dt = true;
    p2.wall = mps_nostd::WallCondition::FreeSlip;
    p2.preconditioner = Preconditioner::Jacobi;
    let p3 = Params {
        depth: Some([-out, depth + out]),
        ..p2
    };
    let scale = (2.0 * 9.81 / width).sqrt();
    let marks = [1.0, 1.5, 2.0, 2.5];
    let fronts_2d: Vec<f64> = {
        let cap_n = {
            let mut n = 0;
            mps_nostd::geometry::dam_break(
                width,
                height,
                tank[0],
                tank[1],
                l0,
                layers,
                &mut |_, _, _| {
                    n += 1;
                    Ok(())
                },
            )
            .unwrap();
            n
        };
        let cap = Capacity::for_particles(cap_n, &p2);
        let (mut fa, mut ua) = arenas(&cap);
        let mut s = Solver::<2>::new(p2, cap, &mut fa, &mut ua).unwrap();
        mps_nostd::geometry::dam_break(
            width,
            height,
            tank[0],
            tank[1],
            l0,
            layers,
            &mut |k, x, y| s.add(k, x, y),
        )
        .unwrap();
        s.prepare().unwrap();
        marks
            .iter()
            .map(|&t| {
                while s.time() * scale < t {
                    s.step().unwrap();
                }
                let fluid: Vec<bool> = (0..s.len()).map(|i| s.kind(i) == Kind::Fluid).collect();
                water_front(s.x(), &fluid, l0, 1)
            })
            .collect()
    };
    let build = move |sink: &mut Sink| {
        boxes::dam_break(
            [width, height, depth],
            [tank[0], tank[1], depth],
            l0,
            layers,
            &mut |k, r| sink(k, r),
        )
    };
    let nz = (depth / l0).round() as usize;
    let fronts_3d: Vec<f64> = with_solver(p3, build, |s| {
        marks
            .iter()
            .map(|&t| {
                while s.time() * scale < t {
                    s.step().unwrap();
                }
                let fluid: Vec<bool> = (0..s.len()).map(|i| s.kind(i) == Kind::Fluid).collect();
                water_front(s.x(), &fluid, l0, nz)
            })
            .collect()
    });
    let ko = mps_host::reference::koshizuka_oka_mps();
    let (t_ko, z_ko): (Vec<f64>, Vec<f64>) = ko.into_iter().unzip();
    for k in 0..marks.len() {
        let (z2, z3) = (fronts_2d[k] / width, fronts_3d[k] / width);
        let z = mps_host::reference::interpolate(&t_ko, &z_ko, marks[k]).unwrap();
        eprintln!(
            "T = {}: water front 2D {z2:.3} L, 3D {z3:.3} L, K&O {z:.3} L",
            marks[k]
        );
        if marks[k] <= 2.0 {
            let bin = l0 / width + 1e-9;
            assert!(
                (z3 - z2).abs() <= bin,
                "T = {}: 3D {z3} L, 2D {z2} L",
                marks[k]
            );
        }
        assert!(
            (z3 - z).abs() <= 0.15,
            "T = {}: 3D {z3} L, K&O {z} L",
            marks[k]
        );
    }
}

/// A gate in 3D (section 4.1): the column of the dam break held 0.1 s behind a plate of
/// wall particles across the whole depth, which then lifts at 1.5 m/s (a motion in the
/// x-y plane, as in 2D). While it is closed no water passes its face and the column
/// stays at rest (measured 0.020 sqrt(g H) at the lift); once it is lifted the water runs
/// under it and on (0.203 m, past the plate's far face at 0.10 m, at 0.25 s).
#[test]
fn a_gate_holds_the_column_then_lifts_in_3d() {
    let (l0, width, height, depth) = (0.01, 0.06, 0.12, 0.03);
    let tank = [0.24, 0.16, depth];
    let layers = TankLayers::filling(2, 3.1 * l0, l0);
    let out = (layers.total() as f64 + 1.0) * l0;
    let mut p = params_3d(l0, 5e-4, [-out; 3], [tank[0] + out, 0.5, depth + out]);
    p.source = mps_nostd::PpeSource::mixed(0.01);
    p.gradient_correction = true;
    p.motions[0] = Some(mps_nostd::Motion {
        start: 0.1,
        end: 0.3,
        velocity: [0.0, 1.5],
        after: mps_nostd::AfterMotion::Hold,
    });
    let plate = 4.0 * l0;
    let (gate, gate_size) = ([width, 0.0, 0.0], [plate, height + l0, depth]);
    // The case's particles, the gate's last (`moving`).
    let build = move |sink: &mut dyn FnMut(Kind, [f64; 3], bool) -> Result<(), Error>| {
        let mut still = |k, r| sink(k, r, false);
        boxes::dam_break([width, height, depth], tank, l0, layers, &mut still)?;
        boxes::block(Kind::Wall, gate, gate_size, l0, &mut |k, r| {
            sink(k, r, true)
        })
    };
    let mut n = 0;
    build(&mut |_, _, _| {
        n += 1;
        Ok(())
    })
    .unwrap();
    let cap = Capacity::for_particles(n, &p);
    let (mut fa, mut ua) = arenas(&cap);
    let mut s = Solver::<3>::new(p, cap, &mut fa, &mut ua).unwrap();
    build(&mut |k, r, moving| {
        if moving {
            s.add_in_motion_at(k, r, 0)
        } else {
            s.add_at(k, r, [0.0; 3])
        }
    })
    .unwrap();
    s.prepare().unwrap();
    let furthest = |s: &Solver<3>| {
        (0..s.len())
            .filter(|&i| s.kind(i) == Kind::Fluid)
            .map(|i| s.x()[i])
            .fold(f64::MIN, f64::max)
    };
    while s.time() < 0.1 {
        s.step().unwrap();
        assert!(
            furthest(&s) < width,
            "t = {}: water past the closed gate",
            s.time()
        );
    }
    let v2: f64 = (0..s.len())
        .filter(|&i| s.kind(i) == Kind::Fluid)
        .map(|i| s.u()[i].powi(2) + s.v()[i].powi(2) + s.w()[i].powi(2))
        .sum();
    let n_fluid = (0..s.len()).filter(|&i| s.kind(i) == Kind::Fluid).count();
    let vrms = (v2 / n_fluid as f64).sqrt() / (9.81 * height).sqrt();
    while s.time() < 0.25 {
        s.step().unwrap();
    }
    let front = furthest(&s);
    eprintln!(
        "3D gate: rms speed {vrms:.4} sqrt(g H) at the lift; furthest water {front:.3} m at 0.25 s"
    );
    assert!(vrms < 0.05, "the held column moves at {vrms} sqrt(g H)");
    assert!(
        front > width + plate + 2.0 * l0,
        "the water did not pass the lifted gate: {front}"
    );
    assert_eq!(s.retired(), 0);
}
