//! One writer per output folder, and the files a run owns.
//!
//! A run or resume holds an advisory lock on `DIR/.mps.lock` (the `fs4` crate; the
//! holder's pid is written inside) from before its first file to its end: a second
//! writer is refused at once, naming that pid. The lock dies with the process, so a
//! killed run leaves no stale lock.
//!
//! Every file a run writes into its folder is listed in `DIR/mps-manifest.txt` before it
//! is created ([`own`]; `files::write_atomic` and `files::RowFile::create` call it). A
//! new run into a folder of an earlier run removes exactly the files that run listed,
//! and refuses, without `--force`, a folder holding output files no manifest lists
//! (they might be another tool's, or an old run's that a tool would read as this one's).
//! `mps plot` and `mps export-prof` list what they write into a run's folder too, so
//! the next run removes those as well.

use anyhow::{bail, Context, Result};
use std::collections::BTreeSet;
use std::fs::{self, File, OpenOptions};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The lock file's name.
pub const LOCK: &str = ".mps.lock";
/// The manifest's name.
pub const MANIFEST: &str = "mps-manifest.txt";

/// The files noted in a manifest by this process, so each is listed once.
static NOTED: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());

/// A held output folder: the lock lasts as long as this value.
#[derive(Debug)]
pub struct Claim {
    _lock: File,
    /// The folder.
    pub dir: PathBuf,
}

/// Creates `dir` if needed and takes its lock, or fails naming the holder's pid.
pub fn claim(dir: &Path) -> Result<Claim> {
    fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join(LOCK);
    let mut f = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .with_context(|| format!("opening {}", path.display()))?;
    match fs4::FileExt::try_lock(&f) {
        Ok(()) => {}
        Err(fs4::TryLockError::WouldBlock) => {
            let mut holder = String::new();
            let _ = f.read_to_string(&mut holder);
            let holder = holder.trim();
            let pid = if holder.is_empty() { "unknown" } else { holder };
            bail!(
                "{} is being written by another mps process (pid {pid}): one writer per output folder; wait for it to end or use another --out",
                dir.display()
            );
        }
        Err(fs4::TryLockError::Error(e)) => {
            return Err(e).with_context(|| format!("locking {}", path.display()))
        }
    }
    f.set_len(0)
        .and_then(|()| f.rewind())
        .and_then(|()| write!(f, "{}", std::process::id()))
        .and_then(|()| f.sync_all())
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(Claim {
        _lock: f,
        dir: dir.to_path_buf(),
    })
}

/// Whether `name` is a file an mps run writes and an mps tool would read as the run's
/// (pictures and `.prof` files, which a user makes too, are not: a new run removes
/// those only when a manifest lists them).
pub fn is_output(name: &str) -> bool {
    const FIXED: &[&str] = &[
        "front.csv",
        "digests.csv",
        "probes.csv",
        "summary.json",
        "particles.pvd",
    ];
    FIXED.contains(&name)
        || name.ends_with(".mps-tmp")
        || (name.starts_with("particles_") && (name.ends_with(".csv") || name.ends_with(".vtu")))
        || (name.starts_with("checkpoint_") && name.ends_with(".bin"))
}

/// Readies the claimed folder for a new run: removes the files the last run's manifest
/// lists, refuses (or with `force` removes) output files no manifest lists
/// ([`is_output`]), and starts a fresh manifest for this run. Files that are not mps
/// outputs are left alone, and so is every file in `inputs` (the run's own inputs,
/// compared as canonical paths), listed or not.
pub fn start_new_run(claim: &Claim, force: bool, inputs: &[PathBuf]) -> Result<()> {
    let dir = &claim.dir;
    let manifest = dir.join(MANIFEST);
    let read = |p: &Path| fs::canonicalize(p).is_ok_and(|c| inputs.contains(&c));
    for name in listed(&manifest)? {
        let p = dir.join(&name);
        if p.is_file() && !read(&p) {
            fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
        }
    }
    let mut foreign = Vec::new();
    for entry in fs::read_dir(dir).with_context(|| format!("reading folder {}", dir.display()))? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if entry.file_type()?.is_file() && is_output(&name) && !read(&entry.path()) {
            foreign.push(name);
        }
    }
    foreign.sort();
    if !foreign.is_empty() && !force {
        let shown: Vec<&str> = foreign.iter().take(5).map(String::as_str).collect();
        bail!(
            "{} holds output files that no mps manifest lists ({}{}): a tool would read them as this run's; remove them, use another --out, or pass --force to delete them",
            dir.display(),
            shown.join(", "),
            if foreign.len() > 5 {
                format!(" and {} more", foreign.len() - 5)
            } else {
                String::new()
            }
        );
    }
    for name in &foreign {
        let p = dir.join(name);
        fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
    }
    NOTED
        .lock()
        .map_err(|_| anyhow::anyhow!("manifest registry poisoned"))?
        .retain(|k| !k.starts_with(&manifest));
    super::durable::replace(
        &manifest,
        b"# files written by mps into this folder; the next run into it removes them\n",
    )
}

