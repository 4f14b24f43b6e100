//! The fingerprint a checkpoint carries of the parameters it was written with: a run
//! resumes only under the same bits of every parameter.

use crate::boundary::mirror::{Plane, MAX_PLANES};
use crate::boundary::motion::{AfterMotion, Motion, MAX_MOTIONS};
use crate::digest::Fnv1a;
use crate::linalg::cg::Preconditioner;
use crate::models::collision::WallContact;
use crate::models::gradient::GradientVariant;
use crate::models::laplacian::WallCondition;
use crate::params::Params;
use crate::pressure::source::{DensityWeight, PpeSource, DEFAULT_GAMMA};

impl Params {
    /// FNV-1a over the bits of every field (each float's bits, each choice's variant
    /// number and its values): two parameter sets that differ in any bit differ here
    /// (up to hash collisions). A checkpoint carries it. The fields are destructured
    /// without `..`, so a field added to `Params` does not compile until it is hashed.
    pub fn fingerprint(&self) -> u64 {
        let Params {
            l0,
            re_small_ratio,
            re_large_ratio,
            skin_ratio,
            density,
            viscosity,
            gravity,
            beta,
            surface_count_ratio,
            spray_count,
            surface_scan,
            gc_surface,
            stabilization,
            density_interior,
            wall_divergence_normal,
            higher_order_laplacian,
            dt,
            courant_max,
            adaptive_dt,
            cg_tolerance,
            cg_max_iterations,
            preconditioner,
            source,
            clamp_negative_pressure,
            gradient,
            gradient_correction,
            wall_pressure,
            damping,
            wall,
            smagorinsky,
            collision,
            domain_min,
            domain_max,
            depth,
            motions,
            planes,
        } = *self;
        let mut h = Fnv1a::default();
        let first = [
            l0,
            re_small_ratio,
            re_large_ratio,
            skin_ratio,
            density,
            viscosity,
        ];
        for x in first.into_iter().chain([gravity[0], gravity[1], beta]) {
            h.float(x);
        }
        option(&mut h, surface_count_ratio.map(|r| [r]));
        for x in [dt, courant_max, cg_tolerance, eq12_relaxation(source)] {
            h.float(x);
        }
        h.word(
            u64::from(adaptive_dt)
                | u64::from(clamp_negative_pressure) << 1
                | u64::from(gradient_correction) << 2
                | u64::from(wall_pressure.from_fluid()) << 3,
        );
        h.word(cg_max_iterations as u64);
        h.word(u64::from(preconditioner == Preconditioner::Deflation));
        source_words(&mut h, source);
        h.word(u64::from(gradient == GradientVariant::KoshizukaOka));
        h.word(u64::from(wall == WallCondition::FreeSlip));
        option(&mut h, collision.map(|c| [c.distance_ratio, c.restitution]));
        // Each switch below hashes its tag word (and value) only when it is on, so the
        // fingerprints of runs without it are those of a core without it: a wall
        // distance equal to the fluid one, contact pair by pair, laminar runs, a fixed
        // gamma, no spray test.
        let wall_distance = collision.filter(|c| c.wall_distance_ratio != c.distance_ratio);
        tagged(&mut h, 4, wall_distance.map(|c| c.wall_distance_ratio));
        flag(
            &mut h,
            8,
            collision.is_some_and(|c| c.wall_contact == WallContact::Normal),
        );
        option(&mut h, damping.map(|d| [d.until, d.time_constant]));
        tagged(&mut h, 5, smagorinsky);
        tagged(&mut h, 6, relaxation_time(source));
        if let Some(c) = spray_count {
            h.word(7);
            h.word(u64::from(c));
        }
        flag(&mut h, 11, gc_surface);
        flag(&mut h, 14, density_interior);
        flag(&mut h, 15, wall_divergence_normal);
        flag(&mut h, 16, higher_order_laplacian);
        tagged(&mut h, 13, stabilization);
        tagged(&mut h, 10, surface_scan);
        for x in [domain_min[0], domain_min[1], domain_max[0], domain_max[1]] {
            h.float(x);
        }
        boundaries(&mut h, &motions, &planes);
        // A 2D run hashes no depth word, so 2D fingerprints are those of a 2D-only core.
        if let Some(z) = depth {
            h.word(3);
            h.float(z[0]);
            h.float(z[1]);
        }
        h.0
    }
}

