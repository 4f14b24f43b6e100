//! Error values of the core. Nothing in the core panics on bad input or on a run that
//! goes wrong: every failure is one of these, naming what failed and its limit.

use crate::real::Real;
use core::fmt;

/// A fixed capacity that a case needs more of than the buffers hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Resource {
    /// Particle slots (all kinds).
    Particles,
    /// Neighbour slots of one particle (the fixed-width neighbour list and PPE row).
    NeighboursPerParticle,
    /// Cells of the uniform neighbour grid.
    Cells,
    /// Words of the `Real` arena handed to [`crate::Solver::new`].
    F64Words,
    /// Words of the index arena handed to [`crate::Solver::new`].
    IndexWords,
    /// Stored upper-triangle entries of the PPE, whose positions a 32-bit row start
    /// must hold.
    IndexedColumns,
    /// Bytes of both arenas against a memory budget ([`crate::Capacity::check_budget`]).
    ArenaBytes,
    /// Coarse slots per particle of the deflation ([`crate::Capacity::coarse`]).
    CoarseSlots,
}

impl Resource {
    /// A name for messages.
    pub const fn name(self) -> &'static str {
        match self {
            Resource::Particles => "particles",
            Resource::NeighboursPerParticle => "neighbours per particle",
            Resource::Cells => "grid cells",
            Resource::F64Words => "Real arena words",
            Resource::IndexWords => "index arena words",
            Resource::IndexedColumns => "PPE entries a 32-bit row start can number",
            Resource::ArenaBytes => "arena bytes within the budget",
            Resource::CoarseSlots => "coarse slots per particle of the deflation",
        }
    }
}

/// A physical quantity named in an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Position.
    Position,
    /// Velocity.
    Velocity,
    /// Pressure.
    Pressure,
    /// Particle number density.
    NumberDensity,
}

impl Quantity {
    /// A name for messages.
    pub const fn name(self) -> &'static str {
        match self {
            Quantity::Position => "position",
            Quantity::Velocity => "velocity",
            Quantity::Pressure => "pressure",
            Quantity::NumberDensity => "number density",
        }
    }
}

/// A number in a message: plain between 1e-4 and 1e6 (and 0), else in exponent form, so
/// that `1e-300` does not print as three hundred digits.
struct Num(Real);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let a = if v < 0.0 { -v } else { v };
        if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&a) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// Declares a field-less enum whose variants each carry the text of their messages.
macro_rules! named {
    ($(#[$m:meta])* $name:ident { $($(#[$vm:meta])* $v:ident => $text:literal,)* }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $name {
            $($(#[$vm])* $v,)*
        }

        impl $name {
            /// The text used in messages.
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$v => $text,)*
                }
            }
        }
    };
}

