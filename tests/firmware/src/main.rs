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

use cortex_m_rt::entry;
use mps_firmware::{say, static_memory, Clock, PRECISION};
use mps_golden_case as golden;
use mps_nostd::{Index, Real};
use static_cell::ConstStaticCell;

/// The floating-point arena (`f64`, or `f32` with the `f32` feature). Zero-initialised, so it lives in `.bss` (no flash image), and a
/// `ConstStaticCell` hands out its `&'static mut` once, safely (`take` panics on a
/// second call) instead of a `static mut`.
static F64S: ConstStaticCell<[Real; golden::F64_WORDS]> =
    ConstStaticCell::new([0.0; golden::F64_WORDS]);
/// The index arena (see [`F64S`]).
static INDICES: ConstStaticCell<[Index; golden::INDEX_WORDS]> =
    ConstStaticCell::new([0; golden::INDEX_WORDS]);
/// The floating-point arena of the 3D case.
static F64S_3D: ConstStaticCell<[Real; golden::three_d::F64_WORDS]> =
    ConstStaticCell::new([0.0; golden::three_d::F64_WORDS]);
/// The index arena of the 3D case.
static INDICES_3D: ConstStaticCell<[Index; golden::three_d::INDEX_WORDS]> =
    ConstStaticCell::new([0; golden::three_d::INDEX_WORDS]);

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
    let (bss, data) = static_memory();
    say!("static memory: .bss {} bytes, .data {} bytes", bss, data);

    // `take` is `None` only on a second call, and this is the only one.
    let Some(core) = cortex_m::Peripherals::take() else {
        say!("the core peripherals were taken before main");
        semihosting::process::exit(1)
    };
    let mut clock = Clock::start(core.SYST);
    let mut count = || clock.instructions();
    let run_2d = golden::run_timed(F64S.take(), INDICES.take(), &mut count);
    let sizes = (golden::particles(), golden::STEPS);
    let ok_2d = check("2D", run_2d, golden::GOLDEN_DIGEST, sizes);
    let run_3d = golden::three_d::run_timed(F64S_3D.take(), INDICES_3D.take(), &mut count);
    let sizes = (golden::three_d::particles(), golden::three_d::STEPS);
    let ok_3d = check("3D", run_3d, golden::three_d::GOLDEN_DIGEST, sizes);
    let _ = clock.stop();
    let passed = usize::from(ok_2d) + usize::from(ok_3d);
    say!("{} passed, {} failed", passed, 2 - passed);
    semihosting::process::exit(if passed == 2 { 0 } else { 1 })
}