/// The gate motions and mirror planes of [`Params::fingerprint`], in order.
fn boundaries(
    h: &mut Fnv1a,
    motions: &[Option<Motion>; MAX_MOTIONS],
    planes: &[Option<Plane>; MAX_PLANES],
) {
    for &m in motions {
        option(h, m.map(|m| [m.start, m.end, m.velocity[0], m.velocity[1]]));
        h.word(match m.map(|m| m.after) {
            None => 0,
            Some(AfterMotion::Hold) => 1,
            Some(AfterMotion::Remove) => 2,
        });
    }
    for &p in planes {
        option(
            h,
            p.map(|p| [p.a[0], p.a[1], p.b[0], p.b[1], p.normal[0], p.normal[1]]),
        );
        h.word(p.and_then(|p| p.motion).map_or(0, |k| k as u64 + 1));
        // Planes across the depth (3D only) add their words; 2D planes add none.
        if let Some(c) = p.and_then(|p| p.across) {
            h.float(c.z);
            h.float(c.normal_z);
        }
    }
}

/// The PPE source of [`Params::fingerprint`]: its variant, and `gamma`'s bits (the
/// default gamma's with a relaxation time, as when `gamma` stood beside it) or whether
/// ECS is on.
fn source_words(h: &mut Fnv1a, source: PpeSource) {
    match source {
        PpeSource::NumberDensity { .. } => h.word(0),
        PpeSource::Mixed { density } => {
            h.word(1);
            h.float(match density {
                DensityWeight::Gamma(gamma) => gamma,
                DensityWeight::RelaxationTime(_) => DEFAULT_GAMMA,
            });
        }
        PpeSource::HigherOrder { ecs } => h.word(2 + u64::from(ecs)),
    }
}

/// Eq. (12)'s relaxation, hashed where it stood as a field of `Params` beside the
/// source: 1 for the other sources, which never read it, so the fingerprints stay those
/// of that core.
fn eq12_relaxation(source: PpeSource) -> f64 {
    match source {
        PpeSource::NumberDensity { relaxation } => relaxation,
        _ => 1.0,
    }
}

/// The mixed source's relaxation time, hashed where it stood as a field of `Params`.
fn relaxation_time(source: PpeSource) -> Option<f64> {
    match source {
        PpeSource::Mixed {
            density: DensityWeight::RelaxationTime(t),
        } => Some(t),
        _ => None,
    }
}

/// Feeds the word `tag` and the bits of `x` when `x` is set, nothing otherwise.
fn tagged(h: &mut Fnv1a, tag: u64, x: Option<f64>) {
    if let Some(x) = x {
        h.word(tag);
        h.float(x);
    }
}

/// Feeds the word `tag` when `on`, nothing otherwise.
fn flag(h: &mut Fnv1a, tag: u64, on: bool) {
    if on {
        h.word(tag);
    }
}

/// Feeds `None` as the word 0, `Some(values)` as 1 and the values' bits.
fn option<const N: usize>(h: &mut Fnv1a, values: Option<[f64; N]>) {
    match values {
        None => h.word(0),
        Some(v) => {
            h.word(1);
            for x in v {
                h.float(x);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::models::collision::WallContact;
    use crate::params::{Damping, Params};
    use crate::pressure::source::{DensityWeight, PpeSource};

    /// The water defaults, and the same with every optional switch set.
    fn both() -> [Params; 2] {
        let plain = Params::water(0.01, 1e-3, [0.0, 0.0], [1.0, 1.0]);
        let mut all = plain;
        all.gc_surface = true;
        all.density_interior = true;
        all.wall_divergence_normal = true;
        all.higher_order_laplacian = true;
        all.stabilization = Some(0.9);
        all.surface_scan = Some(1.0);
        all.smagorinsky = Some(0.12);
        all.source = PpeSource::Mixed {
            density: DensityWeight::RelaxationTime(0.04),
        };
        all.spray_count = Some(3);
        all.surface_count_ratio = Some(0.85);
        all.damping = Some(Damping {
            until: 0.5,
            time_constant: 0.025,
        });
        if let Some(c) = all.collision.as_mut() {
            c.wall_distance_ratio = 0.85;
            c.wall_contact = WallContact::Normal;
        }
        all.depth = Some([0.0, 0.3]);
        [plain, all]
    }

    #[test]
    fn the_fingerprints_of_recorded_checkpoints_do_not_change() {
        let [plain, all] = both();
        let mut hs = all;
        hs.source = PpeSource::HigherOrder { ecs: true };
        let mut eq12 = hs;
        eq12.source = PpeSource::NumberDensity { relaxation: 0.5 };
        // Computed by the core in which the relaxation of eq. (12) and the relaxation
        // time were fields of `Params` beside the source.
        assert_eq!(
            [plain, all, hs, eq12].map(|p| p.fingerprint()),
            [
                957_471_408_919_828_406,
                16_028_867_603_625_455_023,
                14_522_009_116_564_596_923,
                9_046_147_304_687_691_180
            ],
            "a change of the fingerprint refuses every checkpoint written before it"
        );
    }
}
