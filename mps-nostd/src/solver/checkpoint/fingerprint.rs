//! The fingerprint a checkpoint carries of the parameters it was written with: a run
//! resumes only under the same bits of every parameter.
//!
//! Every parameter type feeds itself (`Feed`): a struct its fields in declaration
//! order, each destructured without `..` (a field added does not compile until it is
//! fed); an enum the index of its variant, then the variant's fields; an option 0 or 1,
//! then its value; a float its bits (so `-0.0` and `0.0` differ, as they should here).
//! A new option is one field and, for a new type, one impl here; the format's
//! [`super::VERSION`] is raised with any change of what is fed.

use crate::boundary::mirror::{Across, Plane};
use crate::boundary::motion::{AfterMotion, Motion};
use crate::digest::Fnv1a;
use crate::linalg::cg::Preconditioner;
use crate::models::collision::{Collision, WallContact};
use crate::models::gradient::GradientVariant;
use crate::models::laplacian::WallCondition;
use crate::params::{Damping, Params};
use crate::pressure::source::{DensityWeight, PpeSource};
use crate::pressure::walls::WallPressure;
use crate::real::Real;

impl Params {
    /// FNV-1a over every field, each parameter type feeding its own words in field
    /// order (a struct's fields, an enum's variant index and fields, an option's 0 or 1
    /// and value, a float's bits): two parameter sets that differ in any bit differ here
    /// (up to hash collisions). A checkpoint carries it.
    pub fn fingerprint(&self) -> u64 {
        let mut h = Fnv1a::default();
        self.feed(&mut h);
        h.0
    }
}

/// A parameter type as the fingerprint reads it (see the module notes).
trait Feed {
    /// Feeds the value's words to `h`.
    fn feed(&self, h: &mut Fnv1a);
}

impl Feed for Real {
    fn feed(&self, h: &mut Fnv1a) {
        h.float(*self);
    }
}

impl Feed for bool {
    fn feed(&self, h: &mut Fnv1a) {
        h.word(u64::from(*self));
    }
}

impl Feed for u32 {
    fn feed(&self, h: &mut Fnv1a) {
        h.word(u64::from(*self));
    }
}

impl Feed for usize {
    fn feed(&self, h: &mut Fnv1a) {
        h.word(*self as u64);
    }
}

impl<T: Feed> Feed for Option<T> {
    fn feed(&self, h: &mut Fnv1a) {
        match self {
            None => h.word(0),
            Some(v) => {
                h.word(1);
                v.feed(h);
            }
        }
    }
}

impl<T: Feed, const N: usize> Feed for [T; N] {
    fn feed(&self, h: &mut Fnv1a) {
        for v in self {
            v.feed(h);
        }
    }
}

/// The enums without fields: the index of the variant, by an exhaustive match (a
/// variant added does not compile until it has its index).
macro_rules! feed_variants {
    ($($t:ident { $($v:ident = $k:literal),+ $(,)? })+) => {
        $(impl Feed for $t {
            fn feed(&self, h: &mut Fnv1a) {
                h.word(match self {
                    $($t::$v => $k,)+
                });
            }
        })+
    };
}

feed_variants! {
    GradientVariant { Plain = 0, KoshizukaOka = 1 }
    WallCondition { NoSlip = 0, FreeSlip = 1 }
    WallContact { Pairs = 0, Normal = 1 }
    WallPressure { Solved = 0, Extrapolated = 1 }
    Preconditioner { Jacobi = 0, Deflation = 1 }
    AfterMotion { Hold = 0, Remove = 1 }
}

impl Feed for PpeSource {
    fn feed(&self, h: &mut Fnv1a) {
        match *self {
            PpeSource::NumberDensity { relaxation } => {
                h.word(0);
                relaxation.feed(h);
            }
            PpeSource::Mixed { density } => {
                h.word(1);
                density.feed(h);
            }
            PpeSource::HigherOrder { ecs } => {
                h.word(2);
                ecs.feed(h);
            }
        }
    }
}

impl Feed for DensityWeight {
    fn feed(&self, h: &mut Fnv1a) {
        let (index, value) = match *self {
            DensityWeight::Gamma(gamma) => (0, gamma),
            DensityWeight::RelaxationTime(t) => (1, t),
        };
        h.word(index);
        value.feed(h);
    }
}

