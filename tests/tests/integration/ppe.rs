//! The pressure Poisson equation and its solvers: the solver's pairwise assembly against
//! a row-by-row reference, CG on a problem with a known solution, CG with and without
//! deflation against faer's sparse direct solve of a dam-break PPE, and the 3D
//! deflation on a 3D dam break's PPE.

use faer::prelude::*;
use faer::sparse::{SparseColMat, Triplet};
use mps_nostd::geometry::{self, TankLayers};
use mps_nostd::linalg::cg::{self, Work};
use mps_nostd::linalg::deflation::{self, CoarseBuffers, CoarseSpace};
use mps_nostd::linalg::Upper;
use mps_nostd::models::kernel::{weight, KernelConstants};
use mps_nostd::neighbours::{Grid, NeighbourLists};
use mps_nostd::particles::flags::UNKNOWN;
use mps_nostd::particles::{Points, DUMMY, RETIRED};
use mps_nostd::pressure::{assembly, surface};
use mps_nostd::{Capacity, Params, Preconditioner, Solver};

use super::physics::{small_dam_break, with_solver};
use super::surface::with_densities;

#[test]
fn cg_solves_a_1d_poisson_problem() {
    // -u'' = 1 on (0,1), u(0)=u(1)=0, n interior points: A = tridiag(-1, 2, -1)/h^2,
    // stored as its upper triangle.
    let n = 200usize;
    let h = 1.0 / (n as f64 + 1.0);
    let diag = vec![2.0 / (h * h); n];
    let start: Vec<u32> = (0..=n).map(|k| k.min(n - 1) as u32).collect();
    let col: Vec<u32> = (1..n as u32).collect();
    let val = vec![-1.0 / (h * h); n - 1];
    let a = Upper {
        diag: &diag,
        start: &start,
        col: &col,
        val: &val,
    };
    assert_eq!(a.stored(), n - 1);
    let b = vec![1.0; n];
    let mut x = vec![0.0; n];
    let mut v: Vec<Vec<f64>> = (0..5).map(|_| vec![0.0; n]).collect();
    let [r, z, d, q, inv] = &mut v[..] else {
        unreachable!()
    };
    let mut w = Work {
        r,
        z,
        d,
        q,
        inv_diag: inv,
    };
    let rep = cg::solve::<2>(&a, &b, &mut x, &mut w, None, 1e-12, 1000);
    assert!(rep.converged, "{rep:?}");
    // CG in exact arithmetic needs at most n/2 iterations on this symmetric problem.
    assert!(rep.iterations <= n / 2 + 5, "{rep:?}");
    for (i, xi) in x.iter().enumerate() {
        let t = (i as f64 + 1.0) * h;
        let exact = 0.5 * t * (1.0 - t); // the discrete solution is exact for quadratics
        assert!((xi - exact).abs() < 1e-9, "x[{i}] = {xi}, exact {exact}");
    }
}

/// The PPE of eq. (12) assembled the slow way, row by row in the slots of the
/// neighbour lists (`diag[i]`, `coef[i * width + slot]`, `b[i]` of particle `i`): the
/// reference the solver's pairwise upper-triangle assembly is checked against.
#[allow(clippy::too_many_arguments)]
fn assemble_rows(
    k: &KernelConstants,
    factor: f64,
    n0: f64,
    pts: &Points,
    flags: &[u32],
    nd: &[f64],
    lists: &NeighbourLists,
    unknowns: &[u32],
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = pts.x.len();
    let c = k.laplacian_coefficient();
    let width = lists.width;
    let (mut diag, mut coef, mut b) = (vec![0.0; n], vec![0.0; n * width], vec![0.0; n]);
    for &i in unknowns {
        let i = i as usize;
        for (s, &j) in lists.of(i).iter().enumerate() {
            let j = j as usize;
            if pts.kind[j] == DUMMY || pts.kind[j] == RETIRED {
                continue;
            }
            let (dx, dy) = (pts.x[j] - pts.x[i], pts.y[j] - pts.y[i]);
            let w = weight((dx * dx + dy * dy).sqrt(), k.re);
            diag[i] += c * w;
            if flags[j] & UNKNOWN != 0 {
                coef[i * width + s] = -c * w;
            }
        }
        b[i] = factor * (nd[i] - n0) / n0;
    }
    (diag, coef, b)
}

