//! Bit-identical results on every build: the golden case (`tests/golden-case`) must end
//! with the digest written in `tests/golden-case/golden_digest.txt`, in debug, release
//! and `-C target-cpu=native` builds on the host as on the emulated Cortex-M4
//! (`tests/firmware/run.sh`). A different digest means some operation changed its
//! rounding (a fused multiply-add, a platform math function, a reordered sum). A 3D case
//! file's run gives the same bits on two threads and when resumed.

use super::solids::resting_water_3d;
use mps_golden_case as golden;
use mps_host::run::run;
use mps_host::run::RunOptions;

fn arenas() -> (Vec<f64>, Vec<u32>) {
    let capacity = golden::capacity();
    (
        vec![0.0; capacity.f64_words()],
        vec![0; capacity.index_words()],
    )
}

#[test]
fn golden_case_digest_matches_on_this_build() {
    let (mut f64s, mut u32s) = arenas();
    let digest = golden::run(&mut f64s, &mut u32s).expect("golden case runs");
    assert_eq!(
        digest,
        golden::GOLDEN_DIGEST,
        "digest {digest:016x} differs from the golden {:016x} (tests/golden-case/golden_digest.txt)",
        golden::GOLDEN_DIGEST,
    );
}

#[test]
fn golden_case_repeats_in_reused_and_finite_garbage_arenas() {
    // The same arenas twice (the stale state of the first run must not leak into the
    // second), then arenas full of finite garbage.
    let (mut f64s, mut u32s) = arenas();
    let first = golden::run(&mut f64s, &mut u32s).expect("first run");
    let second = golden::run(&mut f64s, &mut u32s).expect("second run");
    let (mut f2, mut u2) = arenas();
    f2.fill(-1.25e300);
    u2.fill(u32::MAX);
    let third = golden::run(&mut f2, &mut u2).expect("run in dirty arenas");
    assert_eq!(first, second, "{first:016x} vs {second:016x}");
    assert_eq!(first, third, "{first:016x} vs {third:016x}");
}

#[test]
fn golden_case_runs_in_nan_filled_arenas() {
    let (mut f64s, mut u32s) = arenas();
    f64s.fill(f64::NAN);
    let digest = golden::run(&mut f64s, &mut u32s).expect("run in NaN-filled arenas");
    assert_eq!(digest, golden::GOLDEN_DIGEST, "{digest:016x}");
}

#[test]
fn firmware_arena_constants_match_the_capacity() {
    // The firmware reserves `F64_WORDS`/`INDEX_WORDS` in statics; keep them exact.
    let capacity = golden::capacity();
    assert_eq!(golden::particles(), 328);
    assert_eq!(capacity, golden::CAPACITY);
    assert_eq!(capacity.f64_words(), golden::F64_WORDS, "{capacity:?}");
    assert_eq!(capacity.index_words(), golden::INDEX_WORDS, "{capacity:?}");
    // The arenas the firmware prints for each precision (tests/firmware/README.md):
    // the f32 build halves the floating-point words' bytes, the u16 one the index ones.
    let three_d = golden::three_d::CAPACITY;
    assert_eq!(
        [capacity.bytes_in(8, 4), three_d.bytes_in(8, 4)],
        [404_016, 1_456_764]
    );
    assert_eq!(
        [capacity.bytes_in(4, 4), three_d.bytes_in(4, 4)],
        [309_132, 1_126_056]
    );
    assert_eq!(
        capacity.bytes(),
        capacity.bytes_in(8, 4),
        "the host builds f64 with u32 indices"
    );
}

/// The board case (`golden::board`, the firmware's `board` example): its constant
/// capacity is the one its parameters give, its arenas in `f32` with `u16` indices fit
/// the 240 KB `board.x` leaves beside the stack while `f64` would not, and its `f64`
/// run ends on the recorded digest (the `f32` one is checked by `tests/cross/run.sh`
/// and the firmware).
#[test]
fn board_case_fits_its_budget_and_matches_its_digest() {
    let capacity = golden::board::capacity();
    assert_eq!(capacity, golden::board::CAPACITY);
    assert_eq!(golden::board::particles(), 592);
    assert!(capacity.check_index_range_of(u16::MAX as usize).is_ok());
    let statics = 240 * 1024;
    assert_eq!(capacity.bytes_in(4, 2), 179_712);
    assert!(capacity.bytes_in(4, 2) <= statics);
    assert!(capacity.bytes_in(8, 2) > statics, "f64 does not fit");
    assert!(capacity.check_budget(capacity.bytes()).is_ok());
    let mut f64s = vec![0.0; golden::board::F64_WORDS];
    let mut indices = vec![0; golden::board::INDEX_WORDS];
    let digest = golden::board::run(&mut f64s, &mut indices).expect("board case runs");
    assert_eq!(
        digest,
        golden::board::GOLDEN_DIGEST,
        "digest {digest:016x} (tests/golden-case/golden_digest_board.txt)"
    );
}

#[test]
fn golden_case_reports_too_small_arenas_as_errors() {
    let capacity = golden::capacity();
    let mut f64s = vec![0.0; capacity.f64_words() - 1];
    let mut u32s = vec![0; capacity.index_words()];
    let err = golden::run(&mut f64s, &mut u32s).unwrap_err();
    assert!(
        matches!(
            err,
            mps_nostd::Error::Capacity {
                what: mps_nostd::Resource::F64Words,
                ..
            }
        ),
        "{err}"
    );
}

/// The 3D golden case ends with the digest of `golden_digest_3d.txt`, in dirty arenas
/// too, and its capacity constants are exact.
#[test]
fn golden_3d_case_digest_matches_on_this_build() {
    let capacity = golden::three_d::capacity();
    assert_eq!(capacity, golden::three_d::CAPACITY);
    assert_eq!(capacity.f64_words(), golden::three_d::F64_WORDS);
    assert_eq!(capacity.index_words(), golden::three_d::INDEX_WORDS);
    let (mut f64s, mut u32s) = (
        vec![f64::NAN; capacity.f64_words()],
        vec![u32::MAX; capacity.index_words()],
    );
    let digest = golden::three_d::run(&mut f64s, &mut u32s).expect("3D golden case runs");
    assert_eq!(
        digest,
        golden::three_d::GOLDEN_DIGEST,
        "digest {digest:016x} differs from the golden {:016x} (tests/golden-case/golden_digest_3d.txt); {} particles",
        golden::three_d::GOLDEN_DIGEST,
        golden::three_d::particles(),
    );
}

#[test]
fn a_3d_run_gives_the_same_bits_on_two_threads_and_when_resumed() {
    let case = resting_water_3d(0.0, 0.02);
    let one = run(&case, &RunOptions::quiet(0.02)).unwrap();
    let mut opts = RunOptions::quiet(0.02);
    opts.threads = Some(2);
    let two = run(&case, &opts).unwrap();
    assert_eq!(one.summary.digest, two.summary.digest);
    let dir = std::env::temp_dir().join(format!("mps-3d-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut opts = RunOptions::quiet(0.02);
    opts.out = Some(dir.clone());
    opts.checkpoint_every = Some(10);
    let whole = run(&case, &opts).unwrap();
    assert_eq!(whole.summary.digest, one.summary.digest);
    std::fs::remove_file(dir.join("checkpoint_000020.bin")).unwrap();
    let resumed = mps_host::run::resume(
        &dir,
        &mps_host::run::ResumeOptions {
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(resumed.summary.resumed_from_step, Some(10));
    assert_eq!(resumed.summary.digest, one.summary.digest);
}
