//! Checkpoint files of a run: `DIR/checkpoint_NNNNNN.bin` (NNNNNN = step), written
//! atomically every `time.checkpoint_every` steps, read by `mps resume DIR`.
//!
//! A file is self-contained: the case as run (TOML text), the input files the run read
//! with their hashes (a resume checks them and needs none that it does not read), the
//! host's loop state (the next output times, CG statistics, the byte lengths of
//! `front.csv` and `digests.csv` at the checkpoint, the snapshots written so far) and
//! the core's word stream of [`mps_nostd::Solver::save_state`]. Everything is
//! little-endian `u64` words:
//!
//! ```text
//! MAGIC, VERSION, case text bytes L, ceil(L/8) words of text (zero-padded),
//! inputs text bytes I, ceil(I/8) words (one line per input: role, bytes, SHA-256,
//! path, tab-separated), host words (H, then H words, see `HostState`), core words (C,
//! then C words), FNV-1a checksum of all the words before it
//! ```
//!
//! The two newest checkpoints are kept; `mps resume` takes the newest that reads back
//! whole (a damaged one is reported and skipped). Neither direction holds the core's
//! words in memory: they are streamed from the solver into the file ([`write()`]), and
//! on reading the file is checked in one pass and its core words read in a second as
//! the solver takes them ([`CoreWords::File`]).

use crate::input::Input;
use anyhow::{bail, Context, Result};
use mps_nostd::digest::Fnv1a;
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// First word of a checkpoint file: `"MPSRUN\0\0"` read as little-endian.
pub const MAGIC: u64 = u64::from_le_bytes(*b"MPSRUN\0\0");
/// Version of the host part of the file.
pub const VERSION: u64 = 4;
/// Checkpoints kept in the output folder (older ones are deleted).
pub const KEEP: usize = 2;

/// The host's loop state at a checkpoint.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HostState {
    /// Time of the next `front.csv` row.
    pub next_out: f64,
    /// Time of the next snapshot.
    pub next_snap: f64,
    /// Sum of CG iterations over the steps done.
    pub cg_sum: u64,
    /// Largest CG iterations of a step.
    pub cg_max: u64,
    /// Steps whose deflation could not be built.
    pub coarse_fallbacks: u64,
    /// Wall-clock seconds of the step loop before this checkpoint.
    pub wall_seconds: f64,
    /// Bytes of `front.csv` at the checkpoint.
    pub front_len: u64,
    /// Bytes of `digests.csv` at the checkpoint (0 when not written).
    pub digests_len: u64,
    /// `--digest-every` of the run.
    pub digest_every: u64,
    /// `(time, step)` of every snapshot written so far.
    pub snapshots: Vec<(f64, u64)>,
    /// Bytes of `probes.csv` at the checkpoint (0 when not written).
    pub probes_len: u64,
    /// Impulse of each wall load so far.
    pub impulses: Vec<f64>,
}

impl HostState {
    fn words(&self) -> Vec<u64> {
        let mut w = vec![
            self.next_out.to_bits(),
            self.next_snap.to_bits(),
            self.cg_sum,
            self.cg_max,
            self.coarse_fallbacks,
            self.wall_seconds.to_bits(),
            self.front_len,
            self.digests_len,
            self.digest_every,
            self.snapshots.len() as u64,
        ];
        for &(t, k) in &self.snapshots {
            w.push(t.to_bits());
            w.push(k);
        }
        w.push(self.probes_len);
        w.push(self.impulses.len() as u64);
        w.extend(self.impulses.iter().map(|v| v.to_bits()));
        w
    }