/// The PPE of a dam break's state after 20 steps (l0 = 0.01 m, a 0.1 x 0.2 m column),
/// assembled both ways.
struct DamBreakPpe {
    /// Unknowns in particle order.
    unknowns: Vec<u32>,
    /// The row reference: the full matrix as triplets in unknown numbering, and `b`.
    triplets: Vec<Triplet<usize, usize, f64>>,
    rows_b: Vec<f64>,
    /// The solver's assembly: diagonal, row starts, columns, values, source.
    diag: Vec<f64>,
    start: Vec<u32>,
    col: Vec<u32>,
    val: Vec<f64>,
    b: Vec<f64>,
    /// Stored upper entries.
    stored: usize,
    /// The grid cell of each unknown, and the grid.
    cells: Vec<usize>,
    grid: Grid,
}

impl DamBreakPpe {
    fn new() -> Self {
        let l0 = 0.01;
        let layers = TankLayers::filling(2, 4.0 * l0, l0);
        let depth = (layers.total() as f64 + 1.0) * l0;
        let p = Params::water(l0, 5e-4, [-depth, -depth], [0.4 + depth, 0.3]);
        let mut pts = Vec::new();
        geometry::dam_break(0.1, 0.2, 0.4, 0.3, l0, layers, &mut |k, x, y| {
            pts.push((k, x, y));
            Ok(())
        })
        .unwrap();
        let n = pts.len();
        let cap = Capacity::for_particles(n, &p);
        let (mut fa, mut ua) = (vec![0.0; cap.f64_words()], vec![0; cap.index_words()]);
        let mut s = Solver::<2>::new(p, cap, &mut fa, &mut ua).unwrap();
        for &(k, x, y) in &pts {
            s.add(k, x, y).unwrap();
        }
        s.prepare().unwrap();
        for _ in 0..20 {
            s.step().unwrap();
        }
        Self::of(&s)
    }

    fn of(s: &Solver) -> Self {
        let (p, n) = (s.params(), s.len());
        let (small, large) = (*s.small_kernel(), *s.large_kernel());
        with_densities(s, |pts, lists, nd| {
            let kind = pts.kind;
            let mut flags = vec![0u32; n];
            let mut unknowns = vec![0u32; n];
            surface::detect(p.beta, small.n0, true, kind, nd, &mut flags);
            let m = surface::collect_unknowns(true, kind, &mut flags, &mut unknowns);
            unknowns.truncate(m);
            let factor = p.density / (p.dt * p.dt);
            let (rdiag, coef, rows_b) =
                assemble_rows(&large, factor, small.n0, pts, &flags, nd, lists, &unknowns);
            let triplets = triplets(&unknowns, &rdiag, &coef, lists);
            let half = n * lists.width / 2 + 1;
            let (mut diag, mut start, mut b) = (vec![0.0; m], vec![0u32; m + 1], vec![0.0; m]);
            let (mut col, mut val, mut pos) = (vec![0u32; half], vec![0.0; half], vec![0u32; n]);
            let mut sys = assembly::Assembled {
                diag: &mut diag,
                start: &mut start,
                col: &mut col,
                val: &mut val,
                b: &mut b,
            };
            let src = assembly::DensitySource {
                factor,
                n0: small.n0,
                nd,
                interior_only: None,
            };
            let mut touched = vec![0u32; m];
            let stored = assembly::assemble_upper(
                &mps_nostd::pressure::laplacian::PpeLaplacian::new(&large, false),
                &src,
                None,
                pts,
                &mut touched,
                lists,
                &unknowns,
                &mut pos,
                &mut sys,
            )
            .unwrap();
            let grid = p.grid();
            let cells = unknowns
                .iter()
                .map(|&i| grid.cell_of(s.x()[i as usize], s.y()[i as usize]).unwrap())
                .collect();
            DamBreakPpe {
                unknowns,
                triplets,
                rows_b,
                diag,
                start,
                col,
                val,
                b,
                stored,
                cells,
                grid,
            }
        })
    }

    fn upper(&self) -> Upper<'_> {
        Upper {
            diag: &self.diag,
            start: &self.start,
            col: &self.col,
            val: &self.val,
        }
    }
}

