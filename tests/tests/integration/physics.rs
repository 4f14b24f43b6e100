//! Physics tests of the MPS core in 2D and 3D: exact results on lattices (the cubic
//! lattice's constants by hand, the gradient and the SPS strain rate of linear fields),
//! grid search against brute force (the 27-cell search in 3D, kept wall rows), isolated
//! clusters, capacities, the Courant check, the 2D models refused in 3D, the wall
//! collision and contact on a 3D wall, hydrostatics (still water in a 3D box and over a
//! box obstacle), and a 3D run's bits on any number of threads and through a
//! checkpoint. The PPE and its solvers are in `ppe.rs`, the free surface in `surface.rs`.

use mps_host::run::threads::Threads;
use mps_nostd::boundary::mirror::Walls;
use mps_nostd::geometry::TankLayers;
use mps_nostd::geometry::{self};
use mps_nostd::models::gradient;
use mps_nostd::models::gradient::GradientModel;
use mps_nostd::models::kernel::weight;
use mps_nostd::models::kernel::KernelConstants;
use mps_nostd::models::laplacian::WallCondition;
use mps_nostd::models::turbulence;
use mps_nostd::neighbours::NeighbourLists;
use mps_nostd::particles::boxes;
use mps_nostd::particles::Vec3;
use mps_nostd::particles::View;
use mps_nostd::AfterMotion;
use mps_nostd::Capacity;
use mps_nostd::Error;
use mps_nostd::GradientVariant;
use mps_nostd::Kind;
use mps_nostd::Motion;
use mps_nostd::Param;
use mps_nostd::Params;
use mps_nostd::Preconditioner;
use mps_nostd::Resource;
use mps_nostd::Solver;
use mps_nostd::WallContact;

/// Arenas for `capacity`.
pub(crate) fn arenas(c: &Capacity) -> (Vec<f64>, Vec<u32>) {
    (vec![0.0; c.f64_words()], vec![0; c.index_words()])
}

pub(crate) fn lattice_params(l0: f64, side: f64) -> Params {
    let mut p = Params::water(l0, 1e-4, [-side, -side], [2.0 * side, 2.0 * side]);
    p.gravity = [0.0, 0.0];
    p
}

/// A square block of `m x m` fluid particles with spacing `l0`, prepared.
fn with_block<R>(m: usize, l0: f64, f: impl FnOnce(&mut Solver) -> R) -> R {
    with_spaced_block(m, l0, l0, f)
}

/// [`with_block`] with the particles `h` apart while the kernels keep `l0`.
pub(crate) fn with_spaced_block<R>(
    m: usize,
    l0: f64,
    h: f64,
    f: impl FnOnce(&mut Solver) -> R,
) -> R {
    let side = m as f64 * h;
    let p = lattice_params(l0, side);
    let cap = Capacity::for_particles(m * m, &p);
    let (mut fa, mut ua) = arenas(&cap);
    let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
    geometry::fluid_block(0.0, 0.0, side, side, h, &mut |k, x, y| s.add(k, x, y)).unwrap();
    s.prepare().unwrap();
    f(&mut s)
}

fn centre_index(m: usize) -> usize {
    (m / 2) * m + m / 2
}

#[test]
fn number_density_of_an_interior_particle_is_n0() {
    with_block(21, 0.01, |s| {
        let i = centre_index(21);
        let n0 = s.small_kernel().n0;
        let n = s.number_density()[i];
        assert!((n - n0).abs() < 1e-12 * n0, "n = {n}, n0 = {n0}");
        // Surface particles (corners) have clearly lower density.
        assert!(s.number_density()[0] < 0.5 * n0);
    });
}

#[test]
fn gradient_of_a_linear_field_is_exact_in_the_interior() {
    with_block(21, 0.01, |s| {
        let (a, b) = (3.5, -1.25);
        let phi: Vec<f64> = (0..s.len())
            .map(|i| a * s.x()[i] + b * s.y()[i] + 7.0)
            .collect();
        let view = View {
            p: &phi,
            ..s.view()
        };
        let i = centre_index(21);
        let g = gradient::at(
            i,
            s.small_kernel(),
            GradientModel::of(GradientVariant::Plain),
            &Walls::default(),
            &view,
            s.neighbour_lists(),
        );
        assert!(
            (g[0] - a).abs() < 1e-10 && (g[1] - b).abs() < 1e-10,
            "{g:?}"
        );
    });
}