/// The structs: each field in declaration order, the struct destructured whole (a field
/// added does not compile until it is listed).
macro_rules! feed_structs {
    ($($t:ident { $($f:ident),+ $(,)? })+) => {
        $(impl Feed for $t {
            fn feed(&self, h: &mut Fnv1a) {
                let $t { $($f),+ } = self;
                $($f.feed(h);)+
            }
        })+
    };
}

feed_structs! {
    Collision { distance_ratio, wall_distance_ratio, wall_contact, restitution }
    Damping { until, time_constant }
    Motion { start, end, velocity, after }
    Plane { a, b, normal, motion, across }
    Across { z, normal_z }
    Params {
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
        wall_divergence_push_only,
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
    }
}

#[cfg(test)]
mod tests {
    use crate::boundary::motion::{AfterMotion, Motion};
    use crate::models::collision::WallContact;
    use crate::models::laplacian::WallCondition;
    use crate::params::{Damping, Params};
    use crate::pressure::source::{DensityWeight, PpeSource};
    use crate::real::Real;

    /// The water defaults, and the same with every optional switch set.
    fn both() -> [Params; 2] {
        let plain = Params::water(0.01, 1e-3, [0.0, 0.0], [1.0, 1.0]);
        let mut all = plain;
        all.gc_surface = true;
        all.density_interior = true;
        all.wall_divergence_normal = true;
        all.wall_divergence_push_only = true;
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

    /// What a change is and what it does to a parameter set.
    type Change = (&'static str, fn(&mut Params));

    #[test]
    fn every_kind_of_field_moves_the_fingerprint() {
        let [plain, all] = both();
        assert_ne!(plain.fingerprint(), all.fingerprint());
        let changes: [Change; 13] = [
            ("a float by its last bit", |p| {
                p.l0 = Real::from_bits(p.l0.to_bits() + 1)
            }),
            ("the sign of a zero", |p| p.gravity[0] = -0.0),
            ("a switch", |p| p.gc_surface = !p.gc_surface),
            ("an option set", |p| p.stabilization = None),
            ("a count", |p| p.cg_max_iterations += 1),
            ("a choice", |p| p.wall = WallCondition::FreeSlip),
            ("the source's variant", |p| {
                p.source = PpeSource::HigherOrder { ecs: true }
            }),
            ("the source's weight", |p| {
                p.source = PpeSource::Mixed {
                    density: DensityWeight::RelaxationTime(0.05),
                }
            }),
            ("a field of a nested struct", |p| {
                if let Some(c) = p.collision.as_mut() {
                    c.restitution = 0.3;
                }
            }),
            ("a choice inside a nested struct", |p| {
                if let Some(c) = p.collision.as_mut() {
                    c.wall_contact = WallContact::Pairs;
                }
            }),
            ("the depth", |p| p.depth = None),
            ("the damping", |p| p.damping = None),
            ("a gate motion", |p| {
                p.motions[1] = Some(Motion {
                    start: 0.0,
                    end: 0.2,
                    velocity: [0.0, 1.5],
                    after: AfterMotion::Hold,
                })
            }),
        ];
        for (what, change) in changes {
            let mut p = all;
            change(&mut p);
            let zero = p.gravity[0].to_bits() != all.gravity[0].to_bits();
            assert!(p != all || zero, "{what}: the test changed nothing");
            assert_ne!(p.fingerprint(), all.fingerprint(), "{what}");
        }
    }

    #[test]
    fn the_fingerprints_of_recorded_checkpoints_do_not_change() {
        let [plain, all] = both();
        let mut hs = all;
        hs.source = PpeSource::HigherOrder { ecs: true };
        let mut eq12 = hs;
        eq12.source = PpeSource::NumberDensity { relaxation: 0.5 };
        // Format version 9 (each parameter type fed in field order, with
        // `wall_divergence_push_only`).
        assert_eq!(
            [plain, all, hs, eq12].map(|p| p.fingerprint()),
            [
                15_844_402_068_308_275_488,
                13_077_648_591_821_706_737,
                9_584_857_056_632_993_156,
                9_307_611_749_035_738_174
            ],
            "a change of the fingerprint refuses every checkpoint written before it: \
             raise the checkpoint version with it"
        );
    }
}