/// The row reference as triplets in unknown numbering; checks on the way that every
/// coupling has its equal mirror entry.
fn triplets(
    unknowns: &[u32],
    diag: &[f64],
    coef: &[f64],
    lists: &NeighbourLists,
) -> Vec<Triplet<usize, usize, f64>> {
    let mut pos = vec![usize::MAX; diag.len()];
    for (k, &i) in unknowns.iter().enumerate() {
        pos[i as usize] = k;
    }
    let mut trip = Vec::new();
    let mut sym_err: f64 = 0.0;
    for (k, &i) in unknowns.iter().enumerate() {
        let i = i as usize;
        trip.push(Triplet::new(k, k, diag[i]));
        for (sl, &j) in lists.of(i).iter().enumerate() {
            let c = coef[i * lists.width + sl];
            if c != 0.0 {
                trip.push(Triplet::new(k, pos[j as usize], c));
                let back = lists
                    .of(j as usize)
                    .iter()
                    .position(|&t| t as usize == i)
                    .unwrap();
                let c2 = coef[j as usize * lists.width + back];
                sym_err = sym_err.max((c - c2).abs() / c.abs());
            }
        }
    }
    assert!(sym_err < 1e-12, "PPE matrix not symmetric: {sym_err}");
    trip
}

/// The solver's pairwise assembly into the upper triangle gives the reference's matrix
/// (to round-off: the diagonal sums in another order) and the same source.
#[test]
fn pairwise_assembly_equals_the_row_by_row_reference() {
    let ppe = DamBreakPpe::new();
    let m = ppe.unknowns.len();
    assert!(m > 250, "{m} unknowns");
    assert_eq!(2 * ppe.stored + m, ppe.triplets.len(), "stored entries");
    let full: std::collections::BTreeMap<(usize, usize), f64> = ppe
        .triplets
        .iter()
        .map(|t| ((t.row, t.col), t.val))
        .collect();
    for k in 0..m {
        let d = full[&(k, k)];
        assert!((ppe.diag[k] - d).abs() <= 1e-12 * d.abs(), "diag {k}");
        assert_eq!(ppe.b[k], ppe.rows_b[ppe.unknowns[k] as usize], "source {k}");
        for e in ppe.start[k] as usize..ppe.start[k + 1] as usize {
            let j = ppe.col[e] as usize;
            assert!(j > k);
            assert_eq!(ppe.val[e], full[&(k, j)], "entry ({k}, {j})");
        }
    }
}

/// CG with and without deflation against faer's sparse LU on the same system; the
/// deflated solve needs far fewer iterations.
#[test]
fn cg_agrees_with_a_sparse_direct_solve_on_a_dam_break_ppe() {
    let ppe = DamBreakPpe::new();
    let m = ppe.unknowns.len();
    let mat = SparseColMat::<usize, f64>::try_new_from_triplets(m, m, &ppe.triplets).unwrap();
    let rhs = Col::<f64>::from_fn(m, |k| ppe.rows_b[ppe.unknowns[k] as usize]);
    let direct = mat.sp_lu().unwrap().solve(&rhs);
    let mut iterations = [0usize; 2];
    for (run, deflate) in [false, true].into_iter().enumerate() {
        let (x, its) = solve_cg(&ppe, deflate);
        iterations[run] = its;
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..m {
            num += (x[k] - direct[k]).powi(2);
            den += direct[k] * direct[k];
        }
        let rel = (num / den).sqrt();
        // Relative error <= cond * residual; the PPE is well enough conditioned here.
        assert!(
            rel < 1e-6,
            "CG (deflation {deflate}) vs direct: relative difference {rel:e}"
        );
    }
    assert!(
        3 * iterations[1] < 2 * iterations[0],
        "iterations Jacobi {} deflation {}",
        iterations[0],
        iterations[1]
    );
}

/// Solves the system by CG to 1e-10, deflated or not: the solution and the iterations.
fn solve_cg(ppe: &DamBreakPpe, deflate: bool) -> (Vec<f64>, usize) {
    solve_on_cells::<2>(&ppe.upper(), &ppe.b, (&ppe.grid, &ppe.cells), deflate)
}

