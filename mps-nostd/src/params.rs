//! Every parameter of a run, with its checks. Each option type lives with the model it
//! chooses; this file only gathers them.

use crate::boundary::mirror::{Plane, MAX_PLANES};
use crate::boundary::motion::{Motion, MAX_MOTIONS};
use crate::error::{Error, Param};
use crate::linalg::cg::Preconditioner;
use crate::models::collision::{Collision, WallContact};
use crate::models::gradient::GradientVariant;
use crate::models::laplacian::WallCondition;
use crate::neighbours::Grid;
use crate::particles::geometry::TankLayers;
use crate::pressure::source::{DensityWeight, PpeSource};
use crate::pressure::walls::WallPressure;
use crate::real::Real;

/// Every parameter of a run. Lengths in metres, times in seconds, SI throughout.
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Initial particle spacing `l0`.
    pub l0: Real,
    /// Kernel radius for the gradient, viscosity and free-surface detection, in `l0`.
    pub re_small_ratio: Real,
    /// Kernel radius for the pressure Poisson equation, in `l0`.
    pub re_large_ratio: Real,
    /// Extra reach of the neighbour list beyond the larger radius, in `l0` (a Verlet
    /// skin: the list is rebuilt only when particles may have moved half of it).
    pub skin_ratio: Real,
    /// Density `rho` (kg/m^3).
    pub density: Real,
    /// Kinematic viscosity `nu` (m^2/s).
    pub viscosity: Real,
    /// Gravity (m/s^2), x and y.
    pub gravity: [Real; 2],
    /// Free-surface threshold `beta` of eq. (17).
    pub beta: Real,
    /// Auxiliary neighbour-count test of the free surface, or `None` for eq. (17)
    /// alone (the paper). With `Some(ratio)`, a particle that eq. (17) flags stays an
    /// interior particle when it has at least `ratio * N0` neighbours within `re_small`
    /// (`N0` = 12, the lattice count at 2.1 l0; see
    /// [`crate::pressure::surface::keep_crowded_interior`]). Meant for
    /// [`PpeSource::Mixed`]: with the eq. (12) source the particles it keeps get the full
    /// negative source of an expanded flow.
    pub surface_count_ratio: Option<Real>,
    /// Spray test of the free surface, or `None` (the paper): a fluid particle with fewer
    /// than this many fluid neighbours within `re_small` is on the surface whatever its
    /// `n*`, after the count test ([`crate::pressure::surface::flag_spray`]).
    pub spray_count: Option<u32>,
    /// The scan test of the free surface, or `None`: its radius `h` in `l0`
    /// ([`crate::pressure::surface::keep_covered_interior`]).
    pub surface_scan: Option<Real>,
    /// The gradient correction on free-surface particles too.
    pub gc_surface: bool,
    /// Dynamic stabilisation: the distance (in `l0`) below which pairs are pushed apart
    /// after the correction ([`crate::models::stabilization`]), or `None`.
    pub stabilization: Option<Real>,
    /// The density part of the source only away from the free surface.
    pub density_interior: bool,
    /// Fluid-solid pairs of the divergence along the wall normal.
    pub wall_divergence_normal: bool,
    /// A fluid-solid pair of the divergence whose solid moves away from the fluid enters
    /// with the solid at rest ([`crate::models::divergence::at_with`]).
    pub wall_divergence_push_only: bool,
    /// The PPE's Laplacian is the higher-order one of Khayyer & Gotoh (2010) instead of
    /// eq. (9) ([`crate::pressure::laplacian`]).
    pub higher_order_laplacian: bool,
    /// Time step.
    pub dt: Real,
    /// Largest Courant number `dt |u|max / l0` allowed at the start of a step.
    pub courant_max: Real,
    /// When set, a step whose Courant number would exceed `courant_max` runs with the
    /// time step that meets it exactly (`dt` is then the largest step); when clear, such
    /// a step is an [`Error::Courant`].
    pub adaptive_dt: bool,
    /// Relative residual `|b - Ax| / |b|` at which CG stops.
    pub cg_tolerance: Real,
    /// CG iteration cap; reaching it is an error.
    pub cg_max_iterations: usize,
    /// Preconditioner of CG.
    pub preconditioner: Preconditioner,
    /// Which PPE source term, with its own settings (eq. 12's relaxation, the mixed
    /// source's [`crate::DensityWeight`], HS's ECS).
    pub source: PpeSource,
    /// Negative pressures from the PPE are set to zero (textbook practice).
    pub clamp_negative_pressure: bool,
    /// Gradient model variant.
    pub gradient: GradientVariant,
    /// The gradient correction of Khayyer & Gotoh (2011) in the pressure correction
    /// ([`crate::models::gradient`]).
    pub gradient_correction: bool,
    /// Where wall and dummy particles get their pressure ([`crate::pressure::walls`]).
    pub wall_pressure: WallPressure,
    /// Damping of the fluid's velocity before `until` (s), with time constant
    /// `time_constant` (s): `u <- u exp(-dt / time_constant)` after every correction.
    /// A settling phase relaxes the particle arrangement of a column held at rest before
    /// its release; `None`: no damping (the flow itself is never damped).
    pub damping: Option<Damping>,
    /// Wall condition on the viscous term.
    pub wall: WallCondition,
    /// The Smagorinsky constant `C_s` of the sub-particle-scale eddy viscosity
    /// ([`crate::models::turbulence`]), or `None` for laminar viscosity only.
    pub smagorinsky: Option<Real>,
    /// Collision model, or `None` for none.
    pub collision: Option<Collision>,
    /// Lower-left corner of the neighbour-grid domain; particles leaving it are retired.
    pub domain_min: [Real; 2],
    /// Upper-right corner of the neighbour-grid domain.
    pub domain_max: [Real; 2],
    /// The domain's extent along z, `[min, max]`, in 3D; `None` in 2D. It fixes the
    /// dimension of the run ([`Params::dimension`]): a [`crate::Solver`] of the other
    /// dimension refuses the parameters.
    pub depth: Option<[Real; 2]>,
    /// Prescribed wall motions (the moving gate of section 4.1); wall and dummy particles
    /// join one with [`crate::Solver::add_in_motion`], mirror walls name one.
    pub motions: [Option<Motion>; MAX_MOTIONS],
    /// Mirror walls of eq. (16) (Case02); none by default (Case01: wall and dummy
    /// particles only).
    pub planes: [Option<Plane>; MAX_PLANES],
}