/// On the lattice the velocity gradient of eq. (4) is exact for a linear velocity
/// field, so the SPS strain rate `sqrt(2 S:S)` is: `sqrt(4 a^2 + (b + c)^2)` for
/// `u = (a x + b y, c x - a y)`, `|gamma|` for a shear, 0 for a rigid rotation; the eddy
/// viscosity is `(C_s l0)^2` times it.
#[test]
fn sps_strain_rate_of_a_linear_velocity_is_exact_in_the_interior() {
    with_block(21, 0.01, |s| {
        let i = centre_index(21);
        for [a, b, c] in [[0.0, 40.0, 0.0], [12.0, -5.0, 9.0], [0.0, 30.0, -30.0]] {
            let u: Vec<f64> = (0..s.len()).map(|j| a * s.x()[j] + b * s.y()[j]).collect();
            let v: Vec<f64> = (0..s.len()).map(|j| c * s.x()[j] - a * s.y()[j]).collect();
            let view = View {
                u: &u,
                v: &v,
                ..s.view()
            };
            let k = s.small_kernel();
            let strain =
                turbulence::strain_rate_at(i, k, WallCondition::NoSlip, &view, s.neighbour_lists());
            let exact = (4.0 * a * a + (b + c) * (b + c)).sqrt();
            assert!(
                (strain - exact).abs() < 1e-9 * (1.0 + exact),
                "{a} {b} {c}: {strain} vs {exact}"
            );
            let nu_t = turbulence::eddy_viscosity(0.12, 0.01, strain);
            assert!(
                (nu_t - 1.44e-6 * exact).abs() < 1e-12 * (1.0 + exact),
                "{nu_t}"
            );
        }
    });
}

#[test]
fn laplacian_of_a_quadratic_field_is_exact_in_the_interior() {
    with_block(21, 0.01, |s| {
        // phi = x^2 + 2 y^2 + x y: Laplacian 6.
        let phi: Vec<f64> = (0..s.len())
            .map(|i| {
                let (x, y) = (s.x()[i], s.y()[i]);
                x * x + 2.0 * y * y + x * y
            })
            .collect();
        let i = centre_index(21);
        for k in [s.small_kernel(), s.large_kernel()] {
            let l = scalar_laplacian(i, k, s.x(), s.y(), &phi, s.neighbour_lists());
            assert!((l - 6.0).abs() < 1e-9, "re = {}: {l}", k.re);
        }
    });
}

/// The Laplacian model eq. (9) of a scalar field `phi` at particle `i` over all its
/// neighbours within `k.re`.
fn scalar_laplacian(
    i: usize,
    k: &KernelConstants,
    x: &[f64],
    y: &[f64],
    phi: &[f64],
    lists: &NeighbourLists,
) -> f64 {
    let mut s = 0.0;
    for &j in lists.within(i, k.re) {
        let j = j as usize;
        let dx = x[j] - x[i];
        let dy = y[j] - y[i];
        s += (phi[j] - phi[i]) * weight((dx * dx + dy * dy).sqrt(), k.re);
    }
    k.laplacian_coefficient() * s
}

/// A deterministic pseudo-random sequence in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn grid_neighbour_lists_equal_brute_force() {
    let l0 = 0.01;
    let side = 0.3;
    let p = lattice_params(l0, side);
    let n = 1500;
    let cap = Capacity::for_particles(n, &p);
    let cap = Capacity {
        neighbours: 4 * cap.neighbours,
        ..cap
    };
    let (mut fa, mut ua) = arenas(&cap);
    let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
    let mut rng = Lcg(42);
    for k in 0..n {
        let kind = if k % 7 == 0 { Kind::Wall } else { Kind::Fluid };
        s.add(kind, rng.next() * side, rng.next() * side).unwrap();
    }
    s.prepare().unwrap();
    let r = s.params().list_radius();
    let lists: &NeighbourLists = s.neighbour_lists();
    let mut total = 0;
    for i in 0..n {
        let mut brute: Vec<u32> = (0..n)
            .filter(|&j| {
                let dx = s.x()[j] - s.x()[i];
                let dy = s.y()[j] - s.y()[i];
                j != i && dx * dx + dy * dy < r * r
            })
            .map(|j| j as u32)
            .collect();
        // The near part (listed first) is exactly the neighbours within near_radius.
        let near = lists.near[i] as usize;
        for (k, &j) in lists.of(i).iter().enumerate() {
            let dx = s.x()[j as usize] - s.x()[i];
            let dy = s.y()[j as usize] - s.y()[i];
            let inside = dx * dx + dy * dy < lists.near_radius * lists.near_radius;
            assert_eq!(inside, k < near, "particle {i}, slot {k}");
        }
        let mut grid: Vec<u32> = lists.of(i).to_vec();
        brute.sort_unstable();
        grid.sort_unstable();
        assert_eq!(grid, brute, "particle {i}");
        total += grid.len();
    }
    assert!(total > 10 * n, "too few pairs to mean anything: {total}");
}

