//! The Laplacian of the PPE, eq. (12): the weight of one pair of particles in its matrix.
//!
//! Eq. (9) (`2d / (lambda n0) w(r)`, the default) or the higher-order Laplacian of
//! Khayyer & Gotoh (2010) (`2d / (sum w_h r^2) re / r^3`,
//! [`crate::models::kernel::higher_order_weight`]), both at the PPE's radius. The matrix,
//! the Neumann walls' right-hand side and the mirror ghosts take the same weight, so the
//! matrix stays symmetric either way.

use crate::real::Real;
use crate::models::kernel::{higher_order_weight, weight, KernelConstants};

/// The PPE's pair weight `c w(r)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PpeLaplacian {
    /// The radius `re` of the PPE (m).
    pub re: Real,
    c: Real,
    higher_order: bool,
}

impl PpeLaplacian {
    /// The Laplacian of radius `k.re`: eq. (9), or with `higher_order` the higher-order
    /// one ([`KernelConstants::higher_order_coefficient`]).
    pub fn new(k: &KernelConstants, higher_order: bool) -> Self {
        let c = if higher_order {
            k.higher_order_coefficient()
        } else {
            k.laplacian_coefficient()
        };
        PpeLaplacian {
            re: k.re,
            c,
            higher_order,
        }
    }

    /// `c w(r)` of a pair at distance `r`: zero outside `(0, re)`.
    #[inline]
    pub fn at(&self, r: Real) -> Real {
        let w = if self.higher_order {
            higher_order_weight(r, self.re)
        } else {
            weight(r, self.re)
        };
        self.c * w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `sum_j c w(r_ij) (phi_j - phi_i)` at a lattice point of spacing `l0` for the field
    /// `phi = a x^2 + b y + z^2`, summed over the offsets themselves.
    fn lattice_laplacian<const D: usize>(lap: &PpeLaplacian, l0: Real) -> Real {
        let reach = crate::real::ceil(lap.re / l0) as i64;
        let depth = if D == 3 { reach } else { 0 };
        let phi = |x: Real, y: Real, z: Real| 1.5 * x * x + 0.7 * y + z * z;
        let (xi, yi, zi) = (0.3, -0.2, 0.1);
        let mut sum = 0.0;
        for k in -depth..=depth {
            for i in -reach..=reach {
                for j in -reach..=reach {
                    let d = [i as Real * l0, j as Real * l0, k as Real * l0];
                    let r = crate::real::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                    let dphi = phi(xi + d[0], yi + d[1], zi + d[2]) - phi(xi, yi, zi);
                    sum += lap.at(r) * dphi;
                }
            }
        }
        sum
    }

    #[test]
    fn both_laplacians_are_exact_for_a_quadratic_field_on_the_lattice() {
        let l0 = 0.01;
        for ratio in [2.1, 3.1, 4.0] {
            let k2 = KernelConstants::on_lattice::<2>(ratio * l0, l0);
            let k3 = KernelConstants::on_lattice::<3>(ratio * l0, l0);
            for higher in [false, true] {
                // 2D: lap phi = 3 (the z term is absent); 3D: 3 + 2.
                let l2 = lattice_laplacian::<2>(&PpeLaplacian::new(&k2, higher), l0);
                let l3 = lattice_laplacian::<3>(&PpeLaplacian::new(&k3, higher), l0);
                assert!(crate::real::fabs(l2 - 3.0) < 1e-9, "2D {ratio} {higher}: {l2}");
                assert!(crate::real::fabs(l3 - 5.0) < 1e-9, "3D {ratio} {higher}: {l3}");
            }
        }
    }

    #[test]
    fn the_higher_order_weight_falls_as_r_cubed_and_vanishes_outside() {
        let k = KernelConstants::on_lattice::<2>(0.04, 0.01);
        let lap = PpeLaplacian::new(&k, true);
        let ratio = lap.at(0.01) / lap.at(0.02);
        assert!(crate::real::fabs(ratio - 8.0) < 1e-12, "{ratio}");
        assert_eq!(lap.at(0.04), 0.0);
        assert_eq!(lap.at(0.0), 0.0);
        // Khayyer & Gotoh's 2D constant 3 / n0 reads the quadratic 1.68x too high here.
        let published = 3.0 / k.n0 * (lap.at(0.01) / lap.c);
        assert!(crate::real::fabs(published / lap.at(0.01) - 1.0) > 0.5);
    }
}
