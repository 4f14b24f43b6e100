//! The case-file schema: every table and key of a case (documented key by key in
//! `cases/README.md`), as serde types. Every string choice is an enum with its TOML
//! spelling; every default is read from the core's [`Params::water`] where the core has
//! the parameter, so each default is written once.

pub use super::output::OutputSpec;
pub use super::sensors::{GaugeSpec, ProbeOn, ProbeSpec, SolidLoadSpec, WallLoadSpec};
use super::solids::{ObstacleSpec, PolygonSpec};
use mps_nostd::{GradientVariant, Params, Preconditioner, WallCondition};
use serde::{Deserialize, Serialize};

/// The core's defaults (the paper's settings for water): what every default below
/// that the core knows is taken from.
fn core() -> Params {
    Params::water(1.0, 1.0, [0.0, 0.0], [1.0, 1.0])
}

/// A whole case file.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Short name (used in summaries and as the default output folder's name).
    pub name: String,
    /// One line on what the case is.
    #[serde(default)]
    pub description: String,
    /// Tank, columns, spacing.
    pub geometry: GeometrySpec,
    /// Fluid properties.
    #[serde(default)]
    pub fluid: FluidSpec,
    /// Model choices.
    #[serde(default)]
    pub model: ModelSpec,
    /// Time stepping and output times.
    pub time: TimeSpec,
    /// PPE solver settings.
    #[serde(default)]
    pub solver: SolverSpec,
    /// What the snapshots are written as.
    #[serde(default)]
    pub output: OutputSpec,
    /// Pressure probes (`[[probe]]`), sampled every step into `probes.csv`.
    #[serde(default, rename = "probe", skip_serializing_if = "Vec::is_empty")]
    pub probes: Vec<ProbeSpec>,
    /// Wall segments whose force and impulse per unit width go to `probes.csv`.
    #[serde(default, rename = "wall_load", skip_serializing_if = "Vec::is_empty")]
    pub wall_loads: Vec<WallLoadSpec>,
    /// Solids whose force from the water goes to `probes.csv` (`[[solid_load]]`).
    #[serde(default, rename = "solid_load", skip_serializing_if = "Vec::is_empty")]
    pub solid_loads: Vec<SolidLoadSpec>,
    /// Water-depth gauges (`[[gauge]]`), sampled into `probes.csv`.
    #[serde(default, rename = "gauge", skip_serializing_if = "Vec::is_empty")]
    pub gauges: Vec<GaugeSpec>,
}

/// `[geometry]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySpec {
    /// Particle spacing `l0` (m).
    pub l0: f64,
    /// Inner tank length (m); the back wall is at x = 0.
    pub tank_width: f64,
    /// Height of the tank walls (m); the top is open.
    pub tank_height: f64,
    /// Inner tank extent across the flow (m, z from 0): given, the case is 3D (`y` stays
    /// vertical); absent, it is a 2D section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tank_depth: Option<f64>,
    /// Layers of wall particles (PPE unknowns); dummy layers are added to fill the
    /// largest kernel radius.
    #[serde(default = "default_wall_layers")]
    pub wall_layers: usize,
    /// Water blocks.
    pub columns: Vec<ColumnSpec>,
    /// Reference width L for the front (m); defaults to the first column's width.
    #[serde(default)]
    pub reference_width: Option<f64>,
    /// A `.prof` file (see [`crate::output::prof`]) whose particles, with their
    /// velocities, start the run instead of the columns and the tank built from this
    /// table (which then only give L, H0 and the grid domain). A relative path is
    /// relative to the case file; [`Case::load`] makes it absolute.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<String>,
    /// Depth of a water layer on the floor downstream (m): from the gate's downstream
    /// face (or, without a gate, the right edge of the first column) to the far wall.
    /// 0: dry floor.
    #[serde(default)]
    pub bed_depth: f64,
    /// A moving gate holding the column (section 4.1, Fig. 8).
    #[serde(default)]
    pub gate: Option<GateSpec>,
    /// Solid rectangles in the tank ([`super::solids`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ObstacleSpec>,
    /// Solid polygons in the tank: sloped beds, walls of any shape ([`super::solids`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub polygons: Vec<PolygonSpec>,
    /// 3D only: solids bounded by the closed surface of an STL file ([`super::surfaces`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub surfaces: Vec<super::surfaces::SurfaceSpec>,
    /// 3D only: the tank's walls at z = 0 and z = `tank_depth`.
    #[serde(
        default,
        skip_serializing_if = "super::three_d::SideWalls::is_particles"
    )]
    pub side_walls: super::three_d::SideWalls,
}