/// Velocity damping of a settling phase ([`Params::damping`]).
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    /// Damping applies to steps that start before this time (s).
    pub until: Real,
    /// Time constant of the exponential decay of the velocity (s).
    pub time_constant: Real,
}

/// Largest diffusion number `nu dt / l0^2` of the explicit viscous step.
pub const VISCOUS_LIMIT: Real = 0.125;

impl Params {
    /// The weight of the source's density term at step `dt`
    /// ([`PpeSource::density_weight`]).
    pub fn density_weight(&self, dt: Real) -> Real {
        self.source.density_weight(dt)
    }

    /// The paper's settings for water with spacing `l0`, time step `dt` and grid domain
    /// `[min, max]`: radii 2.1 l0 and 4.0 l0, beta 0.97, rho 1000, nu 1e-6, g = 9.81.
    pub fn water(l0: Real, dt: Real, domain_min: [Real; 2], domain_max: [Real; 2]) -> Self {
        Params {
            l0,
            re_small_ratio: 2.1,
            re_large_ratio: 4.0,
            skin_ratio: 0.3,
            density: 1000.0,
            viscosity: 1.0e-6,
            gravity: [0.0, -9.81],
            beta: 0.97,
            surface_count_ratio: None,
            spray_count: None,
            surface_scan: None,
            gc_surface: false,
            stabilization: None,
            density_interior: false,
            wall_divergence_normal: false,
            wall_divergence_push_only: false,
            higher_order_laplacian: false,
            dt,
            courant_max: 0.2,
            adaptive_dt: false,
            cg_tolerance: crate::real::DEFAULT_CG_TOLERANCE,
            cg_max_iterations: 2000,
            preconditioner: Preconditioner::Deflation,
            source: PpeSource::NUMBER_DENSITY,
            clamp_negative_pressure: true,
            gradient: GradientVariant::KoshizukaOka,
            gradient_correction: false,
            wall_pressure: WallPressure::Solved,
            damping: None,
            wall: WallCondition::NoSlip,
            smagorinsky: None,
            collision: Some(Collision {
                distance_ratio: 0.5,
                wall_distance_ratio: 0.5,
                wall_contact: WallContact::Pairs,
                restitution: 0.2,
            }),
            domain_min,
            domain_max,
            depth: None,
            motions: [None; MAX_MOTIONS],
            planes: [None; MAX_PLANES],
        }
    }

