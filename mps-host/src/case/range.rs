//! The range check every case key goes through, and the number format of its messages.

use anyhow::{bail, Result};

/// The lower end of an allowed range.
#[derive(Clone, Copy, Debug)]
pub enum Lower {
    /// `value >= min`.
    AtLeast(f64),
    /// `value > 0`.
    Positive,
}

/// The slack of a range check: a bound computed in floating point (`tank_width -
/// width`) may land a rounding below the value a user wrote to meet it exactly.
pub fn slack(bound: f64) -> f64 {
    1e-9 * bound.abs().max(1e-300)
}

/// `Ok` when `value` lies in the range from `lower` to `max` (inclusive, to a relative
/// 1e-9 of each bound); otherwise an error naming `key`, the value and the range, in
/// readable numbers ([`num`]). NaN is never in range.
pub fn check(key: &str, value: f64, lower: Lower, max: f64) -> Result<()> {
    let below_max = value <= max + slack(max);
    let ok = match lower {
        Lower::AtLeast(min) => value >= min - slack(min) && below_max,
        Lower::Positive => value > 0.0 && below_max,
    };
    if ok {
        return Ok(());
    }
    let (v, hi) = (num(value), num(max));
    match lower {
        Lower::AtLeast(min) => {
            bail!(
                "`{key}` = {v} is out of range: allowed [{}, {hi}]",
                num(min)
            )
        }
        Lower::Positive => bail!("`{key}` = {v} is out of range: must be > 0 and <= {hi}"),
    }
}

/// `v` in at most 6 significant digits, without trailing zeros: `0.45` for
/// 0.44999999999999996, `1e300`, `-2.5e-7`, `NaN`.
pub fn num(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).clamp(0, 9) as usize;
        let s = format!("{v:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.')
        } else {
            &s
        };
        s.to_string()
    } else {
        let s = format!("{v:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        format!("{m}e{e}")
    }
}

/// [`check`] of `[min, max]`.
pub fn within(key: &str, value: f64, min: f64, max: f64) -> Result<()> {
    check(key, value, Lower::AtLeast(min), max)
}

/// [`check`] of `(0, max]`.
pub fn positive(key: &str, value: f64, max: f64) -> Result<()> {
    check(key, value, Lower::Positive, max)
}