/// The file names a manifest lists (none when it does not exist).
pub fn listed(manifest: &Path) -> Result<Vec<String>> {
    if fs::symlink_metadata(manifest).is_err() {
        return Ok(Vec::new());
    }
    let text = crate::bounded::text(manifest, crate::bounded::TEXT, "the folder's manifest")?;
    Ok(text
        .lines()
        .map(str::trim)
        // Only plain names inside the folder: a manifest cannot point elsewhere.
        .filter(|l| !l.is_empty() && !l.starts_with('#') && !l.contains(['/', '\\']) && *l != "..")
        .map(str::to_string)
        .collect())
}

/// Lists `path` in the manifest of its folder, if that folder has one, before the file
/// is created. Durable (synced) so a kill right after leaves it listed.
pub fn own(path: &Path) -> Result<()> {
    let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return Ok(());
    };
    if name == MANIFEST {
        return Ok(());
    }
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let manifest = dir.join(MANIFEST);
    if !manifest.is_file() {
        return Ok(());
    }
    let key = manifest.join(&name);
    let mut noted = NOTED
        .lock()
        .map_err(|_| anyhow::anyhow!("manifest registry poisoned"))?;
    if noted.contains(&key) {
        return Ok(());
    }
    if !listed(&manifest)?.contains(&name) {
        let mut f = OpenOptions::new()
            .append(true)
            .open(&manifest)
            .with_context(|| format!("opening {}", manifest.display()))?;
        writeln!(f, "{name}")
            .and_then(|()| f.sync_data())
            .with_context(|| format!("writing {}", manifest.display()))?;
    }
    noted.insert(key);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("mps-folder-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_second_claim_is_refused_naming_the_holder() {
        let d = scratch("lock");
        let first = claim(&d).unwrap();
        let e = claim(&d).unwrap_err().to_string();
        assert!(e.contains(&format!("pid {}", std::process::id())), "{e}");
        drop(first);
        claim(&d).unwrap();
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_new_run_removes_what_the_manifest_lists_and_refuses_unlisted_outputs() {
        let d = scratch("manifest");
        let c = claim(&d).unwrap();
        start_new_run(&c, false, &[]).unwrap();
        super::super::files::write_atomic(&d.join("summary.json"), b"{}").unwrap();
        fs::write(d.join("notes.txt"), "mine").unwrap();
        start_new_run(&c, false, &[]).unwrap();
        assert!(!d.join("summary.json").exists(), "listed output removed");
        assert!(
            d.join("notes.txt").exists(),
            "a file that is not an output stays"
        );
        fs::write(d.join("front.csv"), "t\n").unwrap(); // not listed
        let e = start_new_run(&c, false, &[]).unwrap_err().to_string();
        assert!(e.contains("front.csv") && e.contains("--force"), "{e}");
        start_new_run(&c, true, &[]).unwrap();
        assert!(!d.join("front.csv").exists());
        // A manifest naming a path outside the folder is not followed.
        fs::write(d.join(MANIFEST), "../outside.txt\n").unwrap();
        fs::write(d.parent().unwrap().join("outside.txt"), "keep").unwrap();
        start_new_run(&c, false, &[]).unwrap();
        assert!(d.parent().unwrap().join("outside.txt").exists());
        fs::remove_file(d.parent().unwrap().join("outside.txt")).unwrap();
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_new_run_keeps_its_inputs_and_the_users_pictures() {
        let d = scratch("inputs");
        let c = claim(&d).unwrap();
        start_new_run(&c, false, &[]).unwrap();
        let prof = d.join("restart.prof");
        super::super::files::write_atomic(&prof, b"0 1\n").unwrap(); // listed
        fs::write(d.join("mine.png"), "picture").unwrap(); // not listed
        fs::write(d.join("front.csv"), "t\n").unwrap(); // not listed
        let inputs = [fs::canonicalize(&prof).unwrap()];
        start_new_run(&c, true, &inputs).unwrap();
        assert!(prof.exists(), "the run's own input stays");
        assert!(
            d.join("mine.png").exists(),
            "an unlisted picture stays, even with force"
        );
        assert!(
            !d.join("front.csv").exists(),
            "an unlisted run output goes with force"
        );
        fs::remove_dir_all(&d).unwrap();
    }
}