    fn from_words(w: &[u64]) -> Result<Self> {
        let bad = || anyhow::anyhow!("host section has {} words, inconsistent", w.len());
        let snaps = *w.get(9).ok_or_else(bad)? as usize;
        let after = 10 + 2 * snaps;
        let n_imp = *w.get(after + 1).ok_or_else(bad)? as usize;
        if w.len() != after + 2 + n_imp {
            return Err(bad());
        }
        Ok(HostState {
            next_out: f64::from_bits(w[0]),
            next_snap: f64::from_bits(w[1]),
            cg_sum: w[2],
            cg_max: w[3],
            coarse_fallbacks: w[4],
            wall_seconds: f64::from_bits(w[5]),
            front_len: w[6],
            digests_len: w[7],
            digest_every: w[8],
            snapshots: w[10..after]
                .chunks(2)
                .map(|c| (f64::from_bits(c[0]), c[1]))
                .collect(),
            probes_len: w[after],
            impulses: w[after + 2..].iter().map(|&b| f64::from_bits(b)).collect(),
        })
    }
}

/// One checkpoint: the case text, the host state and the core's words.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// The case as run, as TOML.
    pub case_text: String,
    /// The files the run read besides its case and checkpoints, with their hashes.
    pub inputs: Vec<Input>,
    /// The host's loop state.
    pub host: HostState,
    /// The core's stream ([`mps_nostd::Solver::save_state`]).
    pub core: CoreWords,
}

/// What a checkpoint holds besides the core's words, borrowed from the run that writes
/// it.
#[derive(Clone, Copy, Debug)]
pub struct Head<'a> {
    /// The case as run, as TOML.
    pub case_text: &'a str,
    /// The files the run read besides its case and checkpoints.
    pub inputs: &'a [Input],
    /// The host's loop state.
    pub host: &'a HostState,
}

/// Little-endian words into a writer, summed as they go; the first write error is kept.
struct Encoder<'w> {
    out: &'w mut dyn Write,
    sum: Fnv1a,
    error: Option<std::io::Error>,
}

impl Encoder<'_> {
    fn word(&mut self, x: u64) {
        self.sum.word(x);
        if self.error.is_none() {
            if let Err(e) = self.out.write_all(&x.to_le_bytes()) {
                self.error = Some(e);
            }
        }
    }

    /// The length of `text` in bytes and its bytes in words, zero-padded.
    fn text(&mut self, text: &str) {
        let text = text.as_bytes();
        self.word(text.len() as u64);
        for chunk in text.chunks(8) {
            let mut b = [0u8; 8];
            b[..chunk.len()].copy_from_slice(chunk);
            self.word(u64::from_le_bytes(b));
        }
    }
}

/// Streams a checkpoint into `out` word by word (nothing of the size of the core's
/// state is built in memory): the head, `core_len`, then the `core_len` words that
/// `core` passes to its sink, then the checksum. A `core` that passes another number
/// of words is an error.
pub fn encode_to(
    head: &Head,
    core_len: usize,
    core: impl FnOnce(&mut dyn FnMut(u64)),
    out: &mut dyn Write,
) -> std::io::Result<()> {
    let mut e = Encoder {
        out,
        sum: Fnv1a::default(),
        error: None,
    };
    e.word(MAGIC);
    e.word(VERSION);
    e.text(head.case_text);
    let inputs: String = (head.inputs.iter())
        .map(|i| format!("{}\t{}\t{}\t{}\n", i.role, i.bytes, i.sha256, i.path))
        .collect();
    e.text(&inputs);
    let host = head.host.words();
    e.word(host.len() as u64);
    host.iter().for_each(|&x| e.word(x));
    e.word(core_len as u64);
    let mut passed = 0usize;
    core(&mut |x| {
        passed += 1;
        e.word(x);
    });
    if passed != core_len {
        return Err(std::io::Error::other(format!(
            "the core passed {passed} words where {core_len} were announced"
        )));
    }
    let sum = e.sum.0;
    e.word(sum);
    e.error.map_or(Ok(()), Err)
}

