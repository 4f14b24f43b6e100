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
use crate::pressure::source::PpeSource;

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
            source_relaxation,
            source,
            clamp_negative_pressure,
            gradient,
            gradient_correction,
            wall_pressure,
            damping,
            wall,
            smagorinsky,
            density_relaxation_time,
            collision,
            domain_min,
            domain_max,
            depth,
            motions,
            planes,
        } = *self;
        let mut h = Fnv1a::default();
        for x in [
            l0,
            re_small_ratio,
            re_large_ratio,
            skin_ratio,
            density,
            viscosity,
        ] {
            h.float(x);
        }
        for x in [gravity[0], gravity[1], beta] {
            h.float(x);
        }
        option(&mut h, surface_count_ratio.map(|r| [r]));
        for x in [dt, courant_max, cg_tolerance, source_relaxation] {
            h.float(x);
        }
        h.word(
            u64::from(adaptive_dt)
                | u64::from(clamp_negative_pressure) << 1
                | u64::from(gradient_correction) << 2
                | u64::from(wall_pressure.from_fluid()) << 3,
        );
        h.word(cg_max_iterations as u64);
        h.word(match preconditioner {
            Preconditioner::Jacobi => 0,
            Preconditioner::Deflation => 1,
        });
        match source {
            PpeSource::NumberDensity => h.word(0),
            PpeSource::Mixed { gamma } => {
                h.word(1);
                h.float(gamma);
            }
            PpeSource::HigherOrder { ecs } => h.word(2 + u64::from(ecs)),
        }
        h.word(match gradient {
            GradientVariant::Plain => 0,
            GradientVariant::KoshizukaOka => 1,
        });
        h.word(match wall {
            WallCondition::NoSlip => 0,
            WallCondition::FreeSlip => 1,
        });
        option(&mut h, collision.map(|c| [c.distance_ratio, c.restitution]));
        // A wall distance equal to the fluid one hashes nothing, so such fingerprints
        // are those of a single collision distance.
        if let Some(c) = collision.filter(|c| c.wall_distance_ratio != c.distance_ratio) {
            h.word(4);
            h.float(c.wall_distance_ratio);
        }
        // Contact pair by pair, the published model, hashes no word.
        if collision.is_some_and(|c| c.wall_contact == WallContact::Normal) {
            h.word(8);
        }
        option(&mut h, damping.map(|d| [d.until, d.time_constant]));
        // Laminar runs hash no eddy-viscosity word, so their fingerprints are unchanged.
        if let Some(cs) = smagorinsky {
            h.word(5);
            h.float(cs);
        }
        // Likewise a fixed gamma hashes no relaxation-time word.
        if let Some(t) = density_relaxation_time {
            h.word(6);
            h.float(t);
        }
        // And a run without the spray test hashes no spray word.
        if let Some(c) = spray_count {
            h.word(7);
            h.word(u64::from(c));
        }
        if gc_surface {
            h.word(11);
        }
        if density_interior {
            h.word(14);
        }
        if wall_divergence_normal {
            h.word(15);
        }
        if higher_order_laplacian {
            h.word(16);
        }
        if let Some(s) = stabilization {
            h.word(13);
            h.float(s);
        }
        if let Some(h_scan) = surface_scan {
            h.word(10);
            h.float(h_scan);
        }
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
