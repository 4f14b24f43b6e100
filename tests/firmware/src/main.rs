//! # mps-firmware: the golden case on a Cortex-M4
//!
//! Runs `mps_golden_case::run` and `mps_golden_case::three_d::run` (the same code as the
//! host test `tests/tests/integration/golden.rs`) inside static arenas on an emulated
//! Cortex-M4 (qemu `-machine mps2-an386`), prints each digest, the static memory and a
//! `N passed, N failed` line, and exits through semihosting with code 0 when both
//! digests equal their golden values, non-zero otherwise (also on an error or a panic).
//!
//! The Cortex-M4's FPU is single precision only, so every `f64` operation here is a
//! software routine of compiler-builtins: this checks that the core's results do not
//! depend on the hardware that computes them.
#![no_std]
#![no_main]

use core::fmt::{self, Write as _};

use cortex_m_rt::entry;
use heapless::String;
use mps_golden_case as golden;
use semihosting::io::Write as _;
use static_cell::ConstStaticCell;

/// The `f64` arena. Zero-initialised, so it lives in `.bss` (no flash image), and a
/// `ConstStaticCell` hands out its `&'static mut` once, safely (`take` panics on a
/// second call) instead of a `static mut`.
static F64S: ConstStaticCell<[f64; golden::F64_WORDS]> =
    ConstStaticCell::new([0.0; golden::F64_WORDS]);
/// The `u32` arena (see [`F64S`]).
static U32S: ConstStaticCell<[u32; golden::U32_WORDS]> =
    ConstStaticCell::new([0; golden::U32_WORDS]);
/// The `f64` arena of the 3D case.
static F64S_3D: ConstStaticCell<[f64; golden::three_d::F64_WORDS]> =
    ConstStaticCell::new([0.0; golden::three_d::F64_WORDS]);
/// The `u32` arena of the 3D case.
static U32S_3D: ConstStaticCell<[u32; golden::three_d::U32_WORDS]> =
    ConstStaticCell::new([0; golden::three_d::U32_WORDS]);

// Section bounds defined by cortex-m-rt's `link.x`. Only their addresses are taken
// (`&raw const`, safe since Rust 1.82); they are never read.
extern "C" {
    static __sbss: u32;
    static __ebss: u32;
    static __sdata: u32;
    static __edata: u32;
}

/// One output line. heapless, because there is no allocator: the line is formatted into
/// a fixed-capacity string (overflow is an `Err`, not a heap allocation or a panic) and
/// then written with a single semihosting call.
type Line = String<256>;

/// Formats and writes one line to the host's stdout.
fn say(args: fmt::Arguments<'_>) {
    let mut line = Line::new();
    if line.write_fmt(args).is_err() {
        // Keep what fitted and say so; output must never stop the run.
        line.truncate(line.capacity() - 16);
        let _ = line.push_str(" [truncated]");
    }
    let _ = line.push('\n');
    if let Ok(mut out) = semihosting::io::stdout() {
        let _ = out.write_all(line.as_bytes());
    }
}

macro_rules! say {
    ($($arg:tt)*) => { say(format_args!($($arg)*)) };
}

/// Bytes between two linker symbols.
fn span(start: *const u32, end: *const u32) -> usize {
    end as usize - start as usize
}

/// Prints a case's digest against its golden value; whether they match.
fn check(name: &str, result: Result<u64, mps_nostd::Error>, golden: u64) -> bool {
    match result {
        Ok(digest) => {
            say!("{}: digest {:016x}, golden {:016x}", name, digest, golden);
            digest == golden
        }
        Err(e) => {
            say!("{}: error: {}", name, e);
            false
        }
    }
}

#[entry]
fn main() -> ! {
    let (capacity, capacity_3d) = (golden::capacity(), golden::three_d::capacity());
    say!(
        "mps golden case on Cortex-M4: {} particles, {} steps, {:?}",
        golden::particles(),
        golden::STEPS,
        capacity
    );
    say!(
        "3D golden case: {} particles, {} steps, {:?}",
        golden::three_d::particles(),
        golden::three_d::STEPS,
        capacity_3d
    );
    say!(
        "arenas: {} + {} bytes (Capacity::bytes)",
        capacity.bytes(),
        capacity_3d.bytes()
    );
    say!(
        "static memory: .bss {} bytes, .data {} bytes",
        span(&raw const __sbss, &raw const __ebss),
        span(&raw const __sdata, &raw const __edata)
    );

    let run_2d = golden::run(F64S.take(), U32S.take());
    let ok_2d = check("2D", run_2d, golden::GOLDEN_DIGEST);
    let run_3d = golden::three_d::run(F64S_3D.take(), U32S_3D.take());
    let ok_3d = check("3D", run_3d, golden::three_d::GOLDEN_DIGEST);
    let passed = usize::from(ok_2d) + usize::from(ok_3d);
    say!("{} passed, {} failed", passed, 2 - passed);
    semihosting::process::exit(if passed == 2 { 0 } else { 1 })
}

/// Prints the panic and exits non-zero, so a test run under qemu fails instead of
/// hanging.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    say!("panic: {}", info);
    say!("0 passed, 1 failed");
    semihosting::process::exit(101)
}
