//! The pressure phases: number density `n*` (eq. 5), the free surface (eq. 17), the
//! pressure Poisson equation (eq. 12) assembled, deflated and solved by CG.

use super::step::StepContext;
use super::{points, view, Solver, StepStats};
use crate::boundary::mirror::update_masks;
use crate::error::Error;
use crate::index::START_WORDS;
use crate::linalg::cg::{self, Preconditioner, Work};
use crate::linalg::deflation::{self, CoarseSpace};
use crate::linalg::Upper;
use crate::memory::PpeBuffers;
use crate::models::number_density;
use crate::parallel::{each_particle, each_particle2, Executor};
use crate::particles::flags::{SURFACE, UNKNOWN};
use crate::particles::FLUID;
use crate::pressure::assembly::{self, Assembled, DensitySource, Neumann};
use crate::pressure::laplacian::PpeLaplacian;
use crate::pressure::source::{self, PpeSource, StartOfStep};
use crate::pressure::walls;
use crate::pressure::{pinning, surface};
use crate::real::Real;

impl PpeBuffers<'_> {
    /// The assembled matrix of the first `m` unknowns.
    fn matrix(&self, m: usize) -> Upper<'_> {
        Upper {
            diag: &self.diag[..m],
            start: &self.start[..(m + 1) * START_WORDS],
            col: self.col,
            val: self.val,
        }
    }
}

