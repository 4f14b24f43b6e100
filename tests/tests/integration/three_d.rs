//! The solver in three dimensions (`Solver<3>`): the cubic lattice's constants by hand,
//! the 27-cell grid search against brute force, number density and gradient on exact
//! fields, still water in a box, the same bits on any number of threads and through a
//! checkpoint, the 2D-only models refused by name, and the collision distance that
//! keeps a spray particle out of a 3D wall. Flows in 3D are in
//! [`super::three_d_flows`].

use mps_host::run::threads::Threads;
use mps_nostd::boundary::mirror::Walls;
use mps_nostd::geometry::TankLayers;
use mps_nostd::models::gradient::{self, GradientModel};
use mps_nostd::models::kernel::KernelConstants;

use mps_nostd::particles::{boxes, Vec3, View};
use mps_nostd::{AfterMotion, Motion};
use mps_nostd::{
    Capacity, Error, GradientVariant, Kind, Param, Params, Preconditioner, Solver, WallContact,
};

pub(super) type Sink<'s> = dyn FnMut(Kind, Vec3) -> Result<(), Error> + 's;

/// 3D parameters over the box `[min, max]`: the paper's water, the PPE radius of 3D
/// codes (3.1 l0) and Jacobi CG.
pub(super) fn params_3d(l0: f64, dt: f64, min: Vec3, max: Vec3) -> Params {
    let mut p = Params::water(l0, dt, [min[0], min[1]], [max[0], max[1]]);
    p.depth = Some([min[2], max[2]]);
    p.re_large_ratio = 3.1;
    p.preconditioner = Preconditioner::Jacobi;
    p
}

/// Zeroed arenas for `cap`.
pub(super) fn arenas(cap: &Capacity) -> (Vec<f64>, Vec<u32>) {
    (vec![0.0; cap.f64_words()], vec![0; cap.u32_words()])
}

/// Builds the particles of `build` into a prepared `Solver<3>` under `p` and hands it
/// to `f`.
pub(super) fn with_solver<R>(
    p: Params,
    build: impl Fn(&mut Sink) -> Result<(), Error>,
    f: impl FnOnce(&mut Solver<3>) -> R,
) -> R {
    let mut n = 0;
    build(&mut |_, _| {
        n += 1;
        Ok(())
    })
    .unwrap();
    let cap = Capacity::for_particles(n, &p);
    assert_eq!(cap.dimension, 3);
    let (mut fa, mut ua) = arenas(&cap);
    let mut s = Solver::<3>::new(p, cap, &mut fa, &mut ua).unwrap();
    build(&mut |k, r| s.add_at(k, r, [0.0; 3])).unwrap();
    s.prepare().unwrap();
    f(&mut s)
}