impl Checkpoint {
    /// The part besides the core's words.
    pub fn head(&self) -> Head<'_> {
        Head {
            case_text: &self.case_text,
            inputs: &self.inputs,
            host: &self.host,
        }
    }

    /// The file's bytes ([`encode_to`] into memory); the core's words are read from
    /// their file when they are not in memory.
    pub fn encode(&self) -> Result<Vec<u8>> {
        let mut bytes = Vec::new();
        self.core.with_words(|words| {
            let core = |sink: &mut dyn FnMut(u64)| words.for_each(sink);
            encode_to(&self.head(), self.core.len(), core, &mut bytes)
        })??;
        Ok(bytes)
    }

    /// Reads the bytes of a file written by [`Checkpoint::encode`], the core's words
    /// into memory; a truncated or damaged file is an error.
    pub fn decode(bytes: &[u8]) -> Result<Self> {
        parse(|| Ok(std::io::Cursor::new(bytes)), bytes.len() as u64, None)
    }
}

/// The core's words of a checkpoint.
#[derive(Clone, Debug, PartialEq)]
pub enum CoreWords {
    /// Held in memory: a checkpoint built in memory or decoded from bytes.
    Memory(Vec<u64>),
    /// Where they lie in the file they were read from, read again when the solver
    /// takes them ([`CoreWords::with_words`]), so that a resume does not hold them
    /// beside its arenas.
    File {
        /// The checkpoint file.
        path: PathBuf,
        /// Index of the first core word in the file.
        at: u64,
        /// How many words.
        len: usize,
        /// The first of them (at most [`FIRST`]): the core's header.
        first: Vec<u64>,
    },
}

/// Core words kept in memory by [`CoreWords::File`]: the header that
/// [`mps_nostd::solver::stream_capacity`] reads.
pub const FIRST: usize = 16;

