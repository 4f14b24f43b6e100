//! The MPS kernel, eq. (3), and the lattice constants `n0` (eq. 5) and `lambda` (eq. 10).

use crate::real::Real;
/// Kernel of eq. (3): `w(r) = re/r - 1` for `0 < r < re`, zero otherwise.
///
/// `w(0)` is infinite in the paper; a particle never interacts with itself (the sums of
/// eqs. 4, 5 and 9 run over `j != i`), and two distinct particles at exactly the same
/// place are given weight 0 here so that a degenerate input cannot produce infinities.
#[inline]
pub fn weight(r: Real, re: Real) -> Real {
    if r > 0.0 && r < re {
        re / r - 1.0
    } else {
        0.0
    }
}

/// The higher-order Laplacian's weight `re / r^3` for `0 < r < re`, zero otherwise:
/// the `r^-3` kernel of Khayyer & Gotoh (2010), whose eq. (9)-like sum
/// `sum_j (phi_j - phi_i) re / r_ij^3` is their higher-order Laplacian up to its constant
/// ([`KernelConstants::higher_order_coefficient`]).
#[inline]
pub fn higher_order_weight(r: Real, re: Real) -> Real {
    if r > 0.0 && r < re {
        re / (r * r * r)
    } else {
        0.0
    }
}

/// Constants of one kernel radius, computed on the initial square (2D) or cubic (3D)
/// lattice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelConstants {
    /// Number of space dimensions `d` of eqs. (4) and (9).
    pub dimension: Real,
    /// Kernel radius `re` (m).
    pub re: Real,
    /// Initial particle number density `n0`: eq. (5) at a fully surrounded lattice point.
    pub n0: Real,
    /// `lambda` of eq. (10) on the same lattice (m^2).
    pub lambda: Real,
    /// Number of lattice neighbours strictly within `re` (`N0`; 12 at 2.1 l0 in 2D, 32
    /// in 3D).
    pub count0: u32,
    /// `sum_j w_h(r_j) r_j^2` over the same lattice, with the higher-order weight
    /// [`higher_order_weight`] (m^2 / m^2 = `sum_j re / r_j`).
    pub higher_order_r2: Real,
}

/// The kernel weight, `w r^2` and `w_h r^2` of the lattice offset `(i, j, k) l0`, with
/// whether it lies strictly within `re`.
fn lattice_term(ijk: [i64; 3], re: Real, l0: Real) -> (Real, Real, Real, bool) {
    let d = ijk.map(|c| c as Real * l0);
    let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let r = crate::real::sqrt(r2);
    let w = weight(r, re);
    (w, w * r2, higher_order_weight(r, re) * r2, r2 < re * re)
}

impl KernelConstants {
    /// `n0` and `lambda` for radius `re` on a square (`D` = 2) or cubic (`D` = 3) lattice
    /// of spacing `l0`, evaluated around a particle whose neighbourhood is completely
    /// filled (eqs. 5 and 10).
    ///
    /// The sums run in a fixed order over the lattice offsets (z outermost, then x,
    /// then y), so the constants are the same bits on every target.
    pub fn on_lattice<const D: usize>(re: Real, l0: Real) -> Self {
        let reach = crate::real::ceil(re / l0) as i64;
        let depth = if D == 3 { reach } else { 0 };
        let mut n0 = 0.0;
        let mut wr2 = 0.0;
        let mut count0 = 0;
        let mut higher_r2 = 0.0;
        for k in -depth..=depth {
            for i in -reach..=reach {
                for j in -reach..=reach {
                    if i == 0 && j == 0 && k == 0 {
                        continue;
                    }
                    let (w, w_r2, wh_r2, inside) = lattice_term([i, j, k], re, l0);
                    count0 += u32::from(inside);
                    higher_r2 += wh_r2;
                    n0 += w;
                    wr2 += w_r2;
                }
            }
        }
        let lambda = if n0 > 0.0 { wr2 / n0 } else { 0.0 };
        KernelConstants {
            dimension: D as Real,
            re,
            n0,
            lambda,
            count0,
            higher_order_r2: higher_r2,
        }
    }

    /// Coefficient `2d / (lambda n0)` of the Laplacian model, eq. (9), with `n0` in
    /// place of `n_i` so that the PPE matrix is symmetric.
    pub fn laplacian_coefficient(&self) -> Real {
        2.0 * self.dimension / (self.lambda * self.n0)
    }

    /// Coefficient `2d / sum_j w_h r_j^2` of the higher-order Laplacian
    /// `<lap phi>_i = c sum_j (phi_j - phi_i) w_h(r_ij)` (weight [`higher_order_weight`]):
    /// exact for a quadratic field on the lattice, as eq. (9) with `lambda` is. Khayyer &
    /// Gotoh (2010) write the 2D form as `(1 / n0) sum_j phi_ij 3 re / r_ij^3`, whose
    /// constant reads the Laplacian of `r^2` as 6 instead of 4 in the continuum limit
    /// (1.68x on the lattice at 4 l0); their 3D form `2 re / r^3` is consistent. This
    /// coefficient makes both consistent on the lattice.
    pub fn higher_order_coefficient(&self) -> Real {
        if self.higher_order_r2 > 0.0 {
            2.0 * self.dimension / self.higher_order_r2
        } else {
            0.0
        }
    }

    /// Coefficient `d / n0` of the gradient model, eq. (4).
    pub fn gradient_coefficient(&self) -> Real {
        self.dimension / self.n0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_is_zero_outside_and_positive_inside() {
        assert_eq!(weight(2.0, 2.0), 0.0);
        assert_eq!(weight(3.0, 2.0), 0.0);
        assert_eq!(weight(0.0, 2.0), 0.0);
        assert_eq!(weight(1.0, 2.0), 1.0);
    }

    #[test]
    fn lattice_constants_by_hand_for_re_2_1() {
        // re = 2.1 l0 reaches the 4 nearest (r=1), 4 diagonal (r=sqrt2), 4 at r=2.
        let l0 = 1.0;
        let k = KernelConstants::on_lattice::<2>(2.1, l0);
        let s2 = crate::real::sqrt(2.0);
        let n0 = 4.0 * (2.1 - 1.0) + 4.0 * (2.1 / s2 - 1.0) + 4.0 * (2.1 / 2.0 - 1.0);
        assert!(crate::real::fabs(k.n0 - n0) < 1e-12, "{} vs {}", k.n0, n0);
        let wr2 = 4.0 * (2.1 - 1.0) + 4.0 * 2.0 * (2.1 / s2 - 1.0) + 16.0 * (2.1 / 2.0 - 1.0);
        assert!(crate::real::fabs(k.lambda - wr2 / n0) < 1e-12);
        assert_eq!(k.count0, 12);
        // re = 4 l0: the offsets with 0 < i^2 + j^2 < 16.
        assert_eq!(KernelConstants::on_lattice::<2>(4.0, l0).count0, 44);
    }

    #[test]
    fn lambda_scales_with_l0_squared() {
        let a = KernelConstants::on_lattice::<2>(4.0, 1.0);
        let b = KernelConstants::on_lattice::<2>(0.04, 0.01);
        assert!(crate::real::fabs(a.n0 - b.n0) < 1e-9);
        assert!(crate::real::fabs(a.lambda * 1e-4 - b.lambda) < 1e-12);
    }
}