/// A deterministic jitter in `[-a, a]` for particle `i`, component `c`.
fn jitter(i: usize, c: usize, a: f64) -> f64 {
    let mut h = (i as u64 * 3 + c as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    h ^= h >> 29;
    h = h.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h ^= h >> 32;
    a * (2.0 * (h % 1_000_001) as f64 / 1e6 - 1.0)
}

/// A cube of `m^3` fluid particles, spacing `l0`, each moved by up to `a l0` per axis.
fn jittered_cube(m: usize, l0: f64, a: f64) -> impl Fn(&mut Sink) -> Result<(), Error> {
    move |sink| {
        let mut i = 0;
        boxes::fluid_box([0.0; 3], [m as f64 * l0; 3], l0, &mut |k, r| {
            let r = [0, 1, 2].map(|c| r[c] + jitter(i, c, a * l0));
            i += 1;
            sink(k, r)
        })
    }
}

/// Parameters without gravity around a cube of side `m l0`.
fn cube_params(m: usize, l0: f64) -> Params {
    let side = m as f64 * l0;
    let mut p = params_3d(l0, 1e-4, [-side; 3], [2.0 * side; 3]);
    p.gravity = [0.0, 0.0];
    p.source = mps_nostd::PpeSource::mixed(0.01);
    p.gradient_correction = true;
    p
}

/// At `re = 2.1 l0` the cubic lattice has 6 neighbours at `l0`, 12 at `sqrt 2 l0`, 8 at
/// `sqrt 3 l0` and 6 at `2 l0`: `N0 = 32`, and `n0`, `lambda` are their sums.
#[test]
fn cubic_lattice_constants_by_hand() {
    let k = KernelConstants::on_lattice::<3>(2.1, 1.0);
    let shells = [(6.0, 1.0), (12.0, 2.0), (8.0, 3.0), (6.0, 4.0)];
    let w = |r2: f64| 2.1 / r2.sqrt() - 1.0;
    let n0: f64 = shells.iter().map(|&(m, r2)| m * w(r2)).sum();
    let wr2: f64 = shells.iter().map(|&(m, r2)| m * w(r2) * r2).sum();
    assert_eq!(k.count0, 32);
    assert!((k.n0 - n0).abs() < 1e-12, "{} vs {n0}", k.n0);
    assert!((k.lambda - wr2 / n0).abs() < 1e-12);
    assert_eq!(k.dimension, 3.0);
    assert_eq!(k.gradient_coefficient(), 3.0 / k.n0);
    // The 2D constants are those of the square lattice (the 3D sum's k = 0 plane).
    assert_eq!(KernelConstants::on_lattice::<2>(2.1, 1.0).count0, 12);
}

/// Every list holds exactly the particles within the list radius (brute force over all
/// pairs), the near ones first, in a jittered cube.
#[test]
fn grid_lists_equal_brute_force_in_3d() {
    let (m, l0) = (9, 0.01);
    let p = cube_params(m, l0);
    with_solver(p, jittered_cube(m, l0, 0.3), |s| {
        let (x, y, z) = (s.x(), s.y(), s.z());
        let lists = s.neighbour_lists();
        let (radius, near) = (p.list_radius(), p.near_radius());
        for i in 0..s.len() {
            let d2 =
                |j: usize| (x[j] - x[i]).powi(2) + (y[j] - y[i]).powi(2) + (z[j] - z[i]).powi(2);
            let mut brute: Vec<u32> = (0..s.len())
                .filter(|&j| j != i && d2(j) < radius * radius)
                .map(|j| j as u32)
                .collect();
            let mut listed = lists.of(i).to_vec();
            let k = lists.near[i] as usize;
            assert!(listed[..k].iter().all(|&j| d2(j as usize) < near * near));
            assert!(listed[k..].iter().all(|&j| d2(j as usize) >= near * near));
            brute.sort_unstable();
            listed.sort_unstable();
            assert_eq!(listed, brute, "particle {i}");
        }
    });
}

/// The list build keeps the rows of still wall particles that no moving particle came
/// near, and they are the rows a full build gives: a 3D dam break in a tall tank, stepped
/// beside the same run with an unused wall motion defined (with motions every row is
/// built), row for row and to the same bits, while most wall rows are kept.
#[test]
fn kept_wall_rows_are_the_rows_a_full_build_gives() {
    let l0 = 0.01;
    let layers = TankLayers::filling(2, 3.1 * l0, l0);
    let out = (layers.total() as f64 + 1.0) * l0;
    let tank = [0.25, 0.25, 0.04];
    let max = [tank[0] + out, tank[1] + 0.05, tank[2] + out];
    let mut p = params_3d(l0, 1e-3, [-out; 3], max);
    p.adaptive_dt = true;
    let mut full = p;
    full.motions[0] = Some(Motion {
        start: 10.0,
        end: 11.0,
        velocity: [0.0, 1.0],
        after: AfterMotion::Hold,
    });
    let column = [0.08, 0.12, tank[2]];
    let build =
        |sink: &mut Sink| boxes::dam_break(column, tank, l0, layers, &mut |k, r| sink(k, r));
    with_solver(p, build, |a| {
        with_solver(full, build, |b| {
            let (mut kept, mut kept_full, mut builds) = (0, 0, 0);
            for step in 0..120 {
                let (sa, sb) = (a.step().unwrap(), b.step().unwrap());
                (kept, kept_full) = (kept + sa.rows_kept, kept_full + sb.rows_kept);
                builds += sa.list_builds;
                assert_eq!(a.digest(), b.digest(), "step {step}");
                let (la, lb) = (a.neighbour_lists(), b.neighbour_lists());
                for i in 0..a.len() {
                    assert_eq!(la.of(i), lb.of(i), "row {i} at step {step}");
                    assert_eq!(la.near[i], lb.near[i], "row {i} at step {step}");
                }
            }
            let walls = (0..a.len()).filter(|&i| a.kind(i) == Kind::Wall).count();
            eprintln!(
                "{builds} builds kept {kept} of {} wall rows",
                builds * walls
            );
            assert_eq!(kept_full, 0);
            assert!(
                builds > 10 && kept > builds * walls / 2,
                "{kept} of {builds} x {walls}"
            );
        })
    });
}

/// The gradient of `P = a . r` at the centre of a cube: eq. (4) exactly on the lattice
/// (its moments are `n0/3 I`), and with the corrective matrix exactly on a jittered
/// cube, where eq. (4) alone misses.
#[test]
fn gradient_of_a_linear_field_is_exact_in_3d() {
    let (m, l0) = (11, 0.01);
    let a = [3.0e4, -1.0e4, 2.0e4];
    let centre = (m / 2) * m * m + (m / 2) * m + m / 2;
    for (jitter_amount, corrected) in [(0.0, false), (0.2, true), (0.2, false)] {
        let p = cube_params(m, l0);
        with_solver(p, jittered_cube(m, l0, jitter_amount), |s| {
            let k = *s.large_kernel();
            let v = s.view();
            let pressure: Vec<f64> = (0..s.len())
                .map(|i| a[0] * v.x[i] + a[1] * v.y[i] + a[2] * v.z[i])
                .collect();
            let view = View { p: &pressure, ..v };
            let model = GradientModel {
                corrected,
                ..GradientModel::of(GradientVariant::Plain)
            };
            let g = gradient::at(
                centre,
                &k,
                model,
                &Walls::default(),
                &view,
                s.neighbour_lists(),
            );
            let err = (0..3).map(|c| (g[c] - a[c]).powi(2)).sum::<f64>().sqrt() / 3.0e4;
            if jitter_amount == 0.0 || corrected {
                assert!(
                    err < 1e-9,
                    "jitter {jitter_amount}, corrected {corrected}: {g:?}"
                );
                let n = s.number_density()[centre];
                if jitter_amount == 0.0 {
                    let n0 = s.small_kernel().n0;
                    assert!((n - n0).abs() < 1e-12 * n0, "n = {n}, n0 = {n0}");
                }
            } else {
                assert!(err > 1e-3, "the jitter must matter: {err}");
            }
        });
    }
}

/// The SPS strain rate in 3D on the cubic lattice: exact for a linear velocity field,
/// `sqrt(2 S:S)` with `S` its symmetric gradient.
#[test]
fn sps_strain_rate_of_a_linear_velocity_is_exact_in_3d() {
    let (m, l0) = (11, 0.01);
    let centre = (m / 2) * m * m + (m / 2) * m + m / 2;
    // grad u, rows the velocity components: traceless, not symmetric.
    let g = [[10.0, 20.0, -5.0], [0.0, -4.0, 8.0], [6.0, 3.0, -6.0]];
    with_solver(cube_params(m, l0), jittered_cube(m, l0, 0.0), |s| {
        let v = s.view();
        let field = |a: usize| -> Vec<f64> {
            (0..s.len())
                .map(|i| g[a][0] * v.x[i] + g[a][1] * v.y[i] + g[a][2] * v.z[i])
                .collect()
        };
        let (u, w, vv) = (field(0), field(2), field(1));
        let view = View {
            u: &u,
            v: &vv,
            w: &w,
            ..v
        };
        let strain = mps_nostd::models::turbulence::strain_rate_at(
            centre,
            s.small_kernel(),
            mps_nostd::models::laplacian::WallCondition::NoSlip,
            &view,
            s.neighbour_lists(),
        );
        let ss: f64 = (0..9)
            .map(|k| (0.5 * (g[k / 3][k % 3] + g[k % 3][k / 3])).powi(2))
            .sum();
        let exact = (2.0 * ss).sqrt();
        assert!((strain - exact).abs() < 1e-9 * exact, "{strain} vs {exact}");
    });
}

/// A small 3D dam break: a column 0.04 x 0.08 x 0.04 m at `l0` = 0.01 m in a tank
/// 0.12 x 0.10 x 0.04 m, `dt` = 1 ms.
pub(super) fn small_dam_break() -> (Params, impl Fn(&mut Sink) -> Result<(), Error>) {
    let l0 = 0.01;
    let layers = TankLayers::filling(2, 3.1 * l0, l0);
    let out = (layers.total() as f64 + 1.0) * l0;
    let tank = [0.12, 0.10, 0.04];
    let p = params_3d(
        l0,
        1e-3,
        [-out; 3],
        [tank[0] + out, tank[1] + 0.1, tank[2] + out],
    );
    let build = move |sink: &mut Sink| {
        boxes::dam_break([0.04, 0.08, 0.04], tank, l0, layers, &mut |k, r| sink(k, r))
    };
    (p, build)
}

/// The same bits on 1, 2 and 3 threads, and a run continued from a checkpoint gives the
/// bits of the run that wrote it.
#[test]
fn a_3d_run_is_the_same_bits_on_any_threads_and_through_a_checkpoint() {
    let (p, build) = small_dam_break();
    let mut digests = Vec::new();
    for threads in [1, 2, 3] {
        let pool = Threads::new(threads).unwrap();
        let d = with_solver(p, &build, |s| {
            for _ in 0..20 {
                pool.install(|| s.step_on(&pool)).unwrap();
            }
            assert!(s.w().iter().any(|&w| w != 0.0), "the flow is 3D");
            s.digest()
        });
        digests.push(d);
    }
    assert!(digests.iter().all(|&d| d == digests[0]), "{digests:x?}");
    let (straight, resumed) = with_solver(p, &build, |s| {
        for _ in 0..10 {
            s.step().unwrap();
        }
        let mut words = Vec::new();
        s.save_state(&mut |w| words.push(w));
        for _ in 0..10 {
            s.step().unwrap();
        }
        let straight = s.digest();
        s.restore_state(&mut words.into_iter()).unwrap();
        for _ in 0..10 {
            s.step().unwrap();
        }
        (straight, s.digest())
    });
    assert_eq!(straight, resumed);
    assert_eq!(straight, digests[0]);
}

/// Mirror walls and extrapolated walls are 2D models: a 3D run refuses each by name,
/// and a solver refuses parameters of the other dimension. The deflation runs in 3D,
/// in arenas that hold its coarse space.
#[test]
fn two_dimensional_models_are_refused_in_3d() {
    let (p, _) = small_dam_break();
    let refused = |q: Params| {
        let cap = Capacity::for_particles(10, &q);
        let (mut fa, mut ua) = arenas(&cap);
        Solver::<3>::new(q, cap, &mut fa, &mut ua).err()
    };
    let deflated = Params {
        preconditioner: Preconditioner::Deflation,
        ..p
    };
    let cap = Capacity::for_particles(10, &p);
    assert!(!cap.coarse, "a Jacobi capacity holds no coarse space");
    let (mut fa, mut ua) = arenas(&cap);
    assert_eq!(
        Solver::<3>::new(deflated, cap, &mut fa, &mut ua).err(),
        Some(Error::Capacity {
            what: mps_nostd::Resource::CoarseSlots,
            need: 27,
            capacity: 0
        })
    );
    assert!(refused(deflated).is_none(), "the deflation runs in 3D");
    let extrapolated = Params {
        wall_pressure: mps_nostd::WallPressure::Extrapolated,
        ..p
    };
    assert_eq!(
        refused(extrapolated),
        Some(Error::NotIn3d {
            name: Param::WallPressure
        })
    );
    let flat = Params { depth: None, ..p };
    assert_eq!(
        refused(flat),
        Some(Error::Dimension {
            params: 2,
            solver: 3
        })
    );
    let cap = Capacity::for_particles(10, &p);
    let (mut fa, mut ua) = arenas(&cap);
    let as_2d = Solver::<2>::new(p, cap, &mut fa, &mut ua).err();
    assert_eq!(
        as_2d,
        Some(Error::Dimension {
            params: 3,
            solver: 2
        })
    );
    let text = Error::NotIn3d { name: Param::Plane }.to_string();
    assert!(text.contains("mirror walls"), "{text}");
}

/// A wall plate 4 rows thick (two wall, two dummy rows), its first row at x = 0, 10
/// spacings across (10 x 10 in 3D), and one fluid particle at `start` (in spacings)
/// moving at `velocity`, run `steps` steps at Courant number 0.2 for 3 m/s; the bundled
/// scheme (mixed source, gradient correction), no gravity, the wall contact `contact`
/// at `wall_distance` l0. Returns the particle's position (in spacings) and velocity.
fn lone_particle_at_a_wall<const D: usize>(
    (wall_distance, contact): (f64, WallContact),
    start: [f64; 3],
    velocity: [f64; 3],
    steps: usize,
) -> ([f64; 3], [f64; 3]) {
    let l0 = 0.01;
    let mut p = params_3d(l0, 0.2 * l0 / 3.0, [-0.05; 3], [0.06, 0.15, 0.15]);
    if D == 2 {
        p.depth = None;
    }
    p.gravity = [0.0, 0.0];
    p.source = mps_nostd::PpeSource::mixed(0.01);
    p.gradient_correction = true;
    let c = p.collision.as_mut().unwrap();
    (c.wall_distance_ratio, c.wall_contact) = (wall_distance, contact);
    let across = if D == 3 { 10 } else { 1 };
    let cap = Capacity::for_particles(1 + 40 * across, &p);
    let (mut fa, mut ua) = arenas(&cap);
    let mut s = Solver::<D>::new(p, cap, &mut fa, &mut ua).unwrap();
    s.add_at(Kind::Fluid, start.map(|c| c * l0), velocity)
        .unwrap();
    let rows = [Kind::Wall, Kind::Wall, Kind::Dummy, Kind::Dummy];
    for (row, kind) in rows.into_iter().enumerate() {
        for j in 0..10 {
            for k in 0..across {
                let r = [row as f64 * l0, j as f64 * l0, k as f64 * l0];
                s.add_at(kind, r, [0.0; 3]).unwrap();
            }
        }
    }
    s.prepare().unwrap();
    for _ in 0..steps {
        s.step().unwrap();
    }
    let at = [s.x()[0], s.y()[0], if D == 3 { s.z()[0] } else { 0.0 }];
    let vel = [s.u()[0], s.v()[0], if D == 3 { s.w()[0] } else { 0.0 }];
    (at.map(|c| c / l0), vel)
}

/// Where a lone fluid particle fired at 3 m/s along x at the face of a wall plate in
/// `D` dimensions, aiming at `at` (in spacings across the face), ends up after 80 steps
/// (16 spacings of travel if nothing stopped it): its x in spacings.
fn fired_at_a_wall<const D: usize>(wall: (f64, WallContact), at: [f64; 2]) -> f64 {
    let start = [-0.8, at[0], at[1]];
    lone_particle_at_a_wall::<D>(wall, start, [3.0, 0.0, 0.0], 80).0[0]
}

/// A face of a 3D wall lattice has gaps of radius `l0 / sqrt 2` (a 2D wall's are
/// `l0 / 2`). A free-surface particle (P = 0) fired at the centre of one goes through
/// the whole 3D wall at the fluid's collision distance 0.5 l0, and at the 3D wall
/// distance stays in front of the face from every aim over a quarter of the gap (by
/// symmetry, all of them), pair by pair and along the wall normal alike. A 2D wall
/// turns it back at 0.5 l0 from every aim.
#[test]
fn the_wall_collision_distance_closes_the_gaps_of_a_3d_wall() {
    let through = fired_at_a_wall::<3>((0.5, WallContact::Pairs), [4.5, 4.5]);
    assert!(
        through > 4.0,
        "through the wall at 0.5 l0: x = {through} l0"
    );
    let wall = mps_host::case::WALL_COLLISION_3D;
    for a in 0..6 {
        let across = 4.0 + 0.1 * a as f64;
        let x = fired_at_a_wall::<2>((0.5, WallContact::Pairs), [across, 0.0]);
        assert!(x < 0.0, "2D, in front at 0.5 l0 from {across}: x = {x} l0");
        for b in 0..=a {
            let at = [across, 4.0 + 0.1 * b as f64];
            for contact in [WallContact::Pairs, WallContact::Normal] {
                let x = fired_at_a_wall::<3>((wall, contact), at);
                assert!(
                    x < 0.0,
                    "in front of the face at {wall} l0 ({contact:?}) from {at:?}: x = {x} l0"
                );
            }
        }
    }
}

/// A particle sliding along a 3D wall within the contact distance, drifting towards
/// it: pair by pair the wall particles beside it push along oblique lines of centres
/// and take speed off it along the wall; along the wall normal the contact stops the
/// drift and leaves the sliding alone.
#[test]
fn the_normal_wall_contact_lets_fluid_slide_along_a_3d_wall() {
    let wall = mps_host::case::WALL_COLLISION_3D;
    let (start, velocity) = ([-0.8, 2.3, 4.6], [0.3, 1.0, 0.0]);
    let slide = |contact| lone_particle_at_a_wall::<3>((wall, contact), start, velocity, 30);
    let (pairs_at, pairs) = slide(WallContact::Pairs);
    let (normal_at, normal) = slide(WallContact::Normal);
    eprintln!(
        "pairs: at {pairs_at:?} moving {pairs:?}; normal: at {normal_at:?} moving {normal:?}"
    );
    for (at, contact) in [(pairs_at, "pairs"), (normal_at, "normal")] {
        assert!(
            at[0] < 0.0,
            "{contact}: in front of the face, x = {} l0",
            at[0]
        );
    }
    let along = |v: [f64; 3]| (v[1] * v[1] + v[2] * v[2]).sqrt();
    assert!(along(normal) > 0.99, "along the wall normal: {normal:?}");
    assert!(
        along(pairs) < along(normal) - 0.05,
        "pair by pair {pairs:?} against {normal:?}"
    );
}
