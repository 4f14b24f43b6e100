//! The core's floating-point type, [`Real`]: `f64`, or `f32` with the `f32` feature
//! (for the single-precision FPU of a Cortex-M4F), one code path for both. Every
//! function of it the core calls goes through here to `libm`'s routine of that
//! precision, never to the platform's, so each precision gives the same bits on every
//! target.

/// The floating-point type of every field, parameter and sum of the core.
#[cfg(not(feature = "f32"))]
pub type Real = f64;
/// The floating-point type of every field, parameter and sum of the core.
#[cfg(feature = "f32")]
pub type Real = f32;

/// The constants of [`Real`] (`PI`, ...).
#[cfg(feature = "f32")]
pub use core::f32::consts;
/// The constants of [`Real`] (`PI`, ...).
#[cfg(not(feature = "f32"))]
pub use core::f64::consts;

/// The default relative residual of the PPE's CG (`solver.cg_tolerance`): `1e-9` in
/// `f64`; `1e-7` in `f32` (unit round-off `6e-8`), where the deflated CG projects its
/// residual back onto the coarse space every iteration (`linalg::cg`). Measured: the
/// golden, board, dry and still cases converge at `1e-7`, all but the still one (not
/// tried) at `1e-8` too; at `1e-5` the `f32` dry dam break had 1.05 % of its interior
/// at `P = 0` against 1.02 % in `f64`, at `1e-7` 0.99 %.
#[cfg(not(feature = "f32"))]
pub const DEFAULT_CG_TOLERANCE: Real = 1.0e-9;
/// The default relative residual of the PPE's CG (`solver.cg_tolerance`): `1e-9` in
/// `f64`; `1e-7` in `f32` (unit round-off `6e-8`), where the deflated CG projects its
/// residual back onto the coarse space every iteration (`linalg::cg`). Measured: the
/// golden, board, dry and still cases converge at `1e-7`, all but the still one (not
/// tried) at `1e-8` too; at `1e-5` the `f32` dry dam break had 1.05 % of its interior
/// at `P = 0` against 1.02 % in `f64`, at `1e-7` 0.99 %.
#[cfg(feature = "f32")]
pub const DEFAULT_CG_TOLERANCE: Real = 1.0e-7;

/// A relative slack `s` for comparisons that must forgive rounding (`x <= limit (1 +
/// s)`): `s` itself in `f64`, at least `1e-6` (about eight units of round-off) in `f32`,
/// where a slack of `1e-9` or `1e-12` would round away to nothing.
pub const fn slack(s: f64) -> Real {
    #[cfg(not(feature = "f32"))]
    return s;
    #[cfg(feature = "f32")]
    return if s < 1e-6 { 1e-6 } else { s as f32 };
}

/// Declares each function once for both precisions: `libm`'s `f64` routine, or its `f32`
/// one (the same name with an `f` suffix).
macro_rules! unary {
    ($($name:ident / $single:ident: $what:literal),* $(,)?) => {
        $(
            #[doc = $what]
            #[inline]
            pub fn $name(x: Real) -> Real {
                #[cfg(not(feature = "f32"))]
                return libm::$name(x);
                #[cfg(feature = "f32")]
                return libm::$single(x);
            }
        )*
    };
}

unary!(
    sqrt / sqrtf: "The square root (`libm`, correctly rounded).",
    fabs / fabsf: "The absolute value (`libm`).",
    floor / floorf: "The largest integer not above `x` (`libm`).",
    ceil / ceilf: "The smallest integer not below `x` (`libm`).",
    round / roundf: "`x` rounded half away from zero (`libm`).",
    exp / expf: "`e^x` (`libm`).",
);

/// `sqrt(x^2 + y^2)` without overflow (`libm`).
#[inline]
pub fn hypot(x: Real, y: Real) -> Real {
    #[cfg(not(feature = "f32"))]
    return libm::hypot(x, y);
    #[cfg(feature = "f32")]
    return libm::hypotf(x, y);
}

/// The bits of `x` as a word of a digest or a checkpoint (an `f32`'s in the low half).
#[inline]
pub fn to_word(x: Real) -> u64 {
    #[cfg(not(feature = "f32"))]
    return x.to_bits();
    #[cfg(feature = "f32")]
    return u64::from(x.to_bits());
}

/// The [`Real`] whose bits [`to_word`] wrote, or `None` for a word no `Real` writes.
#[inline]
pub fn from_word(w: u64) -> Option<Real> {
    #[cfg(not(feature = "f32"))]
    return Some(Real::from_bits(w));
    #[cfg(feature = "f32")]
    return u32::try_from(w).ok().map(Real::from_bits);
}
