//! The digest matrix (`tests/digest_matrix/`): ten short runs that reach every code path
//! the golden case misses, each of which must end with the digest in `expected.txt`.
//! A change of the arithmetic updates that file in the commit that says why.

use mps_host::case::Case;
use mps_host::run::{run, RunOptions};
use std::path::PathBuf;

/// `(name in expected.txt, case file, --l0 override, end time)`; the end time is the
/// case's own where `None`.
const MATRIX: &[(&str, &str, Option<f64>, Option<f64>)] = &[
    ("golden_as_case", "golden.toml", None, None),
    ("mirror_density", "mirror_density.toml", None, None),
    ("mirror_mixed", "mirror_mixed.toml", None, None),
    ("dummy_mixed_count", "dummy_mixed_count.toml", None, None),
    (
        "freeslip_plain_adapt",
        "freeslip_plain_nocoll.toml",
        None,
        None,
    ),
    ("jacobi", "jacobi.toml", None, None),
    (
        "gate_dummy_hold",
        "gate_dummy_hold.toml",
        Some(0.01),
        Some(0.25),
    ),
    (
        "gate_mirror_remove",
        "gate_mirror_remove.toml",
        Some(0.01),
        Some(0.25),
    ),
    ("wet_bed", "wet_bed.toml", Some(0.01), Some(0.05)),
    ("zhou_coarse", "zhou_coarse.toml", Some(0.04), Some(0.05)),
];

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("digest_matrix")
}

/// The expected digest of `name`.
fn expected(name: &str) -> String {
    let text = std::fs::read_to_string(dir().join("expected.txt")).unwrap();
    text.lines()
        .filter_map(|l| l.split_once(char::is_whitespace))
        .find(|(n, _)| *n == name)
        .map(|(_, d)| d.trim().to_string())
        .unwrap_or_else(|| panic!("{name} is not in expected.txt"))
}

/// Each matrix case run on `threads` threads: `(name, digest, particles)`.
fn matrix_digests(threads: usize) -> Vec<(&'static str, String, usize)> {
    MATRIX
        .iter()
        .map(|&(name, file, l0, end)| {
            let path = dir().join(file);
            let mut case = Case::load(path.to_str().unwrap()).unwrap();
            if let Some(l0) = l0 {
                case.refine(l0).unwrap();
            }
            let end = end.unwrap_or(case.time.end);
            let opts = RunOptions {
                threads: Some(threads),
                ..RunOptions::quiet(end)
            };
            let out = run(&case, &opts).unwrap();
            assert!(out.error.is_none(), "{name}: {:?}", out.error);
            (name, out.summary.digest, out.summary.counts.total)
        })
        .collect()
}

/// The matrix entries whose digest is not the one recorded.
fn wrong(digests: &[(&str, String, usize)]) -> Vec<String> {
    digests
        .iter()
        .filter(|(name, d, _)| *d != expected(name))
        .map(|(name, d, _)| format!("{name}: {d} (expected {})", expected(name)))
        .collect()
}

#[test]
fn every_run_of_the_digest_matrix_ends_with_its_recorded_digest() {
    let bad = wrong(&matrix_digests(1));
    assert!(bad.is_empty(), "digests differ:\n{}", bad.join("\n"));
}

/// The per-particle phases on 2, 3 and 8 threads (`mps run --threads N`) give the
/// digests of one thread, which are the firmware's (the golden case): the blocks of
/// `mps_nostd::parallel::BLOCK` particles do not depend on the thread count.
#[test]
fn the_digest_matrix_is_the_same_on_2_3_and_8_threads() {
    let blocks = mps_nostd::parallel::BLOCK;
    for threads in [2, 3, 8] {
        let digests = matrix_digests(threads);
        // The golden case and most of the matrix fit in one or two blocks; three cases
        // (and the bundled dry case below, 12 blocks) split further.
        let split = digests.iter().filter(|d| d.2 > 2 * blocks).count();
        assert!(split >= 3, "only {split} cases span more than two blocks");
        let bad = wrong(&digests);
        assert!(bad.is_empty(), "{threads} threads:\n{}", bad.join("\n"));
    }
    let case = Case::load("dam_break_dry").unwrap();
    let one = run(&case, &RunOptions::quiet(0.05)).unwrap().summary.digest;
    for threads in [2, 8] {
        let opts = RunOptions {
            threads: Some(threads),
            ..RunOptions::quiet(0.05)
        };
        let d = run(&case, &opts).unwrap().summary.digest;
        assert_eq!(
            d, one,
            "bundled dry case (3032 particles), {threads} threads"
        );
    }
}

#[test]
fn the_matrix_lists_every_frozen_case() {
    let mut files: Vec<String> = std::fs::read_dir(dir())
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            name.ends_with(".toml").then_some(name)
        })
        .collect();
    files.sort();
    let mut listed: Vec<String> = MATRIX.iter().map(|m| m.1.to_string()).collect();
    listed.sort();
    assert_eq!(files, listed);
}

/// The bundled dry run, as the README's first command runs it, ends with the digest the
/// README quotes.
#[test]
fn the_bundled_dry_run_ends_with_the_digest_the_readme_quotes() {
    let case = Case::load("dam_break_dry").unwrap();
    let out = run(&case, &RunOptions::quiet(case.time.end)).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    let digest = &out.summary.digest;
    let readme =
        std::fs::read_to_string(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../README.md"))
            .unwrap();
    assert!(
        readme.contains(&format!("digest {digest}")),
        "the README does not quote the bundled dry run's digest {digest} ({} steps)",
        out.summary.steps
    );
}
