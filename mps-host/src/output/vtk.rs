//! ParaView output: one `particles_NNNNNN.vtu` (VTK XML UnstructuredGrid, one vertex
//! cell per particle, base64 inline binary data) per snapshot, and `particles.pvd`
//! listing every snapshot with its time.

use super::files::write_atomic;
use super::snapshot::Snapshot;
use anyhow::{Context, Result};
use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};

/// Bytes per zlib block of a compressed array (VTK's own default).
const BLOCK: usize = 1 << 15;

/// Standard base64 with padding.
pub fn base64(bytes: &[u8]) -> String {
    use base64::Engine as _;
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// The base64 text of one binary data array: uncompressed, a UInt64 byte count then the
/// raw values, encoded together; compressed (`vtkZLibDataCompressor`), the UInt64 header
/// `[blocks, block size, last block size, compressed size of each block]` encoded on its
/// own, then the zlib blocks encoded together.
fn encode_array(raw: &[u8], compress: bool) -> String {
    if !compress {
        let mut block = Vec::with_capacity(raw.len() + 8);
        block.extend_from_slice(&(raw.len() as u64).to_le_bytes());
        block.extend_from_slice(raw);
        return base64(&block);
    }
    let chunks: Vec<&[u8]> = raw.chunks(BLOCK).collect();
    let last = chunks.last().map_or(0, |c| c.len());
    let mut header = vec![chunks.len() as u64, BLOCK as u64, last as u64];
    let mut body = Vec::new();
    for c in &chunks {
        let z = zlib(c);
        header.push(z.len() as u64);
        body.extend_from_slice(&z);
    }
    let header: Vec<u8> = header.iter().flat_map(|w| w.to_le_bytes()).collect();
    base64(&header) + &base64(&body)
}

/// `bytes` zlib-compressed (default level).
fn zlib(bytes: &[u8]) -> Vec<u8> {
    use std::io::Write as _;
    let mut e = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    // Writing into a Vec cannot fail.
    let _ = e.write_all(bytes);
    e.finish().unwrap_or_default()
}

/// One `<DataArray format="binary">` of `raw` little-endian values.
fn data_array(
    out: &mut dyn io::Write,
    (ty, name, comps): (&str, &str, usize),
    raw: &[u8],
    compress: bool,
) -> io::Result<()> {
    write!(out, "        <DataArray type=\"{ty}\"")?;
    if !name.is_empty() {
        write!(out, " Name=\"{name}\"")?;
    }
    if comps != 1 {
        write!(out, " NumberOfComponents=\"{comps}\"")?;
    }
    writeln!(out, " format=\"binary\">")?;
    writeln!(out, "          {}", encode_array(raw, compress))?;
    out.write_all(b"        </DataArray>\n")
}

fn le_f64(values: impl Iterator<Item = f64>) -> Vec<u8> {
    values.flat_map(f64::to_le_bytes).collect()
}

/// The text of a `.vtu` file of `snap` at time `time`, its arrays zlib-compressed
/// when `compress`. Point data: `id` (the particle's index, constant through the run,
/// for ParaView's particle paths), `kind`, `velocity`, `pressure`, `number_density`,
/// `surface`.
pub fn write_vtu(
    snap: &Snapshot,
    time: f64,
    compress: bool,
    out: &mut dyn io::Write,
) -> io::Result<()> {
    let n = snap.len();
    out.write_all(b"<?xml version=\"1.0\"?>\n")?;
    let compressor = if compress {
        " compressor=\"vtkZLibDataCompressor\""
    } else {
        ""
    };
    writeln!(
        out,
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"{compressor}>"
    )?;
    let array = |out: &mut dyn io::Write, ty: &str, name: &str, comps: usize, raw: &[u8]| {
        data_array(out, (ty, name, comps), raw, compress)
    };
    out.write_all(b"  <UnstructuredGrid>\n    <FieldData>\n")?;
    writeln!(
        out,
        "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{time:e}</DataArray>"
    )?;
    out.write_all(b"    </FieldData>\n")?;
    writeln!(
        out,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
    )?;
    out.write_all(b"      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n")?;
    let ids: Vec<u8> = (0..n as i64).flat_map(i64::to_le_bytes).collect();
    array(out, "Int64", "id", 1, &ids)?;
    let kind: Vec<u8> = snap
        .kind
        .iter()
        .flat_map(|k| (k.code() as i32).to_le_bytes())
        .collect();
    array(out, "Int32", "kind", 1, &kind)?;
    // The third components: z and w in 3D, 0 in 2D.
    let third = |a: &[f64], i: usize| a.get(i).copied().unwrap_or(0.0);
    let vel = le_f64((0..n).flat_map(|i| [snap.u[i], snap.v[i], third(&snap.w, i)]));
    array(out, "Float64", "velocity", 3, &vel)?;
    array(
        out,
        "Float64",
        "pressure",
        1,
        &le_f64(snap.p.iter().copied()),
    )?;
    array(
        out,
        "Float64",
        "number_density",
        1,
        &le_f64(snap.n.iter().copied()),
    )?;
    let surf: Vec<u8> = snap.surface.iter().map(|&b| u8::from(b)).collect();
    array(out, "UInt8", "surface", 1, &surf)?;
    out.write_all(b"      </PointData>\n      <Points>\n")?;
    let pts = le_f64((0..n).flat_map(|i| [snap.x[i], snap.y[i], third(&snap.z, i)]));
    array(out, "Float64", "", 3, &pts)?;
    out.write_all(b"      </Points>\n      <Cells>\n")?;
    let conn: Vec<u8> = (0..n as i64).flat_map(i64::to_le_bytes).collect();
    array(out, "Int64", "connectivity", 1, &conn)?;
    let offs: Vec<u8> = (1..=n as i64).flat_map(i64::to_le_bytes).collect();
    array(out, "Int64", "offsets", 1, &offs)?;
    // 1 = VTK_VERTEX.
    array(out, "UInt8", "types", 1, &vec![1u8; n])?;
    out.write_all(b"      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n")
}

/// [`write_vtu`] into a string (the tests' reading of what a run writes).
#[cfg(test)]
pub(crate) fn vtu(snap: &Snapshot, time: f64, compress: bool) -> String {
    let mut bytes = Vec::new();
    write_vtu(snap, time, compress, &mut bytes).expect("writing into memory does not fail");
    String::from_utf8(bytes).expect("the VTU text is ASCII")
}

/// The text of a `.pvd` collection of `(time, file name)` entries.
pub fn pvd(entries: &[(f64, String)]) -> String {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, f) in entries {
        let _ = writeln!(
            out,
            "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{f}\"/>"
        );
    }
    out.push_str("  </Collection>\n</VTKFile>\n");
    out
}