/// A small dry dam break: column `w x 2w` in a tank `4w` long.
fn dam_break_params(l0: f64, w: f64, dt: f64) -> (Params, TankLayers) {
    let layers = TankLayers::filling(2, 4.0 * l0, l0);
    let depth = (layers.total() as f64 + 1.0) * l0;
    let p = Params::water(l0, dt, [-depth, -depth], [4.0 * w + depth, 3.0 * w]);
    (p, layers)
}

fn count(
    build: impl Fn(&mut dyn FnMut(Kind, f64, f64) -> Result<(), Error>) -> Result<(), Error>,
) -> usize {
    let mut n = 0;
    build(&mut |_, _, _| {
        n += 1;
        Ok(())
    })
    .unwrap();
    n
}

#[test]
fn capacity_errors_name_what_overflowed() {
    let l0 = 0.01;
    let (p, layers) = dam_break_params(l0, 0.05, 1e-3);
    let build = |sink: &mut dyn FnMut(Kind, f64, f64) -> Result<(), Error>| {
        geometry::dam_break(0.05, 0.1, 0.2, 0.15, l0, layers, &mut |k, x, y| {
            sink(k, x, y)
        })
    };
    let n = count(build);
    // Too few particle slots.
    let cap = Capacity::for_particles(n - 1, &p);
    let (mut fa, mut ua) = arenas(&cap);
    let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
    let e = build(&mut |k, x, y| s.add(k, x, y)).unwrap_err();
    assert_eq!(
        e,
        Error::Capacity {
            what: Resource::Particles,
            need: n,
            capacity: n - 1
        }
    );
    // Too few neighbour slots.
    let cap = Capacity {
        neighbours: 10,
        ..Capacity::for_particles(n, &p)
    };
    let (mut fa, mut ua) = arenas(&cap);
    let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
    build(&mut |k, x, y| s.add(k, x, y)).unwrap();
    match s.prepare() {
        Err(Error::Capacity {
            what: Resource::NeighboursPerParticle,
            need,
            capacity: 10,
        }) => assert!(need > 10),
        other => panic!("{other:?}"),
    }
    // Arenas too small.
    let cap = Capacity::for_particles(n, &p);
    let mut fa = vec![0.0; cap.f64_words() - 1];
    let mut ua = vec![0; cap.index_words()];
    assert!(matches!(
        Solver::<2>::new(p, cap, &mut fa, &mut ua),
        Err(Error::Capacity {
            what: Resource::F64Words,
            ..
        })
    ));
    // Too few cells.
    let cap = Capacity {
        cells: 3,
        ..Capacity::for_particles(n, &p)
    };
    let (mut fa, mut ua) = arenas(&cap);
    assert!(matches!(
        Solver::<2>::new(p, cap, &mut fa, &mut ua),
        Err(Error::Capacity {
            what: Resource::Cells,
            ..
        })
    ));
}

#[test]
fn bad_parameters_are_errors_naming_the_parameter() {
    let mut p = Params::water(0.01, 1e-3, [0.0, 0.0], [1.0, 1.0]);
    p.beta = 1.5;
    let cap = Capacity::for_particles(10, &p);
    let (mut fa, mut ua) = arenas(&cap);
    match Solver::<2>::new(p, cap, &mut fa, &mut ua) {
        Err(Error::Parameter {
            name: mps_nostd::Param::Beta,
            ..
        }) => {}
        other => panic!("{:?}", other.err()),
    }
    // Tiny and huge numbers print in exponent form, ordinary ones plainly.
    let e = Error::Parameter {
        name: mps_nostd::Param::Dt,
        value: 1e-300,
        min: 0.0,
        max: 2.5e7,
    };
    assert_eq!(
        e.to_string(),
        "parameter `dt` = 1e-300 is outside the allowed range [0, 2.5e7]"
    );
    let plain = Error::Parameter {
        name: mps_nostd::Param::Beta,
        value: 1.5,
        min: 1e-6,
        max: 0.999999999,
    };
    assert!(
        plain
            .to_string()
            .contains("= 1.5 is outside the allowed range [1e-6, 0.999999999]"),
        "{plain}"
    );
}

