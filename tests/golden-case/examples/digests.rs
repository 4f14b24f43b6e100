//! Runs the 2D, 3D and board golden cases and prints their digests beside the recorded
//! ones; exits with status 1 when any differs. Built for other architectures by
//! `tests/cross/run.sh` (aarch64 Linux under qemu-user, wasm32-wasip1 under node's WASI),
//! so that a target that rounds differently is caught, not tolerated.

use mps_golden_case as golden;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut ok = true;
    let two = golden::capacity();
    let (mut f, mut u) = (vec![0.0; two.f64_words()], vec![0; two.index_words()]);
    ok &= report("2D", golden::run(&mut f, &mut u), golden::GOLDEN_DIGEST);
    let three = golden::three_d::capacity();
    let (mut f, mut u) = (vec![0.0; three.f64_words()], vec![0; three.index_words()]);
    let digest = golden::three_d::run(&mut f, &mut u);
    ok &= report("3D", digest, golden::three_d::GOLDEN_DIGEST);
    let (mut f, mut u) = (
        vec![0.0; golden::board::F64_WORDS],
        vec![0; golden::board::INDEX_WORDS],
    );
    assert_eq!(golden::board::capacity(), golden::board::CAPACITY);
    let digest = golden::board::run(&mut f, &mut u);
    ok &= report("board", digest, golden::board::GOLDEN_DIGEST);
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// Prints one case's digest against the recorded one; true when they are equal.
fn report(case: &str, digest: Result<u64, mps_nostd::Error>, golden: u64) -> bool {
    match digest {
        Ok(d) if d == golden => {
            println!("{case} golden case: {d:016x} (recorded {golden:016x}): same");
            true
        }
        Ok(d) => {
            println!("{case} golden case: {d:016x} DIFFERS from the recorded {golden:016x}");
            false
        }
        Err(e) => {
            println!("{case} golden case failed: {e}");
            false
        }
    }
}