fn default_wall_layers() -> usize {
    2
}

/// `[geometry.gate]`: a vertical wall standing on the floor with its upstream face at
/// `x`, lifted by `lift` over `duration` from `start` (constant speed), then held or
/// removed.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GateSpec {
    /// Upstream (fluid-side) face (m).
    pub x: f64,
    /// Height (m); defaults to the tank height.
    #[serde(default)]
    pub height: Option<f64>,
    /// Thickness (m), rounded to whole rows of l0; defaults to
    /// `max(2 wall_layers, ceil(re_large)) l0`, so that nothing interacts through it.
    #[serde(default)]
    pub thickness: Option<f64>,
    /// How far it is lifted (m).
    pub lift: f64,
    /// When the lift begins (s).
    #[serde(default)]
    pub start: f64,
    /// How long the lift takes (s).
    pub duration: f64,
    /// What the gate does once lifted.
    #[serde(default)]
    pub after: GateAfter,
}

/// `geometry.gate.after`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum GateAfter {
    /// `"hold"`: stays lifted.
    #[default]
    Hold,
    /// `"remove"`: leaves the domain when the lift ends.
    Remove,
}

/// `[[geometry.columns]]`: a rectangle of water.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnSpec {
    /// Left edge (m).
    pub x: f64,
    /// Bottom edge (m).
    pub y: f64,
    /// Width (m).
    pub width: f64,
    /// Height (m).
    pub height: f64,
    /// 3D only: the face of least z (m); defaults to 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// 3D only: the extent in z (m); defaults to the tank depth from `z`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
}

/// `[fluid]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct FluidSpec {
    /// Density (kg/m^3).
    pub density: f64,
    /// Kinematic viscosity (m^2/s).
    pub viscosity: f64,
    /// Gravitational acceleration, pointing down (m/s^2).
    pub gravity: f64,
}

impl Default for FluidSpec {
    fn default() -> Self {
        let p = core();
        FluidSpec {
            density: p.density,
            viscosity: p.viscosity,
            gravity: -p.gravity[1],
        }
    }
}

/// `[model]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelSpec {
    /// Small kernel radius in l0.
    pub re_small: f64,
    /// PPE kernel radius in l0.
    pub re_large: f64,
    /// Free-surface threshold.
    pub beta: f64,
    /// Auxiliary neighbour-count test of the free surface: a particle eq. (17) flags
    /// stays interior with at least this fraction of the lattice's 12 neighbours within
    /// re_small (0 = off, eq. 17 alone).
    pub surface_count: f64,
    /// Spray test of the free surface: a fluid particle with fewer than this many fluid
    /// neighbours within re_small is on the surface whatever its n* (unset: off;
    /// [`mps_nostd::pressure::surface::flag_spray`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spray_count: Option<u32>,
    /// The scan test of the free surface (Marrone et al. 2010) after eq. (17): its
    /// radius in l0 (unset: off; [`mps_nostd::pressure::surface::keep_covered_interior`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface_scan: Option<f64>,
    /// The gradient correction (Khayyer & Gotoh 2011) of eq. (4) on free-surface
    /// particles too.
    pub gc_surface: bool,
    /// Dynamic stabilisation (Tsuruta, Khayyer & Gotoh 2013) after the correction of
    /// eq. (4): its distance in l0 (unset: off; [`mps_nostd::models::stabilization`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stabilization: Option<f64>,
    /// The density part of the source (eq. 12's `n*`) only at particles with no
    /// free-surface neighbour within `re_small`.
    pub density_interior: bool,
    /// With the mixed source: the fluid-solid pairs of the divergence of `u*` along the
    /// wall normal only ([`mps_nostd::models::divergence::at_with`]).
    pub wall_divergence_normal: bool,
    /// The PPE's Laplacian is the higher-order one of Khayyer & Gotoh (2010)
    /// ([`mps_nostd::pressure::laplacian`]) instead of eq. (9).
    pub higher_order_laplacian: bool,
    /// Gradient model.
    pub gradient: Gradient,
    /// Wall condition of the viscous term.
    pub wall: Wall,
    /// The Smagorinsky constant of the sub-particle-scale eddy viscosity; unset, the
    /// viscosity is laminar ([`mps_nostd::models::turbulence`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smagorinsky: Option<f64>,
    /// Collision model on/off.
    pub collision: bool,
    /// Collision distance between fluid particles in l0.
    pub collision_distance: f64,
    /// Collision distance of fluid from wall and dummy particles in l0; unset, it is
    /// `collision_distance` in 2D and at least [`WALL_COLLISION_3D`] in 3D
    /// ([`Case::wall_collision_distance`](super::Case::wall_collision_distance)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_collision_distance: Option<f64>,
    /// How contact with wall and dummy particles acts.
    pub wall_contact: WallContactSpec,
    /// Restitution coefficient.
    pub restitution: f64,
    /// Factor on the PPE source term.
    pub source_relaxation: f64,
    /// PPE source term.
    pub source: Source,
    /// Weight of the density part of the mixed source.
    pub gamma: f64,
    /// With the mixed source, the time (s) over which its density part removes a
    /// number-density error: the part's weight is `dt / T` in place of `gamma`, the
    /// same scheme at any step ([`mps_nostd::PpeSource::density_weight`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_relaxation_time: Option<f64>,
    /// With `source = "hs"`: add the error-compensating source of Khayyer & Gotoh (2011).
    pub ecs: bool,
    /// The gradient correction of Khayyer & Gotoh (2011) in the pressure correction (the
    /// default: hydrostatics within 1 % at the floor, `docs/validation.md`).
    pub gradient_correction: bool,
    /// Where wall and dummy particles get their pressure.
    pub wall_pressure: WallPressureSpec,
    /// Set negative PPE pressures to zero.
    pub clamp_negative_pressure: bool,
    /// Neighbour-list skin in l0.
    pub skin: f64,
    /// Wall model.
    pub boundary: Boundary,
}