impl<const D: usize> Solver<'_, D> {
    /// The PPE matrix of the last step (eq. 12 as CG solved it) over its `m =
    /// StepStats::unknowns + StepStats::pinned` unknowns, for benchmarks of the product;
    /// `None` when `m` exceeds the capacity.
    pub fn last_matrix(&self, m: usize) -> Option<Upper<'_>> {
        let starts = (m + 1) * START_WORDS;
        (starts <= self.ppe.start.len() && m <= self.ppe.diag.len()).then(|| self.ppe.matrix(m))
    }

    /// With extrapolated wall pressure, the pressure of every wall and dummy particle
    /// from its fluid neighbours' ([`walls::extrapolate`], with the velocities `u*`
    /// before the correction): what the probes and wall loads read. Nothing otherwise.
    pub(super) fn extrapolate_wall_pressure(&mut self, ctx: &StepContext) {
        let prm = self.params;
        if !prm.wall_pressure.from_fluid() {
            return;
        }
        let (n, f) = (self.state.n, &mut self.state.f);
        let view: crate::particles::View<D> = crate::particles::View {
            x: &f.x[..n],
            y: &f.y[..n],
            z: &f.z[..n.min(f.z.len())],
            u: &f.u[..n],
            v: &f.v[..n],
            w: &f.w[..n.min(f.w.len())],
            p: &[],
            kind: &f.kind[..n],
            flags: &f.flags[..n],
        };
        let [num, den] = self.vec.extrapolation_sums();
        walls::extrapolate(
            self.large.re,
            ctx.rho_dt,
            ctx.rho_g,
            &view,
            &self.state.lists,
            f.p,
            (num, den),
        );
    }

    /// `n*` of every particle, eq. (5), with the ghosts of the mirror walls it sees.
    pub(super) fn update_number_density(&mut self, exec: &dyn Executor) {
        let n = self.state.n;
        let f = &mut self.state.f;
        update_masks::<D>(&self.walls, [f.x, f.y, f.z], &f.kind[..n], f.flags);
        let view = view!(self.state.f, n);
        let (re, walls, lists) = (self.small.re, &self.walls, &self.state.lists);
        each_particle(exec, &mut self.state.f.nd[..n], |i, nd| {
            *nd = number_density::of_particle(i, re, walls, &view, lists);
        });
    }

    /// The number density `n^k` and its rate `(Dn/Dt)^k` at the PPE's radius at the start
    /// of the step, kept in the `q` and `inv_diag` vectors until the assembly reads them
    /// (the error-compensating source; nothing for the other sources).
    pub(super) fn start_of_step(&mut self, exec: &dyn Executor) {
        if !self.params.source.needs_start_of_step() {
            return;
        }
        let n = self.state.n;
        let f = &mut self.state.f;
        update_masks::<D>(&self.walls, [f.x, f.y, f.z], &f.kind[..n], f.flags);
        let view = view!(self.state.f, n);
        let (re, walls, lists) = (self.large.re, &self.walls, &self.state.lists);
        let [q, rate] = self.vec.start_of_step().map(|c| &mut c[..n]);
        each_particle2(exec, q, rate, |i, q, rate| {
            *q = number_density::with_ghosts(i, re, walls, &view, lists);
            *rate = number_density::rate_of_particle(i, re, walls, &view, lists);
        });
    }

    /// The free surface of eq. (17), with the count test and the spray test when the case
    /// asks for them; returns the number of surface particles.
    pub(super) fn free_surface(&mut self) -> usize {
        let (n, f) = (self.state.n, &mut self.state.f);
        let (prm, n0) = (&self.params, self.small.n0);
        let walls = prm.wall_pressure.walls_are_unknowns();
        let mut surface = surface::detect(prm.beta, n0, walls, &f.kind[..n], f.nd, f.flags);
        if let Some(ratio) = self.params.surface_count_ratio {
            let min_count = crate::real::ceil(ratio * self.small.count0 as Real) as u32;
            let pts = points!(f, n);
            surface -= surface::keep_crowded_interior(
                min_count,
                self.small.re,
                &pts,
                &self.state.lists,
                f.flags,
            );
        }
        if let Some(h) = self.params.surface_scan {
            let view = view!(f, n);
            let (re, walls, lists) = (self.small.re, &self.walls, &self.state.lists);
            let kept = &mut *self.ppe.queue;
            surface -= surface::keep_covered_interior(h * prm.l0, re, walls, &view, lists, kept);
            for (flag, &k) in f.flags[..n].iter_mut().zip(&kept[..n]) {
                if k != 0 {
                    *flag &= !SURFACE;
                }
            }
        }
        if let Some(min_fluid) = self.params.spray_count {
            let pts = points!(f, n);
            let re = self.small.re;
            surface += surface::flag_spray(min_fluid, re, &pts, &self.state.lists, f.flags);
        }
        surface
    }

    /// Assembles eq. (12) for the unknowns: the matrix of the Laplacian (eq. 9, PPE
    /// radius), the source, the mirror ghosts; pins groups without a free surface; sets
    /// `P = 0` off the unknowns and warm-starts the solution with the last pressures.
    /// Returns the number of unknowns `m` (pinned ones included).
    pub(super) fn assemble_pressure_equation(
        &mut self,
        ctx: &StepContext,
        stats: &mut StepStats,
        exec: &dyn Executor,
    ) -> Result<usize, Error> {
        let (n, prm, dt) = (self.state.n, self.params, ctx.dt);
        let walls = prm.wall_pressure.walls_are_unknowns();
        let (kind, flags) = (&self.state.f.kind[..n], &mut *self.state.f.flags);
        let m = surface::collect_unknowns(walls, kind, flags, self.ppe.unknowns);
        let (f, ppe) = (&self.state.f, &mut self.ppe);
        let unknowns = &ppe.unknowns[..m];
        let src = DensitySource {
            factor: prm.density_weight(dt) * prm.density / (dt * dt),
            n0: self.small.n0,
            nd: f.nd,
            interior_only: prm.density_interior.then_some(self.small.re),
        };
        let (rhs, [real, ghosts], [n_start, rate_start]) = self.vec.assembly();
        let mut sys = Assembled {
            diag: &mut *ppe.diag,
            start: &mut *ppe.start,
            col: &mut *ppe.col,
            val: &mut *ppe.val,
            b: rhs,
        };
        let pts = points!(f, n);
        let neumann = (!walls).then_some(Neumann {
            rho_dt: ctx.rho_dt,
            rho_g: ctx.rho_g,
            u: &f.u[..n],
            v: &f.v[..n],
        });
        let touched = &mut ppe.queue[..m];
        let (large, lists) = (&self.large, &self.state.lists);
        let lap = PpeLaplacian::new(large, prm.higher_order_laplacian);
        let mut assembled = Ok(0);
        let mut assemble = || {
            assembled = assembly::assemble_upper(
                &lap, &src, neumann, &pts, touched, lists, unknowns, ppe.label, &mut sys,
            );
        };
        let view = view!(self.state.f, n);
        let (rho, walls) = (prm.density, &self.walls);
        if let PpeSource::Mixed { .. } = prm.source {
            // The pair loop runs on one thread; the velocity part, apart from `b`,
            // beside it on the others.
            let (real, ghosts) = (&mut real[..m], &mut ghosts[..m]);
            let div = source::Divergence {
                rho_dt: ctx.rho_dt,
                large,
                walls,
                view: &view,
                lists,
                wall_normal: prm.wall_divergence_normal,
                push_only: prm.wall_divergence_push_only,
            };
            let mut velocity = || div.terms(unknowns, (&mut *real, &mut *ghosts), exec);
            exec.join(&mut assemble, &mut velocity);
            assembled?;
            source::subtract_divergence(sys.b, real, ghosts);
        } else {
            assemble();
            assembled?;
            let start = prm.source.needs_start_of_step().then_some(StartOfStep {
                n: n_start,
                rate: rate_start,
            });
            let b = &mut *sys.b;
            let terms = (b, exec);
            prm.source
                .add_velocity_part(rho, dt, large, walls, &view, lists, unknowns, start, terms);
        }
        assembly::add_mirror_ghosts(&lap, walls, &view, lists, unknowns, ppe.label, &mut sys)?;
        let f = &mut self.state.f;
        assembly::mark_touches(unknowns, &ppe.queue[..m], f.flags);
        stats.pinned = pinning::pin_isolated_groups(
            unknowns, f.flags, f.nd, lists, &mut sys, ppe.label, ppe.queue,
        );
        stats.surface += stats.pinned;
        stats.unknowns = m - stats.pinned;
        for i in 0..n {
            if f.flags[i] & UNKNOWN == 0 {
                f.p[i] = 0.0;
            }
        }
        for (k, &i) in unknowns.iter().enumerate() {
            self.vec.xs[k] = f.p[i as usize];
        }
        Ok(m)
    }

    /// Factorises the deflation's coarse space for the `m` unknowns (with the deflation
    /// preconditioner); a failure leaves Jacobi for this step and is reported in
    /// `stats.coarse_fallback`.
    pub(super) fn factor_coarse_space(&mut self, m: usize, stats: &mut StepStats) {
        self.coarse_shape = None;
        if self.params.preconditioner != Preconditioner::Deflation {
            return;
        }
        let (cell_of, unknowns) = (&*self.state.cell_of, &*self.ppe.unknowns);
        let cell = |k: usize| cell_of[unknowns[k] as usize] as usize;
        match deflation::setup::<D>(&self.grid, cell, &self.ppe.matrix(m), &mut self.coarse) {
            Ok(shape) => {
                stats.coarse = shape.mc;
                self.coarse_shape = Some(shape);
            }
            Err(why) => stats.coarse_fallback = Some(why),
        }
    }

    /// Solves eq. (12) by CG from the warm start and writes the pressures (exactly 0 for
    /// pinned unknowns); negative pressures are clamped to 0 when the case asks for it.
    pub(super) fn solve_pressure(&mut self, m: usize, stats: &mut StepStats) -> Result<(), Error> {
        let prm = self.params;
        let matrix = self.ppe.matrix(m);
        let mut coarse = self
            .coarse_shape
            .map(|s| CoarseSpace::<D>::open(s, &mut self.coarse));
        let v = &mut self.vec;
        let mut work = Work {
            r: &mut *v.r,
            z: &mut *v.z,
            d: &mut *v.d,
            q: &mut *v.q,
            inv_diag: &mut *v.inv_diag,
        };
        let report = cg::solve(
            &matrix,
            v.b,
            v.xs,
            &mut work,
            coarse.as_mut(),
            prm.cg_tolerance,
            prm.cg_max_iterations,
        );
        let f = &mut self.state.f;
        for (k, &i) in self.ppe.unknowns[..m].iter().enumerate() {
            let i = i as usize;
            // Pinned unknowns solved P = 0 to the tolerance: make it exact.
            f.p[i] = if f.flags[i] & UNKNOWN != 0 {
                v.xs[k]
            } else {
                0.0
            };
        }
        stats.cg_iterations = report.iterations;
        stats.cg_residual = report.true_residual;
        if !report.converged {
            return Err(Error::CgNotConverged {
                step: self.state.steps,
                particle: self.largest_residual(m),
                iterations: report.iterations,
                residual: report.residual,
                tolerance: prm.cg_tolerance,
            });
        }
        if prm.clamp_negative_pressure {
            let layer = -prm.density * crate::real::hypot(prm.gravity[0], prm.gravity[1]) * prm.l0;
            let f = &mut self.state.f;
            for &i in &self.ppe.unknowns[..m] {
                let i = i as usize;
                if f.p[i] < 0.0 {
                    stats.suction += usize::from(f.kind[i] == FLUID && f.p[i] < layer);
                    f.p[i] = 0.0;
                }
            }
        }
        Ok(())
    }
}
