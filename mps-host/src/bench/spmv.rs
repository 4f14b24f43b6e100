//! `mps bench --spmv`: how far the PPE solve is from the memory-bandwidth limit. One
//! product of the last step's matrix (the kernel of every CG iteration) is timed against
//! a streaming copy that moves the same bytes, on the same machine and thread.

use crate::case::Case;
use crate::run::Arenas;
use anyhow::{Context, Result};
use std::hint::black_box;
use std::time::Instant;

/// The product against the copy, at one resolution.
#[derive(Clone, Debug)]
pub struct SpmvRow {
    /// Spacing (m).
    pub l0: f64,
    /// Unknowns of the matrix.
    pub unknowns: usize,
    /// Stored off-diagonal entries (the upper triangle).
    pub stored: usize,
    /// Bytes one product moves: the diagonal, row starts, columns and values read once,
    /// `x` read, `y` read and written.
    pub bytes: usize,
    /// Microseconds per product.
    pub spmv_us: f64,
    /// Microseconds per copy of `bytes / 2` bytes (read and write: `bytes` of traffic).
    pub copy_us: f64,
}

impl SpmvRow {
    /// How many times slower the product is than the copy of its bytes.
    pub fn ratio(&self) -> f64 {
        self.spmv_us / self.copy_us
    }
}

/// Seconds of repeated work per timing.
const SPAN: f64 = 0.3;

/// Mean microseconds of `f` over repeats that fill [`SPAN`], after one untimed call.
fn time_us(mut f: impl FnMut()) -> f64 {
    f();
    let (mut reps, started) = (0u64, Instant::now());
    while started.elapsed().as_secs_f64() < SPAN {
        f();
        reps += 1;
    }
    1e6 * started.elapsed().as_secs_f64() / reps as f64
}

/// Runs `case` at `l0` for `warmup_steps` steps and times the product of the last
/// step's PPE matrix against a copy of the same bytes.
pub fn spmv_limit(case: &Case, l0: f64, warmup_steps: u64) -> Result<SpmvRow> {
    let mut c = case.clone();
    c.refine(l0)?;
    let mut arenas = Arenas::for_case(&c)?;
    let mut s = arenas.solver::<2>(&c)?;
    let mut last = None;
    for _ in 0..warmup_steps.max(1) {
        last = Some(s.step()?);
    }
    let st = last.context("no step")?;
    let m = st.unknowns + st.pinned;
    let a = s.last_matrix(m).context("no matrix of the last step")?;
    let stored = a.stored();
    let bytes = 8 * m + 4 * (m + 1) + 12 * stored + 8 * m + 16 * m;
    let x: Vec<f64> = (0..m).map(|k| 1.0 + (k % 7) as f64).collect();
    let mut y = vec![0.0; m];
    let spmv_us = time_us(|| {
        a.apply(black_box(&x), &mut y);
        black_box(&y);
    });
    let src = vec![1u8; bytes / 2];
    let mut dst = vec![0u8; bytes / 2];
    let copy_us = time_us(|| {
        dst.copy_from_slice(black_box(&src));
        black_box(&dst);
    });
    Ok(SpmvRow {
        l0,
        unknowns: m,
        stored,
        bytes,
        spmv_us,
        copy_us,
    })
}

/// Prints [`SpmvRow`]s as Markdown.
pub fn print_table(rows: &[SpmvRow]) {
    println!("| l0 | unknowns | stored entries | bytes/product | SpMV us | copy us | SpMV GB/s | copy GB/s | ratio |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let gbs = |us: f64| r.bytes as f64 / (us * 1e3);
        println!(
            "| {} | {} | {} | {} | {:.1} | {:.1} | {:.2} | {:.2} | {:.2} |",
            r.l0,
            r.unknowns,
            r.stored,
            r.bytes,
            r.spmv_us,
            r.copy_us,
            gbs(r.spmv_us),
            gbs(r.copy_us),
            r.ratio()
        );
    }
}