/// Solves `a x = b` by CG to 1e-10 from 0, deflated on the grid cells of the unknowns
/// (`cells`) or not: the solution and the iterations.
fn solve_on_cells<const D: usize>(
    a: &Upper,
    b: &[f64],
    (grid, cells): (&Grid, &[usize]),
    deflate: bool,
) -> (Vec<f64>, usize) {
    let m = a.len();
    let (mut active, mut g) = (vec![0u32; grid.cells()], vec![0.0; grid.cells() + 1]);
    let slots = deflation::slots(D);
    let (mut nb, mut az) = (vec![0u32; slots * m], vec![0.0; slots * m]);
    let band_words = if D == 3 {
        deflation::band_words_3d(grid.cells()).unwrap()
    } else {
        deflation::band_words(grid.cells())
    };
    let mut band = vec![0.0; band_words];
    let mut buffers = CoarseBuffers {
        active: &mut active,
        nb: &mut nb,
        az: &mut az,
        band: &mut band,
        g: &mut g,
    };
    let shape =
        deflate.then(|| deflation::setup::<D>(grid, |k| cells[k], a, &mut buffers).unwrap());
    let mut coarse = shape.map(|shape| CoarseSpace::<D>::open(shape, &mut buffers));
    let mut x = vec![0.0; m];
    let mut v: Vec<Vec<f64>> = (0..5).map(|_| vec![0.0; m]).collect();
    let [r, z, d, q, inv] = &mut v[..] else {
        unreachable!()
    };
    let mut w = Work {
        r,
        z,
        d,
        q,
        inv_diag: inv,
    };
    let rep = cg::solve(a, b, &mut x, &mut w, coarse.as_mut(), 1e-10, 5000);
    assert!(rep.converged, "deflation {deflate}: {rep:?}");
    (x, rep.iterations)
}

/// The 3D coarse space (the 27 cells around each unknown's own): on the PPE of a 3D dam
/// break 15 steps after release, CG reaches a known solution with and without the
/// deflation, the deflated solve in fewer iterations (17 against 28 on these 770
/// unknowns; the gap grows with the column, docs/performance.md).
#[test]
fn deflated_cg_solves_a_3d_dam_break_ppe() {
    let (mut p, build) = small_dam_break();
    p.preconditioner = Preconditioner::Deflation;
    with_solver(p, &build, |s| {
        let mut st = s.step().unwrap();
        for _ in 0..14 {
            st = s.step().unwrap();
        }
        assert_eq!((st.pinned, st.coarse_fallback), (0, None), "{st:?}");
        assert!(st.coarse > 10, "{} coarse cells", st.coarse);
        let (m, view, grid) = (st.unknowns, s.view(), s.params().grid());
        let unknowns: Vec<usize> = (0..s.len())
            .filter(|&i| view.flags[i] & UNKNOWN != 0)
            .collect();
        assert_eq!(unknowns.len(), m);
        assert!(m > 500, "{m} unknowns");
        let cells: Vec<usize> = unknowns
            .iter()
            .map(|&i| grid.cell_of_point(view.x[i], view.y[i], view.z[i]).unwrap())
            .collect();
        let a = s.last_matrix(m).unwrap();
        // A smooth pressure with a rough part on top, in Pa.
        let exact: Vec<f64> = unknowns
            .iter()
            .enumerate()
            .map(|(k, &i)| 1e4 * (0.1 - view.y[i]) + 50.0 * ((k * 7919 % 13) as f64))
            .collect();
        let mut b = vec![0.0; m];
        a.apply(&exact, &mut b);
        let mut iterations = [0usize; 2];
        for (run, deflate) in [false, true].into_iter().enumerate() {
            let (x, its) = solve_on_cells::<3>(&a, &b, (&grid, &cells), deflate);
            iterations[run] = its;
            let err = x
                .iter()
                .zip(&exact)
                .map(|(x, e)| (x - e).powi(2))
                .sum::<f64>();
            let norm = exact.iter().map(|e| e * e).sum::<f64>();
            let rel = (err / norm).sqrt();
            assert!(rel < 1e-7, "deflation {deflate}: relative error {rel:e}");
        }
        assert!(
            3 * iterations[1] < 2 * iterations[0],
            "iterations Jacobi {} deflation {}",
            iterations[0],
            iterations[1]
        );
    });
}
