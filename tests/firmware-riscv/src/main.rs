//! # mps-firmware-riscv: the golden cases on a second bare-metal ISA
//!
//! Runs `mps_golden_case::run` and `mps_golden_case::three_d::run` inside static arenas
//! on an emulated 32-bit RISC-V core (qemu `-machine virt`, `rv32imac`: no FPU, so
//! both precisions are software float, by other routines than the Cortex-M4's), prints
//! each digest beside its golden value and exits through semihosting with code 0 when
//! both match, 1 otherwise, 101 on a panic. `run.sh` builds and runs it in `f64`, `f32`
//! and `f32` with `u16` indices.
#![no_std]
#![no_main]

use core::fmt::{self, Write as _};

use heapless::String;
use mps_golden_case as golden;
use mps_nostd::{Index, Real};
use semihosting::io::Write as _;
use static_cell::ConstStaticCell;

/// The floating-point arena of the 2D case, in `.bss`.
static REALS: ConstStaticCell<[Real; golden::F64_WORDS]> =
    ConstStaticCell::new([0.0; golden::F64_WORDS]);
/// The index arena of the 2D case.
static INDICES: ConstStaticCell<[Index; golden::INDEX_WORDS]> =
    ConstStaticCell::new([0; golden::INDEX_WORDS]);
/// The floating-point arena of the 3D case.
static REALS_3D: ConstStaticCell<[Real; golden::three_d::F64_WORDS]> =
    ConstStaticCell::new([0.0; golden::three_d::F64_WORDS]);
/// The index arena of the 3D case.
static INDICES_3D: ConstStaticCell<[Index; golden::three_d::INDEX_WORDS]> =
    ConstStaticCell::new([0; golden::three_d::INDEX_WORDS]);

/// Formats one line into a fixed string and writes it with one semihosting call.
fn say(args: fmt::Arguments<'_>) {
    let mut line: String<256> = String::new();
    if line.write_fmt(args).is_err() {
        line.truncate(line.capacity() - 16);
        let _ = line.push_str(" [truncated]");
    }
    let _ = line.push('\n');
    if let Ok(mut out) = semihosting::io::stdout() {
        let _ = out.write_all(line.as_bytes());
    }
}

/// Prints a case's digest against its golden value; whether they match.
fn check(name: &str, result: Result<u64, mps_nostd::Error>, golden: u64) -> bool {
    match result {
        Ok(digest) => {
            say(format_args!(
                "{name}: digest {digest:016x}, golden {golden:016x}"
            ));
            digest == golden
        }
        Err(e) => {
            say(format_args!("{name}: error: {e}"));
            false
        }
    }
}

#[riscv_rt::entry]
fn main() -> ! {
    let precision = if core::mem::size_of::<Real>() == 4 {
        "f32"
    } else {
        "f64"
    };
    say(format_args!(
        "mps golden cases on rv32imac ({precision}, {}-bit indices)",
        8 * core::mem::size_of::<Index>()
    ));
    let two = golden::run(REALS.take(), INDICES.take());
    let ok_2d = check("2D", two, golden::GOLDEN_DIGEST);
    let three = golden::three_d::run(REALS_3D.take(), INDICES_3D.take());
    let ok_3d = check("3D", three, golden::three_d::GOLDEN_DIGEST);
    let passed = usize::from(ok_2d) + usize::from(ok_3d);
    say(format_args!("{passed} passed, {} failed", 2 - passed));
    semihosting::process::exit(if passed == 2 { 0 } else { 1 })
}

/// Prints the panic and exits non-zero, so a run under qemu fails instead of hanging.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    say(format_args!("panic: {info}"));
    semihosting::process::exit(101)
}