impl Default for ModelSpec {
    fn default() -> Self {
        let p = core();
        let collision = p.collision.expect("the core's default has collisions");
        ModelSpec {
            re_small: p.re_small_ratio,
            re_large: p.re_large_ratio,
            beta: p.beta,
            surface_count: p.surface_count_ratio.unwrap_or(0.0),
            spray_count: p.spray_count,
            surface_scan: p.surface_scan,
            gc_surface: p.gc_surface,
            stabilization: p.stabilization,
            density_interior: p.density_interior,
            wall_divergence_normal: p.wall_divergence_normal,
            higher_order_laplacian: p.higher_order_laplacian,
            gradient: p.gradient.into(),
            wall: p.wall.into(),
            smagorinsky: p.smagorinsky,
            collision: p.collision.is_some(),
            collision_distance: collision.distance_ratio,
            wall_collision_distance: None,
            wall_contact: collision.wall_contact.into(),
            restitution: collision.restitution,
            source_relaxation: p.source_relaxation,
            source: Source::Mixed,
            gamma: mps_nostd::pressure::source::DEFAULT_GAMMA,
            density_relaxation_time: None,
            ecs: false,
            gradient_correction: true,
            wall_pressure: p.wall_pressure.into(),
            clamp_negative_pressure: p.clamp_negative_pressure,
            skin: p.skin_ratio,
            boundary: Boundary::Dummy,
        }
    }
}

/// The least collision distance from wall particles in 3D, in l0. A face of the wall
/// lattice has gaps of radius `l0 / sqrt 2` between its particles. A free-surface
/// particle fired at a face (P = 0, so only the collision and the wall's own pressure
/// stop it) goes through the whole wall at 0.5-0.7 l0 when it aims at a gap, stops
/// between the first two wall rows at 0.75-0.8 l0, and stays in front of the face from
/// every aim at 0.85 l0 (`tests/tests/integration/three_d.rs`).
pub const WALL_COLLISION_3D: f64 = 0.85;

/// `model.gradient`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Gradient {
    /// `"koshizuka-oka"`: `P_j - P_min,i` (the default).
    KoshizukaOka,
    /// `"plain"`: eq. (4) as printed.
    Plain,
}

/// `model.wall_contact` ([`mps_nostd::WallContact`]).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum WallContactSpec {
    /// `"pairs"`: each wall particle in reach as a particle, along the line of centres
    /// (Koshizuka et al. 1998; the default).
    Pairs,
    /// `"normal"`: one contact along the wall normal, nothing along the wall, pair by
    /// pair only very close to a wall particle ([`mps_nostd::models::collision::pair_reach`];
    /// `docs/validation.md`).
    Normal,
}

/// `model.wall`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Wall {
    /// `"no-slip"`.
    NoSlip,
    /// `"free-slip"`.
    FreeSlip,
}

/// `model.source`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Source {
    /// `"density"`: eq. (12), the paper's source.
    Density,
    /// `"mixed"`: Tanaka & Masunaga (2010), with `model.gamma` (the default: a quiet
    /// pressure field, `docs/validation.md`).
    Mixed,
    /// `"hs"`: the higher-order source of Khayyer & Gotoh (2009), with `model.ecs`.
    Hs,
}

