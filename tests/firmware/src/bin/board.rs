//! # board: a dam break on a 256 KB microcontroller, the example an integrator copies
//!
//! The board case of `mps_golden_case::board` (a 2D dam break of 592 particles, 600
//! steps) in single precision on the M4's FPU with `u16` indices, inside a budget of
//! 256 KB of SRAM (`board.x`: a 16 KB stack below 240 KB of statics; the linker refuses
//! more). What a board needs is all here: the arenas as statics sized by the case's
//! `Capacity`, the step loop, a readout of the probes every [`EVERY`] steps (CSV through
//! semihosting; on a board, a UART or RTT), and the instructions each step took (the
//! SysTick under qemu `-icount shift=0`; on a board, the cycle count). It exits with
//! code 0 when the final digest equals the host's `f32` digest of the same case.
//!
//! Run: `cd tests/firmware && cargo run --release --features f32,u16 --bin board`.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use mps_firmware::{say, static_memory, Clock, PRECISION};
use mps_golden_case::board;
use mps_nostd::{Error, Index, Real};
use static_cell::ConstStaticCell;

/// The SRAM budget of the board (bytes): `board.x`'s stack and statics together.
const BUDGET: usize = 256 * 1024;
/// The stack `board.x` reserves below the statics (bytes).
const STACK: usize = 16 * 1024;
/// A probe row every this many steps.
const EVERY: u64 = 25;

/// The floating-point arena, in `.bss`; `ConstStaticCell` hands out its `&'static mut`
/// once, without `static mut`.
static REALS: ConstStaticCell<[Real; board::F64_WORDS]> =
    ConstStaticCell::new([0.0; board::F64_WORDS]);
/// The index arena.
static INDICES: ConstStaticCell<[Index; board::INDEX_WORDS]> =
    ConstStaticCell::new([0; board::INDEX_WORDS]);

/// Steps the case, printing the probes every [`EVERY`] steps; returns the final digest
/// and the instructions the steps took (probes and set-up left out).
fn run(clock: &mut Clock) -> Result<(u64, u64), Error> {
    let mut solver = board::solver(REALS.take(), INDICES.take())?;
    say!("step,t_star,front_over_L,p_far_wall_Pa,p_floor_Pa");
    let mut spent = 0;
    for step in 1..=board::STEPS {
        let before = clock.instructions();
        solver.step()?;
        spent += clock.instructions() - before;
        if step % EVERY == 0 {
            let p = board::probes(&solver);
            say!(
                "{},{:.3},{:.3},{:.0},{:.0}",
                step,
                p.t_star,
                p.front,
                p.far_wall,
                p.floor
            );
        }
    }
    Ok((solver.digest(), spent))
}

#[entry]
fn main() -> ! {
    let capacity = board::CAPACITY;
    let particles = board::particles();
    say!(
        "board case on Cortex-M4 ({}, u16 indices): {} particles, {} steps, {:?}",
        PRECISION,
        particles,
        board::STEPS,
        capacity
    );
    let (bss, data) = static_memory();
    say!(
        "memory: arenas {} B (Capacity::bytes), .bss {} B, .data {} B, stack {} B: {} of {} B",
        capacity.bytes(),
        bss,
        data,
        STACK,
        bss + data + STACK,
        BUDGET
    );
    say!(
        "the same arenas in f64 with u16 indices: {} B; in f64 with u32: {} B",
        capacity.bytes_in(8, 2),
        capacity.bytes_in(8, 4)
    );
    // The statics are in place already (the linker checked them against `board.x`);
    // this is the check a board whose arenas come from elsewhere makes first.
    if let Err(e) = capacity.check_budget(BUDGET - STACK) {
        say!("board: {}", e);
        semihosting::process::exit(1)
    }
    let Some(core) = cortex_m::Peripherals::take() else {
        say!("the core peripherals were taken before main");
        semihosting::process::exit(1)
    };
    let mut clock = Clock::start(core.SYST);
    let result = run(&mut clock);
    let _ = clock.stop();
    let ok = match result {
        Ok((digest, instructions)) => {
            let per_step = instructions / board::STEPS;
            say!(
                "board: {} instructions per step, {} per particle-step ({}, qemu -icount)",
                per_step,
                per_step / particles as u64,
                PRECISION
            );
            say!(
                "board: digest {:016x}, golden {:016x}",
                digest,
                board::GOLDEN_DIGEST
            );
            digest == board::GOLDEN_DIGEST
        }
        Err(e) => {
            say!("board: error: {}", e);
            false
        }
    };
    say!("{} passed, {} failed", usize::from(ok), usize::from(!ok));
    semihosting::process::exit(if ok { 0 } else { 1 })
}
