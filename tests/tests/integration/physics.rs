//! Physics tests of the MPS core: exact results on lattices, grid search against brute
//! force, isolated clusters, capacities, the Courant check, hydrostatics. The PPE and
//! its solvers are in `ppe.rs`, the free surface in `surface.rs`.

use mps_nostd::boundary::mirror::Walls;
use mps_nostd::geometry::{self, TankLayers};
use mps_nostd::models::gradient::GradientModel;
use mps_nostd::models::kernel::{weight, KernelConstants};
use mps_nostd::models::laplacian::WallCondition;
use mps_nostd::models::{gradient, turbulence};
use mps_nostd::neighbours::NeighbourLists;
use mps_nostd::particles::View;
use mps_nostd::{Capacity, Error, GradientVariant, Kind, Params, Resource, Solver};

/// Arenas for `capacity`.
pub(crate) fn arenas(c: &Capacity) -> (Vec<f64>, Vec<u32>) {
    (vec![0.0; c.f64_words()], vec![0; c.u32_words()])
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
    let mut ua = vec![0; cap.u32_words()];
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
