//! Reading a file whole, only when it is a regular file and within a cap the format can
//! need: a device (`/dev/zero`, `/dev/full`), a pipe or a folder given where a file is
//! read is refused, naming it, and so is a file larger than its format's cap, before
//! anything is allocated for it.

use anyhow::{anyhow, bail, Context, Result};
use std::fs::{self, File};
use std::io::Read;
use std::path::Path;

const MIB: u64 = 1 << 20;

/// The most particles a run takes (a case, a `.prof` start); the particle caps below
/// are sized from it.
pub const MAX_PARTICLES: usize = 4_000_000;

/// A case file (TOML) or a polygon file: 64 MiB.
pub const TEXT: u64 = 64 * MIB;
/// A row file (`front.csv`, `probes.csv`, `digests.csv`): 1 GiB.
pub const ROWS: u64 = 1024 * MIB;
/// A snapshot (CSV, VTU) or a `.prof` start: 4 GiB (4 000 000 particles at 1 KiB).
pub const PARTICLES: u64 = 4096 * MIB;
/// A checkpoint: 8 GiB (4 000 000 particles at 256 words, and its case).
pub const CHECKPOINT: u64 = 8192 * MIB;

/// The bytes of the regular file `path`, at most `cap` of them; `what` names it in
/// messages (a key, or what the file is to the command).
pub fn bytes(path: &Path, cap: u64, what: &str) -> Result<Vec<u8>> {
    let mut f = open(path, cap, what)?;
    let mut buf = Vec::new();
    (&mut f)
        .take(cap + 1)
        .read_to_end(&mut buf)
        .with_context(|| format!("{what}: reading {}", path.display()))?;
    if buf.len() as u64 > cap {
        bail!(
            "{what}: {} grew past {cap} bytes while it was read",
            path.display()
        );
    }
    Ok(buf)
}

/// [`bytes`] as UTF-8 text.
pub fn text(path: &Path, cap: u64, what: &str) -> Result<String> {
    String::from_utf8(bytes(path, cap, what)?)
        .map_err(|e| anyhow!("{what}: {} is not UTF-8 text: {e}", path.display()))
}

/// The regular file `path` opened for reading, refused when it is anything else or
/// larger than `cap` bytes.
pub fn open(path: &Path, cap: u64, what: &str) -> Result<File> {
    let meta = fs::metadata(path).with_context(|| format!("{what}: reading {}", path.display()))?;
    if !meta.is_file() {
        bail!(
            "{what}: {} is not a regular file (a device, pipe or folder is not read)",
            path.display()
        );
    }
    if meta.len() > cap {
        bail!(
            "{what}: {} holds {} bytes; a file of this kind holds at most {cap}",
            path.display(),
            meta.len()
        );
    }
    File::open(path).with_context(|| format!("{what}: reading {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_folders_and_large_files_are_refused() {
        let e = bytes(Path::new("/dev/zero"), TEXT, "`x.file`").unwrap_err();
        assert!(format!("{e:#}").contains("not a regular file"), "{e:#}");
        assert!(format!("{e:#}").contains("`x.file`"), "{e:#}");
        let e = bytes(Path::new("."), TEXT, "case").unwrap_err();
        assert!(format!("{e:#}").contains("not a regular file"), "{e:#}");
        let dir = std::env::temp_dir().join(format!("mps-bounded-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let p = dir.join("f.txt");
        fs::write(&p, b"0123456789").unwrap();
        assert_eq!(text(&p, 10, "f").unwrap(), "0123456789");
        let e = bytes(&p, 9, "f").unwrap_err();
        assert!(format!("{e:#}").contains("at most 9"), "{e:#}");
        fs::write(&p, [0xff, 0xfe]).unwrap();
        assert!(format!("{:#}", text(&p, 10, "f").unwrap_err()).contains("UTF-8"));
        fs::remove_dir_all(&dir).unwrap();
    }
}
