//! The durable write under every file mps replaces whole: a temporary file, synced,
//! renamed over the target, the folder synced.

use anyhow::{Context, Result};
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` so that neither a kill nor a power cut leaves a partial
/// file: into `<path>.mps-tmp`, `sync_all`, renamed over `path`, then the folder synced
/// (so the rename itself is durable). Errors name the file.
pub fn replace(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    let mut f = File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
    f.write_all(bytes)
        .and_then(|()| f.sync_all())
        .with_context(|| format!("writing {}", tmp.display()))?;
    drop(f);
    fs::rename(&tmp, path)
        .with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))?;
    sync_folder(path)
}

/// The temporary name [`replace`] writes through: `<path>.mps-tmp` (a suffix no
/// other tool uses, so `mps resume` deletes only its own leftovers).
pub fn temp_path(path: &Path) -> PathBuf {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".mps-tmp");
    PathBuf::from(tmp)
}

/// Syncs the folder holding `path`, so that a rename or a new file in it survives a
/// power cut (a no-op where folders cannot be opened).
pub fn sync_folder(path: &Path) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    #[cfg(unix)]
    File::open(dir)
        .and_then(|d| d.sync_all())
        .with_context(|| format!("syncing folder {}", dir.display()))?;
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}
