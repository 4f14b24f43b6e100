#!/usr/bin/env bash
# The f32 core against the f64 one on the bundled dry dam break: `mps export-core`
# writes the case's start, tools/replay runs it in f64 (which must end on the bundled
# run's digest, so the replay is the run) and in f32, and the two fronts must agree
# within 0.02 L over T in [0.5, 2.8]; f32 with u16 indices must give f32's bits. Exit
# status 0 when all hold. Then the bundled
# still water in both precisions. The f32 run must be no worse than the f64 one: the dam
# break's interior P = 0 share (`holes`), and the still water's as well as its floor
# pressure against rho g h (`floor`: no further from 1).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here/../.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cargo run --quiet -p mps-host --bin mps -- export-core dam_break_dry "$out/case"
replay() { cargo run --quiet --release --manifest-path tools/replay/Cargo.toml "$@"; }
replay -- "$out/case" "$out/f64.csv" | tee "$out/f64.log"
replay --features f32 -- "$out/case" "$out/f32.csv" | tee "$out/f32.log"
# With u16 index words too: the same bits as f32 alone (3032 particles, 145 536 PPE entries).
replay --features f32,u16 -- "$out/case" "$out/f32_u16.csv" | tee "$out/f32_u16.log"
# The end state's digest (the line "N steps to t = T, digest D -> FILE"), not the start's.
f32_digest=$(grep -o 'digest [0-9a-f]\{16\} ->' "$out/f32.log")
grep -q "$f32_digest" "$out/f32_u16.log" || { echo "u16 indices changed the f32 replay's $f32_digest"; exit 1; }
echo "f32 replay with u16 indices: the same ${f32_digest% ->}"
want=$(grep -o '`[0-9a-f]\{16\}`' README.md | head -1 | tr -d '`')
grep -q "digest $want" "$out/f64.log" || { echo "the f64 replay does not end on the bundled run's digest $want"; exit 1; }
echo "f64 replay ends on the bundled run's digest $want"
replay -- compare "$out/f64.csv" "$out/f32.csv" 0.5 2.8 0.02 holes
cargo run --quiet -p mps-host --bin mps -- export-core still_water "$out/still"
replay -- "$out/still" "$out/still_f64.csv"
replay --features f32 -- "$out/still" "$out/still_f32.csv"
# From t = 0.5 s (T = t sqrt(2 g / L), L = 0.36 m): after the start-up transient.
replay -- compare "$out/still_f64.csv" "$out/still_f32.csv" 3.69 1e9 1 holes,floor
