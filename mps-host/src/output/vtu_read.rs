//! Reads back the `.vtu` snapshots [`super::vtk`] writes (plain or zlib-compressed), so
//! that `mps plot` works on runs written without CSV snapshots.

use super::snapshot::Snapshot;
use anyhow::{bail, Context, Result};
use base64::Engine as _;
use mps_nostd::Kind;
use std::io::Read as _;
use std::path::Path;

const B64: base64::engine::GeneralPurpose = base64::engine::general_purpose::STANDARD;

/// Base64 characters that encode `bytes` bytes (with padding).
fn b64_len(bytes: usize) -> usize {
    bytes.div_ceil(3) * 4
}

fn u64s(bytes: &[u8]) -> Vec<u64> {
    bytes
        .chunks_exact(8)
        .map(|c| u64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect()
}

/// The raw bytes of one binary data array's text.
fn decode(text: &str, compressed: bool) -> Result<Vec<u8>> {
    let text: String = text.split_whitespace().collect();
    if !compressed {
        let all = B64.decode(&text).context("bad base64")?;
        let n = u64s(all.get(..8).context("array shorter than its header")?)[0] as usize;
        return all
            .get(8..8 + n)
            .map(<[u8]>::to_vec)
            .context("array shorter than its byte count");
    }
    let first = text
        .get(..b64_len(24))
        .context("array shorter than its header")?;
    let blocks = u64s(&B64.decode(first).context("bad base64")?)[0] as usize;
    if blocks > text.len() / 8 {
        bail!(
            "a header of {blocks} blocks in an array of {} characters",
            text.len()
        );
    }
    let head_len = b64_len(8 * (3 + blocks));
    let head = u64s(
        &B64.decode(
            text.get(..head_len)
                .context("array shorter than its header")?,
        )
        .context("bad base64")?,
    );
    let body = B64.decode(&text[head_len..]).context("bad base64")?;
    let mut raw = Vec::new();
    let mut at = 0usize;
    for &size in &head[3..3 + blocks] {
        let z = body
            .get(at..at + size as usize)
            .context("array shorter than its blocks")?;
        // A block inflates to at most the header's block size: no zlib bomb.
        let got = flate2::read::ZlibDecoder::new(z)
            .take(head[1] + 1)
            .read_to_end(&mut raw)
            .context("bad zlib block")?;
        if got as u64 > head[1] {
            bail!(
                "a zlib block inflates past the header's block size of {} bytes",
                head[1]
            );
        }
        at += size as usize;
    }
    Ok(raw)
}

fn f64s(raw: &[u8]) -> Vec<f64> {
    raw.chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
        .collect()
}

/// The snapshot in the `.vtu` file at `path`.
pub fn read_vtu(path: &Path) -> Result<Snapshot> {
    let text = crate::bounded::text(path, crate::bounded::PARTICLES, "snapshot")?;
    parse(&text)
        .with_context(|| format!("reading {}", path.display()))?
        .checked(&path.display().to_string())
}

/// The snapshot in the `.vtu` text `text`.
pub fn parse(text: &str) -> Result<Snapshot> {
    let doc = roxmltree::Document::parse(text).context("not XML")?;
    let compressed = doc.root_element().attribute("compressor").is_some();
    let array = |name: &str, parent: &str| -> Result<Vec<u8>> {
        let a = doc
            .descendants()
            .filter(|e| e.has_tag_name("DataArray"))
            .find(|e| {
                e.attribute("Name").unwrap_or("") == name
                    && e.parent_element().is_some_and(|p| p.has_tag_name(parent))
            })
            .with_context(|| format!("no data array `{name}`"))?;
        decode(a.text().unwrap_or(""), compressed).with_context(|| format!("array `{name}`"))
    };
    let codes: Vec<i32> = array("kind", "PointData")?
        .chunks_exact(4)
        .map(|c| i32::from_le_bytes(c.try_into().unwrap_or([0; 4])))
        .collect();
    if let Some(c) = codes.iter().find(|c| !(0..=3).contains(*c)) {
        bail!("kind {c} is not 0, 1, 2 or 3");
    }
    let kinds: Vec<Kind> = codes.iter().map(|&c| Kind::from_code(c as u32)).collect();
    let n = kinds.len();
    let vel = f64s(&array("velocity", "PointData")?);
    let pts = f64s(&array("", "Points")?);
    // A 2D snapshot writes 0 for z and w: a file with any other third component is 3D.
    let (z, w): (Vec<f64>, Vec<f64>) = (
        pts.iter().skip(2).step_by(3).copied().collect(),
        vel.iter().skip(2).step_by(3).copied().collect(),
    );
    let planar = z.iter().chain(&w).all(|&c| c == 0.0);
    let (z, w) = if planar { Default::default() } else { (z, w) };
    let s = Snapshot {
        kind: kinds,
        x: pts.iter().step_by(3).copied().collect(),
        y: pts.iter().skip(1).step_by(3).copied().collect(),
        z,
        w,
        u: vel.iter().step_by(3).copied().collect(),
        v: vel.iter().skip(1).step_by(3).copied().collect(),
        p: f64s(&array("pressure", "PointData")?),
        n: f64s(&array("number_density", "PointData")?),
        surface: array("surface", "PointData")?
            .iter()
            .map(|&b| b != 0)
            .collect(),
    };
    let lens = [
        s.x.len(),
        s.y.len(),
        s.u.len(),
        s.v.len(),
        s.p.len(),
        s.n.len(),
    ];
    if lens.iter().any(|&l| l != n) || s.surface.len() != n {
        bail!("arrays of different lengths ({n} kinds; {lens:?})");
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::vtk::vtu;

    #[test]
    fn plain_and_compressed_vtu_read_back_exactly() {
        let snap = Snapshot::sample();
        for compress in [false, true] {
            assert_eq!(
                parse(&vtu(&snap, 0.5, compress)).unwrap(),
                snap,
                "{compress}"
            );
        }
        assert_eq!(
            parse(&vtu(&Snapshot::default(), 0.0, true)).unwrap().len(),
            0
        );
        let mut deep = Snapshot::sample();
        deep.z = vec![0.05, 0.15, 0.25, 0.35, 0.45];
        deep.w = vec![0.0, 0.0, 0.0, 0.0, -1.5];
        assert_eq!(parse(&vtu(&deep, 0.5, true)).unwrap(), deep, "3D");
    }

    #[test]
    fn compression_spans_blocks_and_shrinks_the_file() {
        // 40 000 particles: 320 kB per Float64 array, ten zlib blocks each.
        let n = 40_000;
        let snap = Snapshot {
            kind: vec![Kind::Fluid; n],
            x: (0..n).map(|i| (i % 200) as f64 * 0.01).collect(),
            y: (0..n).map(|i| (i / 200) as f64 * 0.01).collect(),
            z: Vec::new(),
            w: Vec::new(),
            u: vec![0.0; n],
            v: vec![-0.5; n],
            p: (0..n).map(|i| 9810.0 * (i / 200) as f64 * 0.01).collect(),
            n: vec![6.5; n],
            surface: (0..n).map(|i| i / 200 == 199).collect(),
        };
        let (plain, packed) = (vtu(&snap, 1.0, false), vtu(&snap, 1.0, true));
        assert!(packed.contains("compressor=\"vtkZLibDataCompressor\""));
        assert!(
            packed.len() * 3 < plain.len(),
            "{} vs {}",
            packed.len(),
            plain.len()
        );
        assert_eq!(parse(&packed).unwrap(), snap);
    }
}
