//! `mps plot DIR --movie`: the run's snapshots as one animated GIF (opens in any
//! browser or image viewer), fluid coloured by pressure on one colour scale, every frame
//! stamped with its time.

use super::canvas::{rgb, Picture};
use super::snapshot::{frame_of_all, SnapshotPicture};
use crate::output::files::write_atomic;
use crate::output::snapshot::Snapshot;
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// Width of a movie frame's plot area (px).
const MOVIE_WIDTH: f64 = 640.0;

/// Writes `path` (`.gif`) from the snapshot files `snaps` (path, time) at `fps` frames
/// per second; `tag` names the run in every frame's title. The frame's extent holds
/// every snapshot; the colour scale is `range` or the largest of the snapshots' own
/// ([`super::snapshot::frame_of_all`]), so a first frame at rest does not saturate the
/// others.
pub fn write_gif(
    path: &Path,
    snaps: &[(PathBuf, Option<f64>)],
    tag: &str,
    l0: Option<f64>,
    (fps, range): (u32, Option<(f64, f64)>),
) -> Result<PathBuf> {
    if snaps.is_empty() {
        bail!("no snapshots to make a movie of");
    }
    if !(1..=100).contains(&fps) {
        bail!("--fps {fps}: allowed 1 to 100 frames per second");
    }
    let paths: Vec<PathBuf> = snaps.iter().map(|(p, _)| p.clone()).collect();
    let frame = frame_of_all(&paths, l0, range)?;
    let empty = Snapshot::default();
    let (w, h) = SnapshotPicture {
        snap: &empty,
        frame,
        title: String::new(),
        plot_width: MOVIE_WIDTH,
    }
    .size();
    let (w16, h16) = (
        u16::try_from(w).context("frame too wide")?,
        u16::try_from(h).context("frame too tall")?,
    );
    let mut bytes = Vec::new();
    {
        let mut enc = gif::Encoder::new(&mut bytes, w16, h16, &[]).context("starting the GIF")?;
        enc.set_repeat(gif::Repeat::Infinite)
            .context("starting the GIF")?;
        for (p, t) in snaps {
            let snap = crate::output::read_snapshot(p)?;
            let title = match t {
                Some(t) => format!("t = {t:.3} s   {tag}"),
                None => format!("{}   {tag}", p.display()),
            };
            let pic = SnapshotPicture {
                snap: &snap,
                frame,
                title,
                plot_width: MOVIE_WIDTH,
            };
            let mut f = gif::Frame::from_rgb_speed(w16, h16, &rgb(&pic)?, 10);
            f.delay = (100 / fps) as u16;
            enc.write_frame(&f).context("writing a GIF frame")?;
        }
    }
    write_atomic(path, &bytes)?;
    Ok(path.to_path_buf())
}
