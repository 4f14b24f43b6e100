//! The two ways the host writes a file: whole and atomically, or row by row.

use super::durable;
use anyhow::{Context, Result};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` so that neither a kill nor a power cut leaves a partial
/// file ([`durable::replace`]); in a run's folder the file is listed in its manifest
/// first ([`super::folder::own`]). Errors name the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    super::folder::own(path)?;
    durable::replace(path, bytes)
}

/// [`write_atomic`] with the bytes streamed by `write` ([`durable::replace_with`]).
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<()> {
    super::folder::own(path)?;
    durable::replace_with(path, write)
}

/// A CSV file that grows by whole rows: each row goes to the file in one `write` call
/// (no buffering across rows), so a kill leaves only whole rows (readers drop a last row
/// without its newline), and the byte length after each row is known (checkpoints
/// record it; `mps resume` cuts the file back to it).
#[derive(Debug)]
pub struct RowFile {
    file: File,
    path: PathBuf,
    len: u64,
}

impl RowFile {
    /// Creates `path` (emptied) with `header` as its first line.
    pub fn create(path: &Path, header: &str) -> Result<Self> {
        super::folder::own(path)?;
        let file = File::create(path).with_context(|| format!("creating {}", path.display()))?;
        let mut f = RowFile {
            file,
            path: path.to_path_buf(),
            len: 0,
        };
        f.row(header)?;
        Ok(f)
    }

    /// Opens `path` for appending after cutting it to `len` bytes (what it held at a
    /// checkpoint); a file shorter than that was damaged.
    pub fn resume(path: &Path, len: u64) -> Result<Self> {
        let file = OpenOptions::new()
            .append(true)
            .open(path)
            .with_context(|| format!("opening {}", path.display()))?;
        let have = file.metadata()?.len();
        if have < len {
            return Err(crate::exit::tag(
                crate::exit::Exit::BadInput,
                anyhow::anyhow!(
                    "{} has {have} bytes, fewer than the {len} it had at the checkpoint: the folder was changed since",
                    path.display()
                ),
            ));
        }
        file.set_len(len)
            .with_context(|| format!("truncating {}", path.display()))?;
        Ok(RowFile {
            file,
            path: path.to_path_buf(),
            len,
        })
    }

    /// Appends `line` and a newline in one write.
    pub fn row(&mut self, line: &str) -> Result<()> {
        let mut bytes = Vec::with_capacity(line.len() + 1);
        bytes.extend_from_slice(line.as_bytes());
        bytes.push(b'\n');
        self.file
            .write_all(&bytes)
            .with_context(|| format!("writing {}", self.path.display()))?;
        self.len += bytes.len() as u64;
        Ok(())
    }

    /// Bytes written so far.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether nothing was written (not even a header).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Makes the rows so far durable (before a checkpoint records the length).
    pub fn sync(&self) -> Result<()> {
        self.file
            .sync_data()
            .with_context(|| format!("syncing {}", self.path.display()))
    }
}
