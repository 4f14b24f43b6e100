//! # mps-firmware: the golden case on a Cortex-M4
//!
//! Runs `mps_golden_case::run` and `mps_golden_case::three_d::run` (the same code as the
//! host test `tests/tests/integration/golden.rs`) inside static arenas on an emulated
//! Cortex-M4 (qemu `-machine mps2-an386`), prints each digest, its instructions per step
//! (the SysTick under qemu `-icount shift=0`), the static memory and a `N passed, N
//! failed` line, and exits through semihosting with code 0 when both digests equal their
//! golden values, non-zero otherwise (also on an error or a panic).
//!
//! The Cortex-M4's FPU is single precision only, so every `f64` operation here is a
//! software routine of compiler-builtins: this checks that the core's results do not
//! depend on the hardware that computes them.
#![no_std]
#![no_main]

use core::fmt::{self, Write as _};

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use cortex_m_rt::entry;
use heapless::String;
use mps_golden_case as golden;
use mps_nostd::Real;
use semihosting::io::Write as _;
use static_cell::ConstStaticCell;

/// The floating-point arena (`f64`, or `f32` with the `f32` feature). Zero-initialised, so it lives in `.bss` (no flash image), and a
/// `ConstStaticCell` hands out its `&'static mut` once, safely (`take` panics on a
/// second call) instead of a `static mut`.
static F64S: ConstStaticCell<[Real; golden::F64_WORDS]> =
    ConstStaticCell::new([0.0; golden::F64_WORDS]);
/// The `u32` arena (see [`F64S`]).
static U32S: ConstStaticCell<[u32; golden::U32_WORDS]> =
    ConstStaticCell::new([0; golden::U32_WORDS]);
/// The floating-point arena of the 3D case.
static F64S_3D: ConstStaticCell<[Real; golden::three_d::F64_WORDS]> =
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

/// The precision of this build's core.
const PRECISION: &str = if core::mem::size_of::<Real>() == 4 {
    "f32"
} else {
    "f64"
};

/// Instructions per SysTick tick under qemu `-icount shift=0` (one instruction per
/// nanosecond of virtual time; the AN386's SysTick runs on its 25 MHz processor clock).
const INSTRUCTIONS_PER_TICK: u64 = 40;

/// The SysTick as a count of instructions that does not go back: the 24-bit down
/// counter is read at least once a wrap (2^24 ticks, 671 million instructions; a step
/// of either golden case is far less) and its decrements summed.
struct Clock {
    syst: SYST,
    last: u32,
    ticks: u64,
}

impl Clock {
    /// Starts the SysTick from its top on the processor clock.
    fn start(mut syst: SYST) -> Self {
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(0x00FF_FFFF);
        syst.clear_current();
        syst.enable_counter();
        Clock {
            syst,
            last: SYST::get_current(),
            ticks: 0,
        }
    }

    /// Instructions since [`Clock::start`].
    fn instructions(&mut self) -> u64 {
        let now = SYST::get_current();
        self.ticks += u64::from(self.last.wrapping_sub(now) & 0x00FF_FFFF);
        self.last = now;
        self.ticks * INSTRUCTIONS_PER_TICK
    }

    /// Stops the counter and hands the peripheral back.
    fn stop(mut self) -> SYST {
        self.syst.disable_counter();
        self.syst
    }
}

/// Prints a case's digest against its golden value and its instructions per step and
/// per particle-step; whether the digest matches.
fn check(
    name: &str,
    result: Result<(u64, u64), mps_nostd::Error>,
    golden: u64,
    (particles, steps): (usize, u64),
) -> bool {
    match result {
        Ok((digest, instructions)) => {
            say!("{}: digest {:016x}, golden {:016x}", name, digest, golden);
            let per_step = instructions / steps.max(1);
            say!(
                "{}: {} instructions per step, {} per particle-step ({}, qemu -icount)",
                name,
                per_step,
                per_step / (particles as u64).max(1),
                PRECISION
            );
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

    // `take` is `None` only on a second call, and this is the only one.
    let Some(core) = cortex_m::Peripherals::take() else {
        say!("the core peripherals were taken before main");
        semihosting::process::exit(1)
    };
    let mut clock = Clock::start(core.SYST);
    let mut count = || clock.instructions();
    let run_2d = golden::run_timed(F64S.take(), U32S.take(), &mut count);
    let sizes = (golden::particles(), golden::STEPS);
    let ok_2d = check("2D", run_2d, golden::GOLDEN_DIGEST, sizes);
    let run_3d = golden::three_d::run_timed(F64S_3D.take(), U32S_3D.take(), &mut count);
    let sizes = (golden::three_d::particles(), golden::three_d::STEPS);
    let ok_3d = check("3D", run_3d, golden::three_d::GOLDEN_DIGEST, sizes);
    let _ = clock.stop();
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