    /// The scheme of the bundled 2D dam breaks, what `mps run dam_break_dry` runs:
    /// [`Params::water`] with the mixed source of Tanaka & Masunaga (2010) (`gamma` =
    /// 0.01), the gradient correction of Khayyer & Gotoh (2011), adaptive time steps
    /// and a CG cap of 3000 iterations. The paper's own eq. (12) scheme is
    /// [`Params::water`].
    ///
    /// ```
    /// use mps_nostd::{geometry, Capacity, Params, Solver};
    /// // A column 0.05 m x 0.1 m in a tank 0.2 m x 0.15 m, l0 = 0.01 m.
    /// let (l0, tank) = (0.01, [0.2, 0.15]);
    /// let layers = geometry::TankLayers::filling(2, 4.0 * l0, l0);
    /// let (lo, hi) = Params::tank_domain(l0, tank, layers);
    /// let params = Params::bundled(l0, 5.0e-4, lo, hi);
    /// // Count the particles, size the arenas, add the particles, step.
    /// let mut n = 0;
    /// geometry::dam_break(0.05, 0.1, tank[0], tank[1], l0, layers, &mut |_, _, _| {
    ///     n += 1;
    ///     Ok(())
    /// })?;
    /// let capacity = Capacity::for_particles(n, &params);
    /// let mut f64s = vec![0.0; capacity.f64_words()];
    /// let mut indices = vec![0; capacity.index_words()];
    /// let mut s = Solver::<2>::new(params, capacity, &mut f64s, &mut indices)?;
    /// geometry::dam_break(0.05, 0.1, tank[0], tank[1], l0, layers, &mut |k, x, y| s.add(k, x, y))?;
    /// s.prepare()?;
    /// for _ in 0..5 {
    ///     s.step()?;
    /// }
    /// assert!(s.time() > 0.0 && s.digest() != 0);
    /// # Ok::<(), mps_nostd::Error>(())
    /// ```
    pub fn bundled(l0: Real, dt: Real, domain_min: [Real; 2], domain_max: [Real; 2]) -> Self {
        let mut p = Params::water(l0, dt, domain_min, domain_max);
        p.source = PpeSource::mixed(0.01);
        p.gradient_correction = true;
        p.adaptive_dt = true;
        p.cg_max_iterations = 3000;
        p
    }

    /// The grid domain `(domain_min, domain_max)` of a tank `[0, width] x [0, height]`
    /// walled by `layers`, as the CLI sizes it: one spacing beyond the outermost layer
    /// at the sides and the floor, `4 l0` above the rim (a particle leaving it is
    /// retired).
    pub fn tank_domain(
        l0: Real,
        [width, height]: [Real; 2],
        layers: TankLayers,
    ) -> ([Real; 2], [Real; 2]) {
        let depth = (layers.total() as Real + 1.0) * l0;
        ([-depth, -depth], [width + depth, height + 4.0 * l0])
    }

    /// Small kernel radius `re` (m).
    pub fn re_small(&self) -> Real {
        self.re_small_ratio * self.l0
    }

    /// Large kernel radius (m).
    pub fn re_large(&self) -> Real {
        self.re_large_ratio * self.l0
    }

    /// Reach of the neighbour list (m): the larger radius plus the skin.
    pub fn list_radius(&self) -> Real {
        let re = if self.re_large_ratio > self.re_small_ratio {
            self.re_large_ratio
        } else {
            self.re_small_ratio
        };
        (re + self.skin_ratio) * self.l0
    }

    /// Reach of the near part of the neighbour list (m): the smaller radius plus the
    /// skin (see [`crate::neighbours::NeighbourLists::within`]).
    pub fn near_radius(&self) -> Real {
        let re = if self.re_large_ratio < self.re_small_ratio {
            self.re_large_ratio
        } else {
            self.re_small_ratio
        };
        (re + self.skin_ratio) * self.l0
    }