/// `model.wall_pressure`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum WallPressureSpec {
    /// `"solved"`: wall particles are PPE unknowns with their own source (the paper).
    Solved,
    /// `"extrapolated"`: walls are Neumann boundaries of the PPE and take the fluid's
    /// pressure, extrapolated hydrostatically.
    Extrapolated,
}

impl From<mps_nostd::WallPressure> for WallPressureSpec {
    fn from(w: mps_nostd::WallPressure) -> Self {
        match w {
            mps_nostd::WallPressure::Solved => WallPressureSpec::Solved,
            mps_nostd::WallPressure::Extrapolated => WallPressureSpec::Extrapolated,
        }
    }
}

/// `model.boundary`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Boundary {
    /// `"dummy"`: wall and dummy particles (Case01).
    Dummy,
    /// `"mirror"`: the mirror ghosts of eq. (16) (Case02).
    Mirror,
}

/// `solver.preconditioner` (also `mps bench --preconditioner`).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Precond {
    /// `"deflation"`: Jacobi with the neighbour-grid cells deflated (the default).
    Deflation,
    /// `"jacobi"`: the inverse diagonal alone.
    Jacobi,
}

impl From<GradientVariant> for Gradient {
    fn from(g: GradientVariant) -> Self {
        match g {
            GradientVariant::KoshizukaOka => Gradient::KoshizukaOka,
            GradientVariant::Plain => Gradient::Plain,
        }
    }
}

impl From<mps_nostd::WallContact> for WallContactSpec {
    fn from(c: mps_nostd::WallContact) -> Self {
        match c {
            mps_nostd::WallContact::Pairs => WallContactSpec::Pairs,
            mps_nostd::WallContact::Normal => WallContactSpec::Normal,
        }
    }
}

impl From<WallCondition> for Wall {
    fn from(w: WallCondition) -> Self {
        match w {
            WallCondition::NoSlip => Wall::NoSlip,
            WallCondition::FreeSlip => Wall::FreeSlip,
        }
    }
}

impl From<Preconditioner> for Precond {
    fn from(p: Preconditioner) -> Self {
        match p {
            Preconditioner::Deflation => Precond::Deflation,
            Preconditioner::Jacobi => Precond::Jacobi,
        }
    }
}

/// `[time]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// Time step (s).
    pub dt: f64,
    /// End time (s), counted after `settle`: the run stops at `settle + end`.
    pub end: f64,
    /// Interval between rows of `front.csv` (s).
    pub output_interval: f64,
    /// Interval between particle snapshots (s); 0 for none.
    #[serde(default)]
    pub snapshot_interval: f64,
    /// Largest Courant number allowed.
    #[serde(default = "default_courant")]
    pub courant_max: f64,
    /// Shorten a step whose Courant number would exceed `courant_max` (otherwise the run
    /// stops with an error).
    #[serde(default)]
    pub adaptive_dt: bool,
    /// Write a checkpoint (`checkpoint_NNNNNN.bin`, for `mps resume`) every this many
    /// steps; 0 for none.
    #[serde(default)]
    pub checkpoint_every: u64,
    /// Seconds the water rests before the release: the gate starts its lift this much
    /// later, or (without a gate) walls hold each column's free faces until then and
    /// are removed. Until the release the fluid's velocity is damped (time constant
    /// `settle / 20`, dynamic relaxation) so the column starts from rest with its
    /// hydrostatic pressure. T in `front.csv` counts from the release. 0: released at
    /// t = 0.
    #[serde(default)]
    pub settle: f64,
}

impl TimeSpec {
    /// The simulated time at which the run stops: `settle + end`.
    pub fn run_end(&self) -> f64 {
        self.settle + self.end
    }
}

fn default_courant() -> f64 {
    core().courant_max
}

/// `[solver]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSpec {
    /// Relative residual tolerance of CG.
    pub cg_tolerance: f64,
    /// CG iteration cap.
    pub cg_max_iterations: usize,
    /// CG preconditioner.
    pub preconditioner: Precond,
    /// The most memory (GB, 1e9 bytes) a run of the case may allocate; `check` and `run`
    /// refuse a case that needs more before allocating anything.
    pub max_memory_gb: f64,
}

/// The default of `solver.max_memory_gb`.
pub const DEFAULT_MAX_MEMORY_GB: f64 = 8.0;

impl Default for SolverSpec {
    fn default() -> Self {
        let p = core();
        SolverSpec {
            cg_tolerance: p.cg_tolerance,
            cg_max_iterations: p.cg_max_iterations,
            preconditioner: p.preconditioner.into(),
            max_memory_gb: DEFAULT_MAX_MEMORY_GB,
        }
    }
}