impl CoreWords {
    /// How many words.
    pub fn len(&self) -> usize {
        match self {
            CoreWords::Memory(w) => w.len(),
            CoreWords::File { len, .. } => *len,
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The first words (all of them in memory, at most [`FIRST`] from a file).
    pub fn first(&self) -> &[u64] {
        match self {
            CoreWords::Memory(w) => w,
            CoreWords::File { first, .. } => first,
        }
    }

    /// `f` of an iterator over every word, read from the file when they are not in
    /// memory; a read error (the file gone or cut since it was checked) is an error
    /// after `f`, whose iterator then ended early.
    pub fn with_words<T>(&self, f: impl FnOnce(&mut dyn Iterator<Item = u64>) -> T) -> Result<T> {
        let (path, at, len) = match self {
            CoreWords::Memory(w) => return Ok(f(&mut w.iter().copied())),
            CoreWords::File { path, at, len, .. } => (path, *at, *len),
        };
        let mut file = crate::bounded::open(path, crate::bounded::CHECKPOINT, "checkpoint")?;
        file.seek(std::io::SeekFrom::Start(8 * at))
            .with_context(|| format!("reading {}", path.display()))?;
        let mut r = WordReader {
            r: std::io::BufReader::with_capacity(1 << 16, file),
            left: len as u64,
        };
        let mut error = None;
        let mut words = std::iter::from_fn(|| match r.next() {
            Ok(w) => Some(w),
            Err(e) => {
                error.get_or_insert(e);
                None
            }
        })
        .take(len);
        let out = f(&mut words);
        drop(words);
        match error {
            Some(e) => Err(e).with_context(|| format!("reading {}", path.display())),
            None => Ok(out),
        }
    }
}

/// Little-endian words of a reader, `left` of them still to come.
struct WordReader<R> {
    r: R,
    left: u64,
}

impl<R: Read> WordReader<R> {
    fn next(&mut self) -> Result<u64> {
        if self.left == 0 {
            bail!("checkpoint ends early");
        }
        let mut b = [0u8; 8];
        self.r.read_exact(&mut b)?;
        self.left -= 1;
        Ok(u64::from_le_bytes(b))
    }

    /// The next `n` words, refused before anything is read when fewer are left.
    fn take(&mut self, n: u64) -> Result<Vec<u64>> {
        if n > self.left {
            bail!("checkpoint ends early");
        }
        (0..n).map(|_| self.next()).collect()
    }

    /// A text: its length in bytes, then its bytes in words, zero-padded.
    fn text(&mut self, what: &str) -> Result<String> {
        let len = self.next()?;
        let mut t: Vec<u8> = (self.take(len.div_ceil(8))?.iter())
            .flat_map(|x| x.to_le_bytes())
            .collect();
        t.truncate(len as usize);
        String::from_utf8(t).with_context(|| format!("{what} is not UTF-8"))
    }
}

/// A checkpoint of `bytes` bytes from the readers `open` gives (two passes: the
/// magic word, the version and the checksum over every word first, then the
/// sections), its core words into memory, or, with `file`, left in that file
/// ([`CoreWords::File`]).
fn parse<R: Read>(
    open: impl Fn() -> Result<R>,
    bytes: u64,
    file: Option<&Path>,
) -> Result<Checkpoint> {
    if bytes % 8 != 0 || bytes < 8 * 6 {
        bail!("{bytes} bytes: not a whole checkpoint");
    }
    let words = bytes / 8;
    let mut r = WordReader {
        r: open()?,
        left: words,
    };
    let (magic, version) = (r.next()?, r.next()?);
    if magic != MAGIC {
        bail!("not an mps checkpoint (bad magic word)");
    }
    if version != VERSION {
        bail!("checkpoint version {version} (this mps reads {VERSION})");
    }
    let mut h = Fnv1a::default();
    h.word(magic);
    h.word(version);
    while r.left > 1 {
        h.word(r.next()?);
    }
    if h.0 != r.next()? {
        bail!("checksum mismatch: the file is damaged");
    }
    let mut r = WordReader {
        r: open()?,
        left: words - 1,
    };
    r.take(2)?;
    let case_text = r.text("case text")?;
    let inputs = (r.text("inputs text")?.lines())
        .map(input_of_line)
        .collect::<Result<_>>()?;
    let nh = r.next()?;
    let host = HostState::from_words(&r.take(nh)?)?;
    let nc = r.next()?;
    if nc > r.left {
        bail!("checkpoint ends early");
    }
    // Only the checksum, which the first pass read, may follow the core section.
    if r.left != nc {
        bail!("{} words after the core section", r.left - nc);
    }
    let at = words - 1 - r.left;
    let core = match file {
        None => CoreWords::Memory(r.take(nc)?),
        // The first pass read every word already: only the header is read again here.
        Some(path) => CoreWords::File {
            path: path.to_path_buf(),
            at,
            len: nc as usize,
            first: r.take(nc.min(FIRST as u64))?,
        },
    };
    Ok(Checkpoint {
        case_text,
        inputs,
        host,
        core,
    })
}

/// An input of the inputs text: `role, bytes, sha256, path`, tab-separated.
fn input_of_line(line: &str) -> Result<Input> {
    let mut f = line.splitn(4, '\t');
    let mut next = || f.next().context("an input line with fewer than 4 fields");
    let (role, bytes, sha256, path) = (next()?, next()?, next()?, next()?);
    Ok(Input {
        role: role.into(),
        bytes: bytes.parse().context("an input's byte count")?,
        sha256: sha256.into(),
        path: path.into(),
    })
}

/// The file name of the checkpoint after `step` steps.
pub fn file_name(step: u64) -> String {
    format!("checkpoint_{step:06}.bin")
}

/// The checkpoints in `dir` as `(step, path)`, newest first.
pub fn list(dir: &Path) -> Result<Vec<(u64, PathBuf)>> {
    let mut v: Vec<(u64, PathBuf)> = std::fs::read_dir(dir)
        .with_context(|| format!("reading folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter_map(|p| {
            let name = p.file_name()?.to_str()?;
            let step = name
                .strip_prefix("checkpoint_")?
                .strip_suffix(".bin")?
                .parse()
                .ok()?;
            Some((step, p))
        })
        .collect();
    v.sort_by_key(|e| std::cmp::Reverse(e.0));
    Ok(v)
}

/// Writes the checkpoint after `step` steps into `dir` atomically, streamed
/// ([`encode_to`]: the core's `core_len` words go from `core` to the file without a
/// copy in memory), then deletes all but the [`KEEP`] newest.
pub fn write(
    dir: &Path,
    step: u64,
    head: &Head,
    core_len: usize,
    core: impl FnOnce(&mut dyn FnMut(u64)),
) -> Result<PathBuf> {
    let path = dir.join(file_name(step));
    super::files::write_atomic_with(&path, |out| encode_to(head, core_len, core, out))?;
    for (_, old) in list(dir)?.into_iter().skip(KEEP) {
        std::fs::remove_file(&old).with_context(|| format!("removing {}", old.display()))?;
    }
    Ok(path)
}

/// Reads `path`: its head, checked against the checksum over the whole file; the
/// core's words stay in the file until the solver takes them ([`CoreWords::File`]).
pub fn read(path: &Path) -> Result<Checkpoint> {
    let open = || -> Result<std::io::BufReader<std::fs::File>> {
        let f = crate::bounded::open(path, crate::bounded::CHECKPOINT, "checkpoint")?;
        Ok(std::io::BufReader::with_capacity(1 << 16, f))
    };
    let len = (open()?.get_ref().metadata())
        .with_context(|| format!("reading {}", path.display()))?
        .len();
    parse(open, len, Some(path)).with_context(|| format!("in {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Checkpoint {
        Checkpoint {
            case_text: "name = \"x\"\n# odd length: 7\u{e9}".into(),
            inputs: vec![Input::of_bytes("surface", "/a b/\u{e9}.stl", b"solid x")],
            host: HostState {
                next_out: 0.1,
                next_snap: f64::INFINITY,
                cg_sum: 12,
                cg_max: 7,
                coarse_fallbacks: 1,
                wall_seconds: 1.5,
                front_len: 300,
                digests_len: 0,
                digest_every: 3,
                snapshots: vec![(0.0, 0), (0.25, 1000)],
                probes_len: 77,
                impulses: vec![0.5, -1.25],
            },
            core: CoreWords::Memory(vec![1, 2, u64::MAX]),
        }
    }

    #[test]
    fn round_trip() {
        let c = sample();
        assert_eq!(Checkpoint::decode(&c.encode().unwrap()).unwrap(), c);
    }

    #[test]
    fn a_file_read_back_leaves_its_core_words_in_the_file_until_they_are_taken() {
        let dir = std::env::temp_dir().join(format!("mps-ck-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("checkpoint_000001.bin");
        let mut c = sample();
        c.core = CoreWords::Memory((0..40).map(|k| k * 7 + 1).collect());
        std::fs::write(&path, c.encode().unwrap()).unwrap();
        let back = read(&path).unwrap();
        let CoreWords::File { len, ref first, .. } = back.core else {
            panic!("core words read into memory");
        };
        assert_eq!((len, first.len()), (40, FIRST));
        assert_eq!(back.core.first(), &c.core.first()[..FIRST]);
        let words: Vec<u64> = back.core.with_words(|w| w.collect()).unwrap();
        assert_eq!(CoreWords::Memory(words), c.core);
        assert_eq!(
            (back.case_text.as_str(), &back.host),
            (c.case_text.as_str(), &c.host)
        );
        // A file cut after it was checked: the words end early and the read says so.
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() - 200]).unwrap();
        let e = back.core.with_words(|w| w.count()).unwrap_err();
        assert!(format!("{e:#}").contains("checkpoint_000001.bin"), "{e:#}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn damaged_files_are_refused() {
        let bytes = sample().encode().unwrap();
        assert!(Checkpoint::decode(&bytes[..bytes.len() - 8]).is_err());
        assert!(Checkpoint::decode(&bytes[..bytes.len() - 3]).is_err());
        let mut flipped = bytes.clone();
        flipped[40] ^= 4;
        let e = Checkpoint::decode(&flipped).unwrap_err().to_string();
        assert!(e.contains("checksum"), "{e}");
        assert!(Checkpoint::decode(&[]).is_err());
    }
}