#[test]
fn courant_limit_is_an_error_unless_adaptive() {
    let l0 = 0.01;
    let (mut p, layers) = dam_break_params(l0, 0.05, 1e-3);
    let mut fast = |adaptive: bool| {
        p.adaptive_dt = adaptive;
        let build = |sink: &mut dyn FnMut(Kind, f64, f64) -> Result<(), Error>| {
            geometry::dam_break(0.05, 0.1, 0.2, 0.15, l0, layers, &mut |k, x, y| {
                sink(k, x, y)
            })
        };
        let n = count(build);
        let cap = Capacity::for_particles(n, &p);
        let (mut fa, mut ua) = arenas(&cap);
        let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
        build(&mut |k, x, y| {
            if k == Kind::Fluid {
                s.add_moving(k, x, y, 5.0, 0.0) // Courant 0.5 at dt = 1e-3
            } else {
                s.add(k, x, y)
            }
        })
        .unwrap();
        s.prepare().unwrap();
        s.step()
    };
    match fast(false) {
        Err(Error::Courant { courant, limit, .. }) => {
            assert!((courant - 0.5).abs() < 1e-9 && limit == 0.2)
        }
        other => panic!("{other:?}"),
    }
    let st = fast(true).unwrap();
    assert!((st.dt - 0.2 * l0 / 5.0).abs() < 1e-15, "{st:?}");
}

#[test]
fn a_fluid_group_without_free_surface_is_pinned_not_singular() {
    // beta so small that no particle is a surface particle: the whole block would be
    // a pure-Neumann problem. Two separate blocks give two groups.
    let l0 = 0.01;
    let mut p = lattice_params(l0, 0.3);
    p.beta = 1e-6;
    p.gravity = [0.0, -9.81];
    let cap = Capacity::for_particles(2 * 100, &p);
    let (mut fa, mut ua) = arenas(&cap);
    let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
    geometry::fluid_block(0.0, 0.0, 0.1, 0.1, l0, &mut |k, x, y| s.add(k, x, y)).unwrap();
    geometry::fluid_block(0.2, 0.0, 0.1, 0.1, l0, &mut |k, x, y| s.add(k, x, y)).unwrap();
    s.prepare().unwrap();
    let st = s.step().unwrap();
    assert_eq!(st.pinned, 2, "{st:?}");
    assert_eq!(st.unknowns, 198);
    assert!(st.cg_residual <= p.cg_tolerance);
    assert!(s.pressure().iter().all(|p| p.is_finite()));
}

/// Still water in a tank: the time-averaged floor pressure must be rho g h within 5%,
/// and the water must stay where it is (no drift of the centre of mass, no growth of the
/// particle noise). Plain MPS (eq. 12) keeps its particles jittering at about
/// `eps l0 / dt` (eps the number-density error it corrects each step); the bound on the
/// rms speed below is what the paper's scheme meets, measured and stated in docs/validation.md.
#[test]
fn hydrostatic_tank_reaches_rho_g_h_and_stays_at_rest() {
    let (ratio, vrms) = hydrostatic_tank(mps_nostd::Preconditioner::Deflation, |_| ());
    assert!((ratio - 1.0).abs() < 0.05, "floor pressure ratio {ratio}");
    assert!(vrms < 0.15, "rms speed {vrms} sqrt(g h)");
}

/// The same with the Jacobi preconditioner alone.
#[test]
fn hydrostatic_tank_with_jacobi_cg() {
    let (ratio, vrms) = hydrostatic_tank(mps_nostd::Preconditioner::Jacobi, |_| ());
    assert!((ratio - 1.0).abs() < 0.05, "floor pressure ratio {ratio}");
    assert!(vrms < 0.15, "rms speed {vrms} sqrt(g h)");
}

