//! The case keys behind the core's parameters: a core error about a parameter of
//! [`mps_nostd::Params`] names the TOML key the user wrote (`time.settle` rather than the
//! core's `damping.time_constant`), with the core's name beside it.

use super::range::num;
use mps_nostd::{Error, Param};

/// The case key (or keys) that set the core parameter `p`.
pub fn case_key(p: Param) -> &'static str {
    use Param::*;
    match p {
        L0 => "geometry.l0",
        ReSmall => "model.re_small",
        ReLarge => "model.re_large",
        Skin => "model.skin",
        Density => "fluid.density",
        Viscosity => "fluid.viscosity",
        Smagorinsky => "model.smagorinsky",
        GravityX | GravityY => "fluid.gravity",
        Beta => "model.beta",
        SurfaceCountRatio => "model.surface_count",
        SprayCount => "model.spray_count",
        Dt => "time.dt",
        CourantMax => "time.courant_max",
        CgTolerance => "solver.cg_tolerance",
        CgMaxIterations => "solver.cg_max_iterations",
        SourceRelaxation => "model.source_relaxation",
        Gamma => "model.gamma",
        DensityRelaxationTime => "model.density_relaxation_time",
        CollisionDistance => "model.collision_distance",
        WallCollisionDistance => "model.wall_collision_distance",
        Restitution => "model.restitution",
        DampingUntil => "time.settle",
        DampingTimeConstant => "time.settle (its damping time constant is settle / 20)",
        ViscousLimit => "time.dt with fluid.viscosity and geometry.l0 (nu dt / l0^2)",
        DomainMinX | DomainMinY | DomainMaxX | DomainMaxY | DomainMinZ | DomainMaxZ => {
            "the tank's size (geometry.tank_width, tank_height, tank_depth) and l0"
        }
        MotionStart | MotionEnd | MotionVelocityX | MotionVelocityY => {
            "geometry.gate (its lift and duration) or time.settle"
        }
        _ => "the case's mirror walls (model.boundary, geometry.side_walls)",
    }
}

/// `e` as an error of the case: a parameter out of range names its case key and the
/// range in readable numbers; any other error as it is.
pub fn of_case(e: Error) -> anyhow::Error {
    match e {
        Error::Parameter {
            name,
            value,
            min,
            max,
        } => anyhow::anyhow!(
            "`{}` gives {} = {}, outside the allowed range [{}, {}]",
            case_key(name),
            name.name(),
            num(value),
            num(min),
            num(max)
        ),
        other => other.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_settling_time_is_named_as_the_user_wrote_it() {
        let e = of_case(Error::Parameter {
            name: Param::DampingTimeConstant,
            value: 1e-300,
            min: 0.0,
            max: 1e6,
        });
        let s = e.to_string();
        assert!(s.starts_with("`time.settle (its damping"), "{s}");
        assert!(s.contains("damping.time_constant = 1e-300"), "{s}");
        assert_eq!(case_key(Param::Dt), "time.dt");
    }
}
