//! The higher-order models of Khayyer & Gotoh and the extrapolated wall pressure, each on
//! the fields it is exact for: the higher-order source's rate `Dn/Dt` (the exact time
//! derivative of eq. 5, zero for rigid motion, the divergence times a lattice factor for
//! a linear field), the error-compensating terms (zero at rest), the corrected gradient
//! (exact for linear fields on a disordered arrangement) and the wall extrapolation
//! (exact for hydrostatics, never a pull).

use mps_nostd::boundary::mirror::Walls;
use mps_nostd::geometry;
use mps_nostd::models::divergence;
use mps_nostd::models::gradient::{self, GradientModel};
use mps_nostd::models::number_density;
use mps_nostd::particles::{Points, View};
use mps_nostd::pressure::source::StartOfStep;
use mps_nostd::pressure::walls;
use mps_nostd::{Capacity, GradientVariant, Kind, Params, PpeSource, Solver};

/// A deterministic offset in `[-1, 1)` for particle `k` and component `c`.
fn wobble(k: usize, c: u64) -> f64 {
    let mut z =
        (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ c.wrapping_mul(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 31)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 29;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// An `m x m` block of fluid particles on the lattice of spacing `l0`, each moved by up
/// to `amplitude * l0` in x and y, prepared, without gravity.
fn with_disordered_block<R>(m: usize, l0: f64, amplitude: f64, f: impl FnOnce(&Solver) -> R) -> R {
    let side = m as f64 * l0;
    let mut p = Params::water(l0, 1e-4, [-side, -side], [2.0 * side, 2.0 * side]);
    p.gravity = [0.0, 0.0];
    let cap = Capacity::for_particles(m * m, &p);
    let (mut fa, mut ua) = (vec![0.0; cap.f64_words()], vec![0; cap.index_words()]);
    let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
    let mut k = 0;
    geometry::fluid_block(0.0, 0.0, side, side, l0, &mut |kind, x, y| {
        k += 1;
        let (dx, dy) = (wobble(k, 1), wobble(k, 2));
        s.add(kind, x + amplitude * l0 * dx, y + amplitude * l0 * dy)
    })
    .unwrap();
    s.prepare().unwrap();
    f(&s)
}

const M: usize = 21;
const L0: f64 = 0.01;

fn centre() -> usize {
    (M / 2) * M + M / 2
}

/// A smooth velocity field with divergence, shear and rotation.
fn swirl(x: f64, y: f64) -> (f64, f64) {
    (
        0.3 + 2.0 * x - 1.5 * y + 4.0 * x * y,
        -0.2 + 0.7 * x + 1.1 * y - 3.0 * x * x,
    )
}

#[test]
fn hs_rate_is_the_time_derivative_of_the_number_density() {
    with_disordered_block(M, L0, 0.2, |s| {
        let n = s.len();
        let (u, v): (Vec<f64>, Vec<f64>) = (0..n).map(|i| swirl(s.x()[i], s.y()[i])).unzip();
        let view = View {
            u: &u,
            v: &v,
            ..s.view()
        };
        let re = s.large_kernel().re;
        let eps = 1e-7;
        let moved = |sign: f64| -> (Vec<f64>, Vec<f64>) {
            (
                (0..n).map(|i| s.x()[i] + sign * eps * u[i]).collect(),
                (0..n).map(|i| s.y()[i] + sign * eps * v[i]).collect(),
            )
        };
        let ((xp, yp), (xm, ym)) = (moved(1.0), moved(-1.0));
        let kind = s.view().kind;
        for i in [centre(), centre() + 3, centre() - 2 * M + 1] {
            let rate = number_density::rate_at(i, re, &view, s.neighbour_lists());
            let plus = number_density::at(
                i,
                re,
                &Points::<2> {
                    x: &xp,
                    y: &yp,
                    z: &[],
                    kind,
                },
                s.neighbour_lists(),
            );
            let minus = number_density::at(
                i,
                re,
                &Points::<2> {
                    x: &xm,
                    y: &ym,
                    z: &[],
                    kind,
                },
                s.neighbour_lists(),
            );
            let fd = (plus - minus) / (2.0 * eps);
            assert!(rate.abs() > 1.0, "the field compresses: rate {rate}");
            assert!(
                (rate - fd).abs() < 1e-6 * rate.abs(),
                "particle {i}: Dn/Dt {rate} vs finite difference {fd}"
            );
        }
    });
}

#[test]
fn hs_rate_vanishes_for_rigid_motion_on_any_arrangement() {
    with_disordered_block(M, L0, 0.25, |s| {
        let (omega, tx, ty) = (3.0, 0.8, -0.4);
        let n = s.len();
        let u: Vec<f64> = (0..n).map(|i| tx - omega * s.y()[i]).collect();
        let v: Vec<f64> = (0..n).map(|i| ty + omega * s.x()[i]).collect();
        let view = View {
            u: &u,
            v: &v,
            ..s.view()
        };
        let scale = s.large_kernel().n0 * omega;
        for i in [centre(), 0, M - 1, centre() + 5] {
            let rate = number_density::rate_at(i, s.large_kernel().re, &view, s.neighbour_lists());
            assert!(
                rate.abs() < 1e-12 * scale,
                "particle {i}: Dn/Dt = {rate} for a rigid motion"
            );
        }
    });
}

/// On the lattice a linear field `u = A x` gives `Dn/Dt = -re tr(A) S / 2` with
/// `S = sum_j 1/r_ij` over the neighbours within `re`: `-(1/n0) Dn/Dt` is the divergence
/// times `re S / (2 n0)`, 1.4175 at 2.1 l0. At 4.0 l0 the four lattice points at exactly
/// `re` sit on the cut-off, where `w = 0` but `w' = -1/re` does not vanish: 1.1178
/// without them, 1.1740 with them (rounding decides; here they are in).
#[test]
fn hs_rate_of_a_linear_field_on_the_lattice_is_the_divergence_times_the_lattice_factor() {
    with_disordered_block(M, L0, 0.0, |s| {
        let (a, b, c, d) = (1.3, -0.6, 0.9, -0.4); // tr A = 0.9
        let n = s.len();
        let u: Vec<f64> = (0..n).map(|i| a * s.x()[i] + b * s.y()[i]).collect();
        let v: Vec<f64> = (0..n).map(|i| c * s.x()[i] + d * s.y()[i]).collect();
        let view = View {
            u: &u,
            v: &v,
            ..s.view()
        };
        let i = centre();
        for (k, bounds) in [
            (s.large_kernel(), (1.1178, 1.1740)),
            (s.small_kernel(), (1.4175, 1.4175)),
        ] {
            let inv_r: f64 = (0..n)
                .filter(|&j| j != i)
                .map(|j| (s.x()[j] - s.x()[i]).powi(2) + (s.y()[j] - s.y()[i]).powi(2))
                .filter(|&r2| r2 < k.re * k.re)
                .map(|r2| 1.0 / r2.sqrt())
                .sum();
            let factor = k.re * inv_r / (2.0 * k.n0);
            let inside = factor > bounds.0 - 1e-4 && factor < bounds.1 + 1e-4;
            assert!(
                inside,
                "re = {}: factor {factor}, expected in {bounds:?}",
                k.re
            );
            let rate = number_density::rate_at(i, k.re, &view, s.neighbour_lists());
            let ratio = -rate / k.n0 / (a + d);
            assert!(
                (ratio - factor).abs() < 1e-10,
                "re = {}: {ratio} vs {factor}",
                k.re
            );
        }
    });
}

/// The right-hand side of HS (with ECS when `ecs`) for every particle, from `n^k` and
/// `(Dn/Dt)^k` given per particle, velocities `u`, `v`.
fn hs_rhs(s: &Solver, ecs: bool, u: &[f64], v: &[f64], nk: &[f64], rate: &[f64]) -> Vec<f64> {
    let unknowns: Vec<u32> = (0..s.len() as u32).collect();
    let mut b = vec![0.0; s.len()];
    let view = View { u, v, ..s.view() };
    PpeSource::HigherOrder { ecs }.add_velocity_part(
        1000.0,
        1e-3,
        s.large_kernel(),
        &Walls::default(),
        &view,
        s.neighbour_lists(),
        &unknowns,
        Some(StartOfStep { n: nk, rate }),
        (&mut b, &mps_nostd::Sequential),
    );
    b
}

#[test]
fn ecs_is_zero_at_rest_and_pushes_apart_where_compressed() {
    with_disordered_block(M, L0, 0.0, |s| {
        let n = s.len();
        let zero = vec![0.0; n];
        let n0 = vec![s.large_kernel().n0; n];
        let b = hs_rhs(s, true, &zero, &zero, &n0, &zero);
        assert!(
            b.iter().all(|&x| x == 0.0),
            "ECS at rest on the lattice must be 0"
        );
        // Compressed by 1 % and still compressing: ECS adds to the source with the sign
        // of eq. (12)'s `(n - n0)/n0` term, which is positive here.
        let crowded: Vec<f64> = n0.iter().map(|&x| 1.01 * x).collect();
        let rate = vec![0.5 * s.large_kernel().n0; n];
        let hs = hs_rhs(s, false, &zero, &zero, &crowded, &rate);
        let with_ecs = hs_rhs(s, true, &zero, &zero, &crowded, &rate);
        let i = centre();
        assert_eq!(hs[i], 0.0, "HS reads the predicted velocity, zero here");
        assert!(with_ecs[i] > 0.0, "ECS {}", with_ecs[i]);
        // alpha rho/(n0 dt) rate + beta rho/dt^2 (n - n0)/n0 with alpha = 0.01, beta = 5e-4.
        let expected = 0.01 * 1000.0 / 1e-3 * 0.5 + 5e-4 * 1000.0 / 1e-6 * 0.01;
        assert!(
            (with_ecs[i] - expected).abs() < 1e-9 * expected,
            "{} vs {expected}",
            with_ecs[i]
        );
    });
}

/// The slopes `(a, b)` of [`linear_field`].
const LINEAR: (f64, f64) = (3.5, -1.25);

/// The field `a x + b y + 7` of [`LINEAR`] at every particle of `s`, and flags that make
/// every particle interior.
fn linear_field(s: &Solver<2>) -> (Vec<f64>, Vec<u32>) {
    let (a, b) = LINEAR;
    let phi = (0..s.len())
        .map(|i| a * s.x()[i] + b * s.y()[i] + 7.0)
        .collect();
    (phi, vec![0u32; s.len()])
}

#[test]
fn corrected_gradient_is_exact_for_a_linear_field_on_a_disordered_arrangement() {
    with_disordered_block(M, L0, 0.2, |s| {
        let (a, b) = LINEAR;
        let (phi, interior) = linear_field(s);
        let view = View {
            p: &phi,
            flags: &interior,
            ..s.view()
        };
        let plain = GradientModel::of(GradientVariant::Plain);
        let corrected = GradientModel {
            corrected: true,
            ..plain
        };
        for k in [s.small_kernel(), s.large_kernel()] {
            let g = |model| {
                gradient::at(
                    centre(),
                    k,
                    model,
                    &Walls::default(),
                    &view,
                    s.neighbour_lists(),
                )
            };
            let [gx, gy, _] = g(corrected);
            assert!(
                (gx - a).abs() < 1e-9 && (gy - b).abs() < 1e-9,
                "re = {}: corrected {gx}, {gy}",
                k.re
            );
            let [ux, uy, _] = g(plain);
            let error = ((ux - a).powi(2) + (uy - b).powi(2)).sqrt();
            assert!(
                error > 1e-3 * a.abs(),
                "re = {}: the plain model is exact too ({ux}, {uy})",
                k.re
            );
        }
    });
}

/// With `P_min` as the base (the Koshizuka-Oka variant) the correction is not exact for a
/// linear field: every pair term carries `P_i - P_min` besides `P_j - P_i`, and the
/// corrective matrix turns that part into an error along the arrangement's asymmetry.
/// On the block above, at 0.2 l0 of disorder and the PPE's radius (the bundled cases'
/// projection radius), the median error over the interior particles is measured here.
#[test]
fn corrected_gradient_with_p_min_errs_on_a_linear_field() {
    with_disordered_block(M, L0, 0.2, |s| {
        let (a, b) = LINEAR;
        let (phi, interior) = linear_field(s);
        let view = View {
            p: &phi,
            flags: &interior,
            ..s.view()
        };
        let k = s.large_kernel();
        let model = |variant| GradientModel {
            corrected: true,
            ..GradientModel::of(variant)
        };
        let inside = |i: usize| {
            let (x, y) = (s.x()[i] / L0, s.y()[i] / L0);
            let edge = 4.5;
            x > edge && y > edge && x < M as f64 - edge && y < M as f64 - edge
        };
        let error = |variant| -> Vec<f64> {
            let mut e: Vec<f64> = (0..s.len())
                .filter(|&i| inside(i))
                .map(|i| {
                    let [gx, gy, _] = gradient::at(
                        i,
                        k,
                        model(variant),
                        &Walls::default(),
                        &view,
                        s.neighbour_lists(),
                    );
                    ((gx - a).powi(2) + (gy - b).powi(2)).sqrt() / (a * a + b * b).sqrt()
                })
                .collect();
            e.sort_by(f64::total_cmp);
            e
        };
        let (plain, pmin) = (
            error(GradientVariant::Plain),
            error(GradientVariant::KoshizukaOka),
        );
        let median = |e: &[f64]| e[e.len() / 2];
        eprintln!(
            "{} interior particles: corrected gradient of a linear field, median error (P_j - P_i) {:.2e}, (P_j - P_min) {:.3}",
            pmin.len(),
            median(&plain),
            median(&pmin)
        );
        assert!(pmin.len() >= 100, "{} interior particles", pmin.len());
        assert!(
            plain[plain.len() - 1] < 1e-9,
            "(P_j - P_i) is exact: {plain:?}"
        );
        let m = median(&pmin);
        assert!(m > 0.3 && m < 0.7, "(P_j - P_min): median error {m}");
    });
}

/// The higher-order source of a linear velocity field `u = A x` on the lattice:
/// `rho/(n0 dt) (Dn/Dt)` with `Dn/Dt = -re tr(A) S / 2`, `S = sum_j 1/r_ij`: negative
/// where the field expands (it asks for suction), in proportion to `tr A`, and 0 for a
/// field without divergence. A wrong sign or factor fails.
#[test]
fn hs_source_of_a_linear_field_on_the_lattice() {
    with_disordered_block(M, L0, 0.0, |s| {
        let n = s.len();
        let (rho, dt) = (1000.0, 1e-3);
        let k = s.large_kernel();
        let i = centre();
        let inv_r: f64 = (0..n)
            .filter(|&j| j != i)
            .map(|j| (s.x()[j] - s.x()[i]).powi(2) + (s.y()[j] - s.y()[i]).powi(2))
            .filter(|&r2| r2 < k.re * k.re)
            .map(|r2| 1.0 / r2.sqrt())
            .sum();
        let zero = vec![0.0; n];
        let n0 = vec![k.n0; n];
        for (a, b, c, d) in [
            (1.3, -0.6, 0.9, -0.4),
            (0.5, 0.2, -0.3, 0.5),
            (0.7, 1.0, -2.0, -0.7),
        ] {
            let u: Vec<f64> = (0..n).map(|j| a * s.x()[j] + b * s.y()[j]).collect();
            let v: Vec<f64> = (0..n).map(|j| c * s.x()[j] + d * s.y()[j]).collect();
            let source = hs_rhs(s, false, &u, &v, &n0, &zero)[i];
            let expected = rho / (k.n0 * dt) * (-k.re * (a + d) * inv_r / 2.0);
            assert!(
                (source - expected).abs() <= 1e-9 * expected.abs().max(1.0),
                "tr A = {}: source {source} vs {expected}",
                a + d
            );
            if a + d > 0.0 {
                assert!(
                    source < 0.0,
                    "an expanding field asks for suction: {source}"
                );
            }
        }
    });
}

/// ECS is there to remove a density error that HS alone keeps: a block compressed by 3 %
/// in each direction and still converging (`u = -c (x - x_c)`), without gravity. HS asks
/// for `Dn/Dt = 0`: it stops the compression and leaves the error where it stands. ECS's
/// terms, weighted by the error and by the rate at the start of each step, push the block
/// apart while it moves: its inner number-density error falls faster. Measured after 200
/// steps of 1e-4 s.
#[test]
fn ecs_relaxes_a_compressed_block_that_hs_leaves_compressed() {
    const CONVERGE: f64 = 2.0;
    const STEPS: usize = 200;
    let error_after = |ecs: bool| -> (f64, f64) {
        let side = M as f64 * L0;
        let mut p = Params::water(L0, 1e-4, [-side, -side], [2.0 * side, 2.0 * side]);
        p.gravity = [0.0, 0.0];
        p.source = PpeSource::HigherOrder { ecs };
        p.collision = None;
        let cap = Capacity::for_particles(M * M, &p);
        let (mut fa, mut ua) = (vec![0.0; cap.f64_words()], vec![0; cap.index_words()]);
        let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
        let spacing = 0.97 * L0;
        let centre = 0.5 * M as f64 * spacing;
        geometry::fluid_block(
            0.0,
            0.0,
            M as f64 * spacing,
            M as f64 * spacing,
            spacing,
            &mut |k, x, y| {
                s.add_moving(k, x, y, -CONVERGE * (x - centre), -CONVERGE * (y - centre))
            },
        )
        .unwrap();
        s.prepare().unwrap();
        let inner_error = |s: &Solver| -> f64 {
            let (cx, cy) = (0.5 * M as f64 * spacing, 0.5 * M as f64 * spacing);
            let n0 = s.small_kernel().n0;
            let inner: Vec<f64> = (0..s.len())
                .filter(|&i| (s.x()[i] - cx).abs() < 3.0 * L0 && (s.y()[i] - cy).abs() < 3.0 * L0)
                .map(|i| (s.number_density()[i] - n0) / n0)
                .collect();
            inner.iter().sum::<f64>() / inner.len() as f64
        };
        s.step().unwrap();
        let first = inner_error(&s);
        for _ in 0..STEPS - 1 {
            s.step().unwrap();
        }
        (first, inner_error(&s))
    };
    let (hs0, hs) = error_after(false);
    let (ecs0, ecs) = error_after(true);
    eprintln!("inner (n* - n0)/n0 after 1 and {STEPS} steps: HS {hs0:.4} -> {hs:.4}, HS + ECS {ecs0:.4} -> {ecs:.4}");
    assert!(
        hs0 > 0.04 && ecs0 > 0.04,
        "the block starts compressed: {hs0}, {ecs0}"
    );
    assert!(
        hs > 0.4 * hs0,
        "HS alone keeps much of the error: {hs0} -> {hs}"
    );
    assert!(
        ecs > 0.0 && ecs < 0.7 * hs,
        "ECS removes more: {ecs} against HS's {hs}"
    );
}

#[test]
fn extrapolated_wall_pressure_is_hydrostatic_and_never_pulls() {
    let l0 = 0.01;
    let (w, h, dt, rho, g) = (0.2, 0.2, 1e-3, 1000.0, 9.81);
    let (depth, pts) = crate::noise::water_in_tank(l0, (w, h), h + 0.05);
    let p = Params::water(l0, dt, [-depth, -depth], [w + depth, h + 0.1]);
    crate::noise::with_points(p, &pts, |s| {
        let n = s.len();
        let fluid = |i: usize| s.kind(i) == Kind::Fluid;
        // The fluid at rest after the explicit step: u* = g dt, P = rho g (h - y).
        let v: Vec<f64> = (0..n)
            .map(|i| if fluid(i) { -g * dt } else { 0.0 })
            .collect();
        let u = vec![0.0; n];
        let mut pressure: Vec<f64> = (0..n)
            .map(|i| {
                if fluid(i) {
                    rho * g * (h - s.y()[i])
                } else {
                    -1.0
                }
            })
            .collect();
        let (mut num, mut den) = (vec![0.0; n], vec![0.0; n]);
        let view = View {
            u: &u,
            v: &v,
            p: &[],
            ..s.view()
        };
        let re = s.large_kernel().re;
        walls::extrapolate(
            re,
            rho / dt,
            [0.0, -rho * g],
            &view,
            s.neighbour_lists(),
            &mut pressure,
            (&mut num, &mut den),
        );
        let (mut floor, mut side) = (0, 0);
        for i in (0..n).filter(|&i| !fluid(i)) {
            let (x, y) = (s.x()[i], s.y()[i]);
            assert!(
                pressure[i] >= 0.0,
                "wall particle {i} at ({x}, {y}) pulls: {}",
                pressure[i]
            );
            if y > h {
                assert_eq!(pressure[i], 0.0, "above the water line ({x}, {y})");
            }
            let mid_floor = y < 0.0 && (x - w / 2.0).abs() < 2.0 * l0 && den[i] > 0.0;
            let mid_side = (x < 0.0 || x > w) && (y - h / 2.0).abs() < 2.0 * l0 && den[i] > 0.0;
            if mid_floor || mid_side {
                let exact = rho * g * (h - y);
                assert!(
                    (pressure[i] - exact).abs() < 1e-9 * exact,
                    "({x}, {y}): {} vs {exact}",
                    pressure[i]
                );
                floor += mid_floor as usize;
                side += mid_side as usize;
            }
        }
        assert!(
            floor >= 8 && side >= 8,
            "checked {floor} floor and {side} side particles"
        );
    })
}

/// Runs `f` on a prepared solver holding a disordered block of fluid (`M x M`, shifted
/// by up to 0.2 l0) over three rows of wall particles, without gravity: the set-up of
/// the fluid-solid divergence tests below.
fn on_a_block_over_a_wall(f: impl FnOnce(&Solver<2>)) {
    let side = M as f64 * L0;
    let mut p = Params::water(L0, 1e-4, [-side, -side], [2.0 * side, 2.0 * side]);
    p.gravity = [0.0, 0.0];
    let cap = Capacity::for_particles(M * M + 3 * (M + 6), &p);
    let (mut fa, mut ua) = (vec![0.0; cap.f64_words()], vec![0; cap.index_words()]);
    let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
    let mut k = 0;
    geometry::fluid_block(0.0, 0.0, side, side, L0, &mut |kind, x, y| {
        k += 1;
        s.add(
            kind,
            x + 0.2 * L0 * wobble(k, 1),
            y + 0.2 * L0 * wobble(k, 2),
        )
    })
    .unwrap();
    for row in 1..=3 {
        for c in 0..M + 6 {
            let x = (c as f64 - 3.0 + 0.5) * L0;
            s.add(Kind::Wall, x, -(row as f64 - 0.5) * L0).unwrap();
        }
    }
    s.prepare().unwrap();
    f(&s);
}

/// The divergence with fluid-solid pairs along the wall normal
/// ([`divergence::at_with`], `model.wall_divergence_normal`): a wall sliding along its
/// own face moves no volume. A disordered block of fluid in a smooth flow over three
/// rows of wall particles; for every fluid particle that sees the wall, the divergence
/// with the normal (0, 1) is the same whether the wall rests or slides along x at
/// 1.7 m/s, and the plain divergence is not, at half of them at least.
#[test]
fn the_wall_normal_divergence_ignores_a_wall_sliding_along_its_face() {
    on_a_block_over_a_wall(|s| {
        let n = s.len();
        let (u, v): (Vec<f64>, Vec<f64>) = (0..n)
            .map(|i| match s.kind(i) {
                Kind::Fluid => swirl(s.x()[i], s.y()[i]),
                _ => (0.0, 0.0),
            })
            .unzip();
        let sliding: Vec<f64> = (0..n)
            .map(|i| if s.kind(i) == Kind::Fluid { u[i] } else { 1.7 })
            .collect();
        let k = s.large_kernel();
        let lists = s.neighbour_lists();
        let normal = Some([0.0, 1.0, 0.0]);
        let (at_rest, slides) = (
            View {
                u: &u,
                v: &v,
                ..s.view()
            },
            View {
                u: &sliding,
                v: &v,
                ..s.view()
            },
        );
        let (mut near, mut seen) = (0, 0);
        for i in (0..n).filter(|&i| s.kind(i) == Kind::Fluid && s.y()[i] < k.re) {
            near += 1;
            let (a, b) = (
                divergence::at_with(i, k, (normal, false), &at_rest, lists),
                divergence::at_with(i, k, (normal, false), &slides, lists),
            );
            assert!(
                (a - b).abs() <= 1e-9 * a.abs().max(1.0),
                "particle {i}: {a} vs {b}"
            );
            let (a, b) = (
                divergence::at(i, k, &at_rest, lists),
                divergence::at(i, k, &slides, lists),
            );
            if (a - b).abs() > 1e-3 {
                seen += 1;
            }
        }
        assert!(near >= 2 * M, "{near} fluid particles near the wall");
        assert!(
            2 * seen >= near,
            "the plain divergence sees the slide at only {seen} of {near}"
        );
    });
}

/// A moving wall pushes and never pulls (`model.wall_divergence_push_only`,
/// [`divergence::at_with`]): the disordered block of the test above over three rows of
/// wall particles that move down, away from the water, at 1.5 m/s: with `push_only` the
/// divergence of every fluid particle that sees the wall is the one with the wall at
/// rest, and without it larger (the suction that opens holes under a rising gate) at
/// half of them at least; the wall moving up, into the water, enters as it is.
#[test]
fn a_wall_moving_away_from_the_water_asks_for_no_suction() {
    on_a_block_over_a_wall(|s| {
        let n = s.len();
        let fluid = |i: usize| s.kind(i) == Kind::Fluid;
        let (u, v): (Vec<f64>, Vec<f64>) = (0..n)
            .map(|i| {
                if fluid(i) {
                    swirl(s.x()[i], s.y()[i])
                } else {
                    (0.0, 0.0)
                }
            })
            .unzip();
        let wall_at = |speed: f64| -> Vec<f64> {
            (0..n)
                .map(|i| if fluid(i) { v[i] } else { speed })
                .collect()
        };
        let (down, up) = (wall_at(-1.5), wall_at(1.5));
        let k = s.large_kernel();
        let lists = s.neighbour_lists();
        let (rest, away, into) = (
            View {
                u: &u,
                v: &v,
                ..s.view()
            },
            View {
                u: &u,
                v: &down,
                ..s.view()
            },
            View {
                u: &u,
                v: &up,
                ..s.view()
            },
        );
        let (mut near, mut pulled) = (0, 0);
        for i in (0..n).filter(|&i| fluid(i) && s.y()[i] < k.re) {
            near += 1;
            let at_rest = divergence::at_with(i, k, (None, false), &rest, lists);
            let pushes = divergence::at_with(i, k, (None, true), &away, lists);
            assert_eq!(pushes.to_bits(), at_rest.to_bits(), "particle {i}");
            if divergence::at_with(i, k, (None, false), &away, lists) > at_rest + 1e-3 {
                pulled += 1;
            }
            let (a, b) = (
                divergence::at_with(i, k, (None, true), &into, lists),
                divergence::at_with(i, k, (None, false), &into, lists),
            );
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "particle {i}: a wall moving in pushes"
            );
            assert!(b <= at_rest, "particle {i}: the wall moving in compresses");
        }
        assert!(near >= 2 * M, "{near} fluid particles near the wall");
        assert!(
            2 * pulled >= near,
            "the wall moving away pulls at only {pulled} of {near}"
        );
    });
}
