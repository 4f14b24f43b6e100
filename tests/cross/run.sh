#!/usr/bin/env bash
# The golden cases (tests/golden-case: 2D, 3D and the board case), in f64, in f32
# (`--features f32`) and with u16 indices (`u16`, which must not change a digest),
# release and debug: f32 and u16 on this machine (also `-C target-cpu=native`), and
# every combination but f64 with u16 on two more architectures: aarch64 Linux (a
# static musl build linked by rust-lld, run under qemu-user) and wasm32-wasip1 (run
# under node's WASI). Each run prints its digests
# beside the recorded ones and fails on a difference. Exit status 0 when all pass.
#
# Without qemu-aarch64 or node: on CI ($CI set) they are installed with apt-get, never
# skipped; locally that target is skipped with a message.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here/../.."
# Host flags (say `-C target-cpu=native`) mean nothing for these targets.
unset RUSTFLAGS CARGO_ENCODED_RUSTFLAGS
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_MUSL_LINKER=rust-lld

# `have TOOL PACKAGE`: true when TOOL runs, installing PACKAGE on CI.
have() {
    command -v "$1" >/dev/null 2>&1 && return 0
    if [ -n "${CI:-}" ]; then
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq
        apt-get install -y -qq --no-install-recommends "$2" >/dev/null
        command -v "$1" >/dev/null 2>&1 && return 0
        echo "cross test FAILED: $2 installed no $1"
        exit 1
    fi
    echo "cross test SKIPPED for $3: $1 not installed"
    return 1
}

status=0
# `run_on TARGET RUNNER`: both precisions of the core, release and debug.
run_on() {
    local target=$1 runner=$2
    rustup target list --installed | grep -qx "$target" || rustup target add "$target"
    for features in "" "--features f32" "--features f32,u16"; do
        for profile in release dev; do
            cargo build --quiet -p mps-golden-case --example digests --target "$target" \
                --profile "$profile" $features
            local dir=$profile
            [ "$profile" = dev ] && dir=debug
            local bin="target/$target/$dir/examples/digests"
            [ "$target" = wasm32-wasip1 ] && bin="$bin.wasm"
            echo "-- $target, $profile ${features:-(f64)}"
            $runner "$bin" || status=1
        done
    done
}

# The host's own target in f32 (the f64 golden cases are in `cargo test --workspace`),
# release, debug and `-C target-cpu=native`, in a target folder of their own so the
# native flags rebuild nothing else.
for flags in "" "-C target-cpu=native"; do
    for profile in release dev; do
        for features in f32 f32,u16 u16; do
            echo "-- host, $profile $features ${flags}"
            RUSTFLAGS="$flags" CARGO_TARGET_DIR=target/cross-host cargo run --quiet \
                -p mps-golden-case --example digests --profile "$profile" \
                --features "$features" || status=1
        done
    done
done

if have qemu-aarch64 qemu-user aarch64; then
    run_on aarch64-unknown-linux-musl qemu-aarch64
fi
if have node nodejs wasm32; then
    run_on wasm32-wasip1 "node --no-warnings tests/cross/wasi.mjs"
fi
exit "$status"