/// The bundled cases' scheme, the mixed source with the gradient correction: the floor
/// pressure within 1 % of rho g h (measured 0.9998) and a jitter 5x below eq. (12)'s
/// (measured 0.022 against 0.106 sqrt(g h)), undamped.
#[test]
fn hydrostatic_tank_with_the_mixed_source_and_gradient_correction() {
    let (ratio, vrms) = hydrostatic_tank(mps_nostd::Preconditioner::Deflation, |p| {
        p.source = mps_nostd::PpeSource::mixed(0.01);
        p.gradient_correction = true;
    });
    assert!((ratio - 1.0).abs() < 0.01, "floor pressure ratio {ratio}");
    assert!(vrms < 0.04, "rms speed {vrms} sqrt(g h)");
}

/// Water 0.2 m deep at rest for 1 s with `scheme` applied to the parameters: returns the
/// bottom row's mean pressure over rho g h and the rms speed over sqrt(g h), both over
/// the second half second, after checking CG, the centre of mass and the census.
fn hydrostatic_tank(
    preconditioner: mps_nostd::Preconditioner,
    scheme: impl Fn(&mut Params),
) -> (f64, f64) {
    // Water 0.2 m deep in a tank 0.2 m wide, l0 = 0.01: 20 x 20 particles.
    let l0 = 0.01;
    let (w, h) = (0.2, 0.2);
    let layers = TankLayers::filling(2, 4.0 * l0, l0);
    let depth = (layers.total() as f64 + 1.0) * l0;
    let dt = 1e-3;
    let mut p = Params::water(l0, dt, [-depth, -depth], [w + depth, h + 0.1]);
    p.preconditioner = preconditioner;
    scheme(&mut p);
    let build = |sink: &mut dyn FnMut(Kind, f64, f64) -> Result<(), Error>| {
        geometry::fluid_block(0.0, 0.0, w, h, l0, &mut |k, x, y| sink(k, x, y))?;
        geometry::tank(w, h + 0.05, l0, layers, &mut |k, x, y| sink(k, x, y))
    };
    let n = count(build);
    let cap = Capacity::for_particles(n, &p);
    let (mut fa, mut ua) = arenas(&cap);
    let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
    build(&mut |k, x, y| s.add(k, x, y)).unwrap();
    s.prepare().unwrap();
    let fluid: Vec<usize> = (0..n).filter(|&i| s.kind(i) == Kind::Fluid).collect();
    let com = |s: &Solver| {
        let (mut cx, mut cy) = (0.0, 0.0);
        for &i in &fluid {
            cx += s.x()[i];
            cy += s.y()[i];
        }
        (cx / fluid.len() as f64, cy / fluid.len() as f64)
    };
    let (cx0, cy0) = com(&s);
    let bottom: Vec<usize> = fluid
        .iter()
        .copied()
        .filter(|&i| s.y()[i] < l0 && s.x()[i] > 3.0 * l0 && s.x()[i] < w - 3.0 * l0)
        .collect();
    let steps = 1000; // 1 s
    let (mut sum, mut exact, mut v2, mut samples) = (0.0, 0.0, 0.0, 0usize);
    for k in 0..steps {
        let st = s.step().unwrap();
        assert!(st.cg_residual <= 10.0 * p.cg_tolerance, "step {k}: {st:?}");
        if k >= steps / 2 {
            for &i in &bottom {
                sum += s.pressure()[i];
                exact += p.density * 9.81 * (h - s.y()[i]);
            }
            for &i in &fluid {
                v2 += s.u()[i].powi(2) + s.v()[i].powi(2);
            }
            samples += 1;
        }
    }
    let ratio = sum / exact;
    let vrms = (v2 / (samples * fluid.len()) as f64).sqrt();
    let (cx, cy) = com(&s);
    let drift = ((cx - cx0).powi(2) + (cy - cy0).powi(2)).sqrt();
    let scale = (9.81 * h).sqrt();
    eprintln!(
        "hydrostatic ({preconditioner:?}): floor pressure / rho g h = {ratio:.4}; rms speed {vrms:.4} m/s = {:.3} sqrt(g h); centre-of-mass drift {:.3} l0; retired {}",
        vrms / scale,
        drift / l0,
        s.retired()
    );
    assert!(drift < 0.25 * l0, "centre of mass moved {drift} m");
    assert_eq!(s.retired(), 0);
    (ratio, vrms / scale)
}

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