/// Name of the collection file written by [`Collection::finish`].
pub const PVD_NAME: &str = "particles.pvd";

/// The `.pvd` collection of a run's VTU snapshots.
#[derive(Clone, Debug, Default)]
pub struct Collection {
    /// `(time, file name)` of each snapshot written.
    pub entries: Vec<(f64, String)>,
}

impl Collection {
    /// Writes `dir/particles.pvd` listing every snapshot written (nothing if none).
    pub fn finish(&self, dir: &Path) -> Result<()> {
        if self.entries.is_empty() {
            return Ok(());
        }
        write_atomic(&dir.join(PVD_NAME), pvd(&self.entries).as_bytes())
    }
}

/// The step number `NNNNNN` of a `particles_NNNNNN.<ext>` path.
pub fn snapshot_step(path: &Path) -> Option<u64> {
    let stem = path.file_stem()?.to_str()?;
    stem.strip_prefix("particles_")?.parse().ok()
}

/// The simulated time of the snapshot `path` (`particles_NNNNNN.csv`): from the
/// `particles.pvd` beside it, else `NNNNNN * dt` with `dt` from the `summary.json`
/// beside it (exact for fixed-step runs only); `None` if neither is there.
pub fn snapshot_time(path: &Path) -> Option<f64> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let step = snapshot_step(path)?;
    let vtu_name = format!("particles_{step:06}.vtu");
    if let Ok(text) = crate::bounded::text(&dir.join(PVD_NAME), crate::bounded::TEXT, PVD_NAME) {
        for line in text.lines() {
            if line.contains(&format!("file=\"{vtu_name}\"")) {
                let t = line.split("timestep=\"").nth(1)?.split('"').next()?;
                if let Ok(t) = t.parse() {
                    return Some(t);
                }
            }
        }
    }
    let text =
        crate::bounded::text(&dir.join("summary.json"), crate::bounded::TEXT, "summary").ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    let dt = json.pointer("/parameters/time/dt")?.as_f64()?;
    Some(step as f64 * dt)
}

