//! # mps-firmware: what the firmware binaries share
//!
//! Output through semihosting without an allocator ([`say!`]), the SysTick as an
//! instruction counter under qemu `-icount` ([`Clock`]), and the sizes of the linker's
//! sections ([`static_memory`]). The binaries: `mps-firmware` (`src/main.rs`, the golden
//! cases in both precisions) and `board` (`src/bin/board.rs`, the integrator's example
//! on a 256 KB budget).
#![no_std]

use core::fmt::{self, Write as _};

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use heapless::String;
use mps_nostd::Real;
use semihosting::io::Write as _;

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
pub fn say(args: fmt::Arguments<'_>) {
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

/// `say!("...", args)`: [`say`] with `format_args!`.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => { $crate::say(format_args!($($arg)*)) };
}

/// Bytes between two linker symbols.
fn span(start: *const u32, end: *const u32) -> usize {
    end as usize - start as usize
}

/// The bytes of `.bss` and `.data` (the statics, zeroed and initialised).
pub fn static_memory() -> (usize, usize) {
    (
        span(&raw const __sbss, &raw const __ebss),
        span(&raw const __sdata, &raw const __edata),
    )
}

/// The precision of this build's core.
pub const PRECISION: &str = if core::mem::size_of::<Real>() == 4 {
    "f32"
} else {
    "f64"
};

/// Instructions per SysTick tick under qemu `-icount shift=0` (one instruction per
/// nanosecond of virtual time; the AN386's SysTick runs on its 25 MHz processor clock).
pub const INSTRUCTIONS_PER_TICK: u64 = 40;

/// The SysTick as a count of instructions that does not go back: the 24-bit down
/// counter is read at least once a wrap (2^24 ticks, 671 million instructions; a step
/// of either golden case is far less) and its decrements summed.
pub struct Clock {
    syst: SYST,
    last: u32,
    ticks: u64,
}

impl Clock {
    /// Starts the SysTick from its top on the processor clock.
    pub fn start(mut syst: SYST) -> Self {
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
    pub fn instructions(&mut self) -> u64 {
        let now = SYST::get_current();
        self.ticks += u64::from(self.last.wrapping_sub(now) & 0x00FF_FFFF);
        self.last = now;
        self.ticks * INSTRUCTIONS_PER_TICK
    }

    /// Stops the counter and hands the peripheral back.
    pub fn stop(mut self) -> SYST {
        self.syst.disable_counter();
        self.syst
    }
}

/// Prints the panic and exits non-zero (101), so a run under qemu fails instead of
/// hanging; the handler of every binary of this crate.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    say!("panic: {}", info);
    say!("0 passed, 1 failed");
    semihosting::process::exit(101)
}
