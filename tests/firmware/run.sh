#!/usr/bin/env bash
# Builds the firmware for thumbv7em-none-eabihf and runs it under qemu (mps2-an386,
# Cortex-M4): the golden cases with the core in f64, in f32 (`--features f32`) and in
# f32 with u16 indices (`--features f32,u16`), then the board example (`--bin board`,
# f32 and u16 in 256 KB). Exit status: 0 when every golden digest matches, else the
# failing run's.
#
# Without qemu-system-arm: on CI ($CI set) it is installed with apt-get, never
# skipped; locally the test is skipped with a message and exit 0.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
target=thumbv7em-none-eabihf

if ! rustup target list --installed | grep -qx "$target"; then
    rustup target add "$target"
fi

if ! command -v qemu-system-arm >/dev/null 2>&1; then
    if [ -n "${CI:-}" ]; then
        export DEBIAN_FRONTEND=noninteractive
        apt-get update
        apt-get install -y --no-install-recommends qemu-system-arm
    else
        echo "firmware test SKIPPED: qemu-system-arm not installed"
        exit 0
    fi
fi

cd "$here"
# .cargo/config.toml (read only from this folder) sets the target, the qemu runner and
# `-Tlink.x`. A RUSTFLAGS variable would replace those rustflags (and host flags such
# as `-C target-cpu=native` mean nothing here), so it is dropped for this build.
unset RUSTFLAGS CARGO_ENCODED_RUSTFLAGS
status=0
# Both precisions of the core: `f64` (software float) and `f32` (the M4's FPU), and the
# `u16` index words, which must not change a digest.
runs=("" "--features f32" "--features f32,u16" "--features f32,u16 --bin board")
for args in "${runs[@]}"; do
    echo "-- firmware ${args:-(f64)}"
    cargo build --release $args
    # A HardFault (or a stack overflow of the board example, whose stack ends where the
    # AN386's memory does) stops the firmware forever: the timeout turns that into a
    # failure.
    run=0
    timeout 300 cargo run --release $args || run=$?
    if [ "$run" -eq 124 ]; then
        echo "firmware test FAILED: timed out after 300 s"
    fi
    [ "$run" -eq 0 ] || status=$run
done
exit "$status"