/// The snapshots in `dir`, sorted by step: each step's `particles_NNNNNN.csv`, or its
/// `.vtu` when the run wrote no CSV snapshots (`output.csv_snapshots = false`).
pub fn snapshot_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut v: Vec<(u64, bool, PathBuf)> = std::fs::read_dir(dir)
        .with_context(|| format!("reading folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter_map(|p| {
            let vtu = match p.extension()?.to_str()? {
                "csv" => false,
                "vtu" => true,
                _ => return None,
            };
            snapshot_step(&p).map(|k| (k, vtu, p))
        })
        .collect();
    v.sort();
    v.dedup_by_key(|(k, _, _)| *k);
    Ok(v.into_iter().map(|(_, _, p)| p).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode64(s: &str) -> Vec<u8> {
        use base64::Engine as _;
        base64::engine::general_purpose::STANDARD
            .decode(s.trim())
            .unwrap()
    }

    #[test]
    fn base64_known_values() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(decode64("Zm9vYg=="), b"foob");
    }

    #[test]
    fn vtu_parses_back_with_declared_lengths() {
        let snap = Snapshot::sample();
        let n = snap.len();
        let text = vtu(&snap, 0.125, false);
        let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "VTKFile");
        assert_eq!(root.attribute("type"), Some("UnstructuredGrid"));
        assert_eq!(root.attribute("header_type"), Some("UInt64"));
        let piece = doc
            .descendants()
            .find(|e| e.has_tag_name("Piece"))
            .expect("Piece");
        assert_eq!(piece.attribute("NumberOfPoints"), Some("5"));
        assert_eq!(piece.attribute("NumberOfCells"), Some("5"));
        let time = doc
            .descendants()
            .find(|e| e.attribute("Name") == Some("TimeValue"))
            .expect("TimeValue");
        assert_eq!(time.text().unwrap().trim().parse::<f64>().unwrap(), 0.125);

        let mut seen = Vec::new();
        for a in piece.descendants().filter(|e| e.has_tag_name("DataArray")) {
            assert_eq!(a.attribute("format"), Some("binary"));
            let size = match a.attribute("type").unwrap() {
                "Int32" => 4,
                "Float64" | "Int64" => 8,
                "UInt8" => 1,
                t => panic!("unexpected type {t}"),
            };
            let comps: usize = a
                .attribute("NumberOfComponents")
                .map_or(1, |c| c.parse().unwrap());
            let raw = decode64(a.text().unwrap());
            let declared = u64::from_le_bytes(raw[..8].try_into().unwrap()) as usize;
            assert_eq!(declared, raw.len() - 8, "header byte count");
            assert_eq!(declared, n * comps * size, "{:?}", a.attribute("Name"));
            let parent = a.parent_element().unwrap().tag_name().name().to_string();
            seen.push((parent, a.attribute("Name").unwrap_or("").to_string(), raw));
        }
        let get = |name: &str| &seen.iter().find(|s| s.1 == name).unwrap().2[8..];
        let names: Vec<&str> = seen.iter().map(|s| s.1.as_str()).collect();
        assert_eq!(
            names,
            [
                "id",
                "kind",
                "velocity",
                "pressure",
                "number_density",
                "surface",
                "",
                "connectivity",
                "offsets",
                "types"
            ]
        );
        let kinds: Vec<i32> = get("kind")
            .chunks(4)
            .map(|c| i32::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(kinds, [0, 1, 2, 3, 0]);
        let pts: Vec<f64> = get("")
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(&pts[12..15], &[0.4, 1.4, 0.0]);
        assert_eq!(get("surface"), &[0, 0, 0, 0, 1]);
        assert_eq!(get("types"), &[1; 5]);
        let offsets: Vec<i64> = get("offsets")
            .chunks(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(offsets, [1, 2, 3, 4, 5]);
    }

    #[test]
    fn empty_vtu_is_well_formed() {
        let text = vtu(&Snapshot::default(), 0.0, false);
        roxmltree::Document::parse(&text).expect("well-formed XML");
        let text = vtu(&Snapshot::default(), 0.0, true);
        roxmltree::Document::parse(&text).expect("well-formed XML");
    }

    #[test]
    fn pvd_lists_entries_and_gives_snapshot_times() {
        let dir = std::env::temp_dir().join(format!("mps-vtk-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut s = Collection::default();
        s.entries.push((0.0, "particles_000000.vtu".into()));
        s.entries.push((0.04, "particles_000160.vtu".into()));
        s.finish(&dir).unwrap();
        let text = std::fs::read_to_string(dir.join(PVD_NAME)).unwrap();
        let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
        let sets: Vec<_> = doc
            .descendants()
            .filter(|e| e.has_tag_name("DataSet"))
            .map(|e| {
                (
                    e.attribute("timestep").unwrap().parse::<f64>().unwrap(),
                    e.attribute("file").unwrap().to_string(),
                )
            })
            .collect();
        assert_eq!(sets, s.entries);
        assert_eq!(snapshot_time(&dir.join("particles_000160.csv")), Some(0.04));
        assert_eq!(snapshot_time(&dir.join("particles_000007.csv")), None);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
