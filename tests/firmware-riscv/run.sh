#!/usr/bin/env bash
# Builds the golden cases for riscv32imac-unknown-none-elf and runs them under qemu
# (`-machine virt`), in f64, f32 and f32 with u16 indices. Exit status: 0 when every
# golden digest matches, else the failing run's.
#
# Without qemu-system-riscv32: on CI ($CI set) Debian's qemu-system-misc is installed,
# never skipped; locally the test is skipped with a message and exit 0.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
target=riscv32imac-unknown-none-elf

rustup target list --installed | grep -qx "$target" || rustup target add "$target"

if ! command -v qemu-system-riscv32 >/dev/null 2>&1; then
    if [ -n "${CI:-}" ]; then
        export DEBIAN_FRONTEND=noninteractive
        apt-get update
        apt-get install -y --no-install-recommends qemu-system-misc
    else
        echo "riscv32 firmware test SKIPPED: qemu-system-riscv32 not installed"
        exit 0
    fi
fi

cd "$here"
# .cargo/config.toml (read only from this folder) sets the target, the runner and
# `-Tlink.x`; a RUSTFLAGS variable would replace them.
unset RUSTFLAGS CARGO_ENCODED_RUSTFLAGS
status=0
for features in "" "--features f32" "--features f32,u16"; do
    echo "-- riscv32 firmware ${features:-(f64)}"
    run=0
    # A trap the runtime does not handle loops forever: the timeout makes it a failure.
    timeout 300 cargo run --release $features || run=$?
    [ "$run" -eq 124 ] && echo "riscv32 firmware test FAILED: timed out after 300 s"
    [ "$run" -eq 0 ] || status=$run
done
exit "$status"