    /// The space dimensions: 3 with a [`Params::depth`], else 2.
    pub fn dimension(&self) -> usize {
        if self.depth.is_some() {
            3
        } else {
            2
        }
    }

    /// The neighbour grid over the domain, with cells of the list radius.
    pub fn grid(&self) -> Grid {
        let grid = Grid::new(self.domain_min, self.domain_max, self.list_radius());
        match self.depth {
            Some([z0, z1]) => grid.with_depth(z0, z1),
            None => grid,
        }
    }

    /// `rho / dt` at step `dt`: the factor of the projection's divergence source and of
    /// its wall condition (eqs. 12-15), written once so that every phase takes the same
    /// bits.
    pub fn rho_over_dt(&self, dt: Real) -> Real {
        self.density / dt
    }

    /// `rho g` (Pa/m per component): the hydrostatic gradient of the wall condition and
    /// of the mirror walls' ghosts, written once.
    pub fn rho_g(&self) -> [Real; 2] {
        [
            self.density * self.gravity[0],
            self.density * self.gravity[1],
        ]
    }

    /// Checks every parameter against its allowed range (in the dimension the
    /// parameters give).
    pub fn validate(&self) -> Result<(), Error> {
        if self.depth.is_some() {
            self.validate_3d()?;
        }
        self.validate_scalars()?;
        self.validate_domain()?;
        for m in self.motions.iter().flatten() {
            validate_motion(m)?;
        }
        for p in self.planes.iter().flatten() {
            self.validate_plane(p)?;
        }
        Ok(())
    }

    fn validate_scalars(&self) -> Result<(), Error> {
        range(Param::L0, self.l0, 1e-9, 1e3)?;
        range(Param::ReSmall, self.re_small_ratio, 1.0, 10.0)?;
        range(Param::ReLarge, self.re_large_ratio, 1.0, 10.0)?;
        range(Param::Skin, self.skin_ratio, 0.0, 5.0)?;
        range(Param::Density, self.density, 1e-6, 1e9)?;
        range(Param::Viscosity, self.viscosity, 0.0, 1e3)?;
        range(Param::GravityX, self.gravity[0], -1e4, 1e4)?;
        range(Param::GravityY, self.gravity[1], -1e4, 1e4)?;
        range(Param::Beta, self.beta, 1e-6, 1.0 - 1e-9)?;
        if let Some(r) = self.surface_count_ratio {
            range(Param::SurfaceCountRatio, r, 0.0, 1.0)?;
        }
        if let Some(c) = self.spray_count {
            range(Param::SprayCount, c as Real, 1.0, 64.0)?;
        }
        range(Param::Dt, self.dt, 1e-12, 1e3)?;
        range(Param::CourantMax, self.courant_max, 1e-6, 1.0)?;
        range(Param::CgTolerance, self.cg_tolerance, 1e-15, 0.1)?;
        let iterations = self.cg_max_iterations as Real;
        range(Param::CgMaxIterations, iterations, 1.0, 1e9)?;
        match self.source {
            PpeSource::NumberDensity { relaxation } => {
                range(Param::SourceRelaxation, relaxation, 1e-6, 1.0)?;
            }
            PpeSource::Mixed {
                density: DensityWeight::Gamma(gamma),
            } => range(Param::Gamma, gamma, 0.0, 1.0)?,
            PpeSource::Mixed {
                density: DensityWeight::RelaxationTime(t),
            } => {
                // The weight dt / T stays at most 1, as gamma does.
                range(Param::DensityRelaxationTime, t, self.dt, FAR)?;
            }
            PpeSource::HigherOrder { .. } => {}
        }
        if let Some(c) = self.collision {
            range(Param::CollisionDistance, c.distance_ratio, 0.0, 1.0)?;
            range(
                Param::WallCollisionDistance,
                c.wall_distance_ratio,
                0.0,
                1.0,
            )?;
            range(Param::Restitution, c.restitution, 0.0, 1.0)?;
        }
        if let Some(cs) = self.smagorinsky {
            range(Param::Smagorinsky, cs, 1e-6, 0.5)?;
        }
        if let Some(d) = self.damping {
            range(Param::DampingUntil, d.until, 0.0, FAR)?;
            range(Param::DampingTimeConstant, d.time_constant, 1e-9, FAR)?;
        }
        let diffusion = self.viscosity * self.dt / (self.l0 * self.l0);
        range(Param::ViscousLimit, diffusion, 0.0, VISCOUS_LIMIT)
    }