named! {
    /// A parameter of [`crate::Params`] (or a quantity derived from them) that
    /// [`crate::Params::validate`] checks, named as in messages.
    Param {
        /// [`crate::Params::l0`].
        L0 => "l0",
        /// [`crate::Params::re_small_ratio`].
        ReSmall => "re_small",
        /// [`crate::Params::re_large_ratio`].
        ReLarge => "re_large",
        /// [`crate::Params::skin_ratio`].
        Skin => "skin",
        /// [`crate::Params::density`].
        Density => "density",
        /// [`crate::Params::viscosity`].
        Viscosity => "viscosity",
        /// [`crate::Params::smagorinsky`].
        Smagorinsky => "smagorinsky",
        /// The x component of [`crate::Params::gravity`].
        GravityX => "gravity_x",
        /// The y component of [`crate::Params::gravity`].
        GravityY => "gravity_y",
        /// [`crate::Params::beta`].
        Beta => "beta",
        /// [`crate::Params::surface_count_ratio`].
        SurfaceCountRatio => "surface_count_ratio",
        /// [`crate::Params::spray_count`].
        SprayCount => "spray_count",
        /// [`crate::Params::dt`].
        Dt => "dt",
        /// [`crate::Params::courant_max`].
        CourantMax => "courant_max",
        /// [`crate::Params::cg_tolerance`].
        CgTolerance => "cg_tolerance",
        /// [`crate::Params::cg_max_iterations`].
        CgMaxIterations => "cg_max_iterations",
        /// The `relaxation` of [`crate::PpeSource::NumberDensity`].
        SourceRelaxation => "source_relaxation",
        /// [`crate::DensityWeight::Gamma`] of [`crate::PpeSource::Mixed`].
        Gamma => "gamma",
        /// [`crate::DensityWeight::RelaxationTime`] of [`crate::PpeSource::Mixed`].
        DensityRelaxationTime => "density_relaxation_time",
        /// [`crate::Collision::distance_ratio`].
        CollisionDistance => "collision_distance",
        /// [`crate::Collision::wall_distance_ratio`].
        WallCollisionDistance => "wall_collision_distance",
        /// [`crate::Collision::restitution`].
        Restitution => "restitution",
        /// [`crate::params::Damping::until`].
        DampingUntil => "damping.until",
        /// [`crate::params::Damping::time_constant`].
        DampingTimeConstant => "damping.time_constant",
        /// The diffusion number `nu dt / l0^2` of the explicit viscous step.
        ViscousLimit => "dt (viscous limit nu*dt/l0^2)",
        /// The x component of [`crate::Params::domain_min`].
        DomainMinX => "domain_min_x",
        /// The y component of [`crate::Params::domain_min`].
        DomainMinY => "domain_min_y",
        /// The x component of [`crate::Params::domain_max`].
        DomainMaxX => "domain_max_x",
        /// The y component of [`crate::Params::domain_max`].
        DomainMaxY => "domain_max_y",
        /// [`crate::Motion::start`].
        MotionStart => "motion.start",
        /// [`crate::Motion::end`].
        MotionEnd => "motion.end",
        /// The x component of [`crate::Motion::velocity`].
        MotionVelocityX => "motion.velocity_x",
        /// The y component of [`crate::Motion::velocity`].
        MotionVelocityY => "motion.velocity_y",
        /// A coordinate of a mirror wall's end point ([`crate::Plane`]).
        PlaneEndPoint => "plane end point",
        /// The squared length of a mirror wall's normal.
        PlaneNormal => "plane |normal|^2",
        /// The length of a mirror wall.
        PlaneLength => "plane length",
        /// The normal of a mirror wall against its direction.
        PlaneNormalDirection => "plane normal . direction",
        /// The motion a mirror wall follows.
        PlaneMotion => "plane motion index",
        /// The lower z bound of [`crate::Params::depth`].
        DomainMinZ => "domain_min_z",
        /// The upper z bound of [`crate::Params::depth`].
        DomainMaxZ => "domain_max_z",
        /// [`crate::Params::planes`], the mirror walls of eq. (16).
        Plane => "mirror walls (planes)",
        /// A mirror plane across the depth ([`crate::Across`]).
        PlaneAcross => "mirror plane across the depth",
        /// The z of a mirror plane across the depth.
        PlaneAcrossZ => "mirror plane z",
        /// The z component of a mirror plane's normal, squared.
        PlaneAcrossNormal => "mirror plane normal_z^2",
        /// [`crate::Params::wall_pressure`] set to extrapolated.
        WallPressure => "wall_pressure = extrapolated",
        /// [`crate::Params::preconditioner`] set to the deflation.
        Preconditioner => "preconditioner = deflation",
        /// The dimension of [`crate::Params::dimension`] against the solver's `D`.
        Dimension => "dimension (Params::depth against the solver's D)",
    }
}

named! {
    /// A call that came in the wrong state.
    StateError {
        /// [`crate::Solver::add_in_motion`] with a fluid particle.
        FluidInMotion => "only wall and dummy particles follow a motion",
        /// [`crate::Solver::add_in_motion`] naming no defined motion.
        UndefinedMotion => "add_in_motion: undefined motion",
        /// A particle added after [`crate::Solver::prepare`].
        AddAfterPrepare => "add after prepare",
        /// [`crate::Solver::prepare`] called twice.
        PreparedTwice => "prepare called twice",
        /// [`crate::Solver::step`] before [`crate::Solver::prepare`].
        StepBeforePrepare => "step before prepare",
        /// A mirror ghost coupled two unknowns that share no PPE entry (cannot happen
        /// with lists built on the grid).
        GhostWithoutEntry => "mirror ghost coupling without a PPE entry",
    }
}

named! {
    /// Why [`crate::Solver::restore_state`] refused a checkpoint stream.
    CheckpointError {
        /// The stream ends before its checksum.
        Truncated => "stream ends early (truncated file)",
        /// The first word is not [`crate::solver::CHECKPOINT_MAGIC`].
        BadMagic => "not a checkpoint (bad magic word)",
        /// The format version differs from [`crate::solver::CHECKPOINT_VERSION`].
        Version => "checkpoint format version differs",
        /// The parameters' hash differs from this solver's.
        Params => "checkpoint was written with different parameters",
        /// The capacity differs from this solver's.
        Capacity => "checkpoint was written with a different capacity",
        /// More particles than the capacity.
        ParticleCount => "particle count exceeds the capacity",
        /// A kind code that is no [`crate::Kind`].
        KindCode => "particle kind code out of range",
        /// A neighbour count beyond the capacity.
        NeighbourCount => "neighbour count exceeds the capacity",
        /// A neighbour index beyond the particle count.
        NeighbourIndex => "neighbour index out of range",
        /// The checksum does not match.
        Checksum => "checksum mismatch (corrupted file)",
        /// Words follow the checksum.
        TrailingWords => "words after the checksum",
        /// A value word that no [`crate::Real`] of this build writes (a stream of the
        /// other precision).
        Precision => "a value of another floating-point precision than this build's",
        /// A stream of a build with another index width ([`crate::Index`]), or an
        /// index value this build's width does not hold.
        IndexWidth => "an index of another width than this build's",
    }
}

