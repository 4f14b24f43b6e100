//! One input file of a run and its hash: what a run's provenance lists and a
//! checkpoint carries, so that a resume can tell an input that changed since.

use serde::Serialize;
use sha2::{Digest, Sha256};
use std::path::Path;

/// One input file of a run and its hash.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Input {
    /// What it was to the run: `case`, `initial`, `polygon`, `checkpoint`.
    pub role: String,
    /// The path as given, or `bundled:NAME` for a bundled case.
    pub path: String,
    /// Bytes.
    pub bytes: u64,
    /// SHA-256, hex.
    pub sha256: String,
}

impl Input {
    /// The input `bytes` known as `path`.
    pub fn of_bytes(role: &str, path: &str, bytes: &[u8]) -> Self {
        Input {
            role: role.into(),
            path: path.into(),
            bytes: bytes.len() as u64,
            sha256: sha256_hex(bytes),
        }
    }

    /// The input file at `path`, hashed as it is read (in blocks: the file is never held
    /// whole); only a regular file is read ([`crate::bounded::open`]).
    pub fn of_file(role: &str, path: &Path) -> anyhow::Result<Self> {
        use std::io::Read;
        let what = format!("the {role} input");
        let mut f = crate::bounded::open(path, crate::bounded::CHECKPOINT, &what)?;
        let (mut h, mut n, mut block) = (Sha256::new(), 0u64, vec![0u8; 1 << 16]);
        loop {
            let k = f
                .read(&mut block)
                .map_err(|e| anyhow::anyhow!("reading {} to hash it: {e}", path.display()))?;
            if k == 0 {
                break;
            }
            h.update(&block[..k]);
            n += k as u64;
        }
        Ok(Input {
            role: role.into(),
            path: path.to_string_lossy().into_owned(),
            bytes: n,
            sha256: hex(&h.finalize()),
        })
    }
}

/// SHA-256 of `bytes` as lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(digest: &[u8]) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sha256_of_abc_is_the_fips_value() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