    fn validate_domain(&self) -> Result<(), Error> {
        let (min, max) = (self.domain_min, self.domain_max);
        range(Param::DomainMinX, min[0], -FAR, max[0])?;
        range(Param::DomainMinY, min[1], -FAR, max[1])?;
        range(Param::DomainMaxX, max[0], min[0], FAR)?;
        range(Param::DomainMaxY, max[1], min[1], FAR)
    }

    /// What 3D runs refuse: mirror walls on 2D lines (a 3D mirror wall is a plane
    /// across the depth, [`crate::Across`]), extrapolated wall pressure (its wall
    /// normal is 2D); and a z extent that is not finite and ordered.
    fn validate_3d(&self) -> Result<(), Error> {
        let [z0, z1] = self.depth.unwrap_or([0.0, 0.0]);
        range(Param::DomainMinZ, z0, -FAR, z1)?;
        range(Param::DomainMaxZ, z1, z0, FAR)?;
        let refuse = |name, value: bool| {
            if value {
                Err(Error::NotIn3d { name })
            } else {
                Ok(())
            }
        };
        let lines = self.planes.iter().flatten().any(|p| p.across.is_none());
        refuse(Param::Plane, lines)?;
        refuse(Param::WallPressure, self.wall_pressure.from_fluid())
    }

    fn validate_plane(&self, p: &Plane) -> Result<(), Error> {
        if let Some(c) = p.across {
            let Some([z0, z1]) = self.depth else {
                return Err(Error::Only3d {
                    name: Param::PlaneAcross,
                });
            };
            range(Param::PlaneAcrossZ, c.z, z0, z1)?;
            let n2 = c.normal_z * c.normal_z;
            let tol = crate::real::slack(1e-9);
            range(Param::PlaneAcrossNormal, n2, 1.0 - tol, 1.0 + tol)?;
            // A plane across the depth stands still.
            let k = p.motion.map_or(0.0, |k| k as Real + 1.0);
            return range(Param::PlaneMotion, k, 0.0, 0.0);
        }
        for c in [p.a[0], p.a[1], p.b[0], p.b[1]] {
            range(Param::PlaneEndPoint, c, -FAR, FAR)?;
        }
        let n2 = p.normal[0] * p.normal[0] + p.normal[1] * p.normal[1];
        let tol = crate::real::slack(1e-9);
        range(Param::PlaneNormal, n2, 1.0 - tol, 1.0 + tol)?;
        let dx = p.b[0] - p.a[0];
        let dy = p.b[1] - p.a[1];
        range(
            Param::PlaneLength,
            crate::real::sqrt(dx * dx + dy * dy),
            1e-12,
            FAR,
        )?;
        // The normal must be perpendicular to the segment.
        let along = (dx * p.normal[0] + dy * p.normal[1]) / crate::real::sqrt(dx * dx + dy * dy);
        range(Param::PlaneNormalDirection, along, -tol, tol)?;
        if let Some(k) = p.motion {
            let defined = k < MAX_MOTIONS && self.motions[k].is_some();
            let max = if defined { MAX_MOTIONS as Real } else { -1.0 };
            range(Param::PlaneMotion, k as Real, 0.0, max)?;
        }
        Ok(())
    }
}

/// The bound on coordinates: the grid needs a finite domain.
const FAR: Real = 1e9;

/// `Ok` when `min <= value <= max`; written so that NaN fails too.
fn range(name: Param, value: Real, min: Real, max: Real) -> Result<(), Error> {
    if value >= min && value <= max {
        Ok(())
    } else {
        Err(Error::Parameter {
            name,
            value,
            min,
            max,
        })
    }
}

fn validate_motion(m: &Motion) -> Result<(), Error> {
    range(Param::MotionStart, m.start, -FAR, FAR)?;
    range(Param::MotionEnd, m.end, m.start, FAR)?;
    range(Param::MotionVelocityX, m.velocity[0], -1e6, 1e6)?;
    range(Param::MotionVelocityY, m.velocity[1], -1e6, 1e6)
}
