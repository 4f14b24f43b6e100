//! Stoker's (1957) shallow-water dam break onto a wet bed: the analytic state behind
//! the bore, what the bore detection of a run and its comparison both read.

/// Stoker's (1957) shallow-water dam break onto a wet bed: the state behind the bore.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stoker {
    /// Depth between the rarefaction and the bore (m).
    pub h_mid: f64,
    /// Velocity there (m/s).
    pub u_mid: f64,
    /// Speed of the bore (m/s).
    pub bore_speed: f64,
}

/// Stoker's solution for an upstream depth `h_up` released onto a bed of depth `h_bed`
/// under gravity `g` (an infinitely long reservoir, instant release). The middle state
/// `(h_m, u_m)` is joined to the reservoir by a rarefaction, `u_m = 2 (sqrt(g h_up) -
/// sqrt(g h_m))`, and to the bed by a bore whose Rankine-Hugoniot conditions give
/// `S^2 = g h_m (h_m + h_bed) / (2 h_bed)` and `u_m = S (1 - h_bed / h_m)`. Eliminating
/// `u_m` leaves one equation in `h_m`, solved here by bisection on `(h_bed, h_up)`
/// (its left side falls monotonically from `2 (c_up - c_bed) > 0` to `< 0`).
pub fn stoker(h_up: f64, h_bed: f64, g: f64) -> Stoker {
    assert!(
        h_up > h_bed && h_bed > 0.0 && g > 0.0,
        "Stoker needs h_up > h_bed > 0"
    );
    let speed = |h: f64| (g * h * (h + h_bed) / (2.0 * h_bed)).sqrt();
    let f = |h: f64| 2.0 * ((g * h_up).sqrt() - (g * h).sqrt()) - speed(h) * (1.0 - h_bed / h);
    let (mut lo, mut hi) = (h_bed, h_up);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let h = 0.5 * (lo + hi);
    Stoker {
        h_mid: h,
        u_mid: 2.0 * ((g * h_up).sqrt() - (g * h).sqrt()),
        bore_speed: speed(h),
    }
}

impl Stoker {
    /// When the rarefaction, reflected from the back wall of a reservoir `length` long,
    /// reaches the bore (s after an instant release of depth `h_up` under gravity `g`):
    /// Stoker's bore runs at [`Stoker::bore_speed`] only until then. The reflected
    /// head leaves the wall at `length / c0` (`c0 = sqrt(g h_up)`) and moves along a
    /// forward characteristic of the incident solution, at `(4 c0 + x/t)/3` in the
    /// centred fan and `u_m + c_m` behind it, integrated in steps of 10 microseconds.
    pub fn reflection_meets_bore(&self, h_up: f64, length: f64, g: f64) -> f64 {
        let c0 = (g * h_up).sqrt();
        let cm = (g * self.h_mid).sqrt();
        let (mut x, mut t, dt) = (-length, length / c0, 1e-5);
        while x < self.bore_speed * t && t < 1e3 {
            let speed = if x < (self.u_mid - cm) * t {
                (4.0 * c0 + x / t) / 3.0
            } else {
                self.u_mid + cm
            };
            x += speed * dt;
            t += dt;
        }
        t
    }
}