/// Everything that can go wrong in the core.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Error {
    /// A capacity was exceeded: `need` items were required, `capacity` are available.
    Capacity {
        /// What overflowed.
        what: Resource,
        /// How many were needed (a lower bound when counting stopped early).
        need: usize,
        /// How many the buffers hold.
        capacity: usize,
    },
    /// A parameter is outside its allowed range `[min, max]`.
    Parameter {
        /// The parameter.
        name: Param,
        /// The offending value.
        value: Real,
        /// Smallest allowed value.
        min: Real,
        /// Largest allowed value.
        max: Real,
    },
    /// The Courant number `dt |u|max / l0` exceeded its limit at the start of a step.
    Courant {
        /// Step number (0-based) at which it happened.
        step: u64,
        /// The fastest fluid particle.
        particle: usize,
        /// Whether a moving wall (the gate) is faster than every fluid particle and set
        /// the Courant number.
        moving_wall: bool,
        /// Its Courant number.
        courant: Real,
        /// The limit.
        limit: Real,
    },
    /// A non-finite value appeared.
    NonFinite {
        /// Step number.
        step: u64,
        /// The particle.
        particle: usize,
        /// Which quantity.
        quantity: Quantity,
    },
    /// Conjugate gradient did not reach its tolerance within its iteration cap.
    CgNotConverged {
        /// Step number.
        step: u64,
        /// The unknown with the largest residual (the pressure equation least met).
        particle: usize,
        /// Iterations done.
        iterations: usize,
        /// Relative residual reached.
        residual: Real,
        /// Tolerance asked for.
        tolerance: Real,
    },
    /// A particle was added outside the neighbour-grid domain.
    OutsideDomain {
        /// The particle.
        particle: usize,
    },
    /// A parameter set that a 3D run cannot take (its model is two-dimensional).
    NotIn3d {
        /// The parameter.
        name: Param,
    },
    /// A parameter set that only a 3D run can take.
    Only3d {
        /// The parameter.
        name: Param,
    },
    /// The parameters are of one dimension ([`crate::Params::dimension`]) and the
    /// solver or the arenas of another.
    Dimension {
        /// The parameters' dimension.
        params: usize,
        /// The solver's `D` (or the capacity's dimension).
        solver: usize,
    },
    /// A call came in the wrong state (for example `step` before `prepare`).
    State(StateError),
    /// A checkpoint stream was refused by [`crate::Solver::restore_state`].
    Checkpoint(CheckpointError),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::Capacity {
                what,
                need,
                capacity,
            } => write!(
                f,
                "capacity exceeded: {} needs {} but capacity is {}",
                what.name(),
                need,
                capacity
            ),
            Error::Parameter {
                name,
                value,
                min,
                max,
            } => write!(
                f,
                "parameter `{}` = {} is outside the allowed range [{}, {}]",
                name.name(),
                Num(value),
                Num(min),
                Num(max)
            ),
            Error::Courant {
                step,
                particle,
                moving_wall,
                courant,
                limit,
            } => {
                if moving_wall {
                    write!(f, "Courant number {courant:.4} of a moving wall")?;
                } else {
                    write!(f, "Courant number {courant:.4} of particle {particle}")?;
                }
                write!(f, " exceeds the limit {limit} at step {step}")
            }
            Error::NonFinite {
                step,
                particle,
                quantity,
            } => write!(
                f,
                "non-finite {} of particle {} at step {}",
                quantity.name(),
                particle,
                step
            ),
            Error::CgNotConverged {
                step,
                particle,
                iterations,
                residual,
                tolerance,
            } => write!(
                f,
                "conjugate gradient did not converge at step {step}: relative residual {residual:e} of the pressure equation after {iterations} iterations (tolerance {tolerance:e}), largest residual at particle {particle}"
            ),
            Error::OutsideDomain { particle } => {
                write!(f, "particle {particle} lies outside the neighbour-grid domain")
            }
            Error::NotIn3d { name } => write!(
                f,
                "`{}` is two-dimensional and cannot be used in a 3D run",
                name.name()
            ),
            Error::Only3d { name } => write!(
                f,
                "`{}` is three-dimensional and cannot be used in a 2D run",
                name.name()
            ),
            Error::Dimension { params, solver } => write!(
                f,
                "the parameters are {params}D (set `depth` for 3D) but the solver is {solver}D"
            ),
            Error::State(s) => write!(f, "wrong call order: {}", s.name()),
            Error::Checkpoint(s) => write!(f, "checkpoint refused: {}", s.name()),
        }
    }
}

impl core::error::Error for Error {}
