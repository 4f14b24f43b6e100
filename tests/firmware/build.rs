//! Gives each binary its memory layout: cortex-m-rt's `link.x` includes `memory.x` from
//! the linker's search path (the package folder first, so no file there may be called
//! `memory.x`), so each binary gets its own folder holding its file as `memory.x` (the golden cases: the AN386's 4 MB, `golden.x`; the board example: the
//! 256 KB budget, `board.x`), and relinks when one changes.

use std::{env, fs, path::PathBuf};

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    for (bin, layout) in [("mps-firmware", "golden.x"), ("board", "board.x")] {
        let dir = out.join(bin);
        fs::create_dir_all(&dir).expect("create a layout folder in OUT_DIR");
        fs::copy(layout, dir.join("memory.x")).expect("copy the layout to OUT_DIR");
        println!("cargo:rustc-link-arg-bin={bin}=-L{}", dir.display());
        println!("cargo:rerun-if-changed={layout}");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
