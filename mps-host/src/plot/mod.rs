//! `mps plot DIR`: the charts a run's case can be compared with ([`figures`], drawn as
//! [`charts`]), pictures of its particle snapshots ([`snapshot`]) and a movie of them
//! ([`movie`]), as PNG or SVG ([`canvas`]).
//!
//! Text is drawn with the DejaVu Sans font (fonts-dejavu-core 2.37) compiled into the
//! binary (`assets/fonts/`, Bitstream Vera licence beside it), so no system font or
//! fontconfig is needed.

pub mod canvas;
pub mod charts;
pub mod figures;
pub mod movie;
pub mod snapshot;

use crate::exit::{tag, Exit};
use crate::measure::monitor::Samples;
use crate::output::rows::FrontRow;
use crate::output::vtk;
use anyhow::{bail, Context, Result};
pub use canvas::Format;
use std::path::{Path, PathBuf};

/// What `mps plot` draws besides the charts.
#[derive(Clone, Debug, Default)]
pub struct PlotOptions {
    /// Also draw particle snapshots.
    pub snapshots: bool,
    /// Only the snapshots closest to these times (s); implies `snapshots`.
    pub times: Option<Vec<f64>>,
    /// `movie.gif` of the snapshots, at this many frames per second.
    pub movie_fps: Option<u32>,
    /// PNG or SVG (the movie is a GIF either way).
    pub format: Format,
    /// The pressure colour scale `(lo, hi)` (Pa) of every picture (`--range`).
    pub range: Option<(f64, f64)>,
}

/// The snapshots to draw: all, or the closest to each of `times`.
fn choose(files: Vec<PathBuf>, times: Option<&[f64]>) -> Result<Vec<(PathBuf, Option<f64>)>> {
    let with_t: Vec<(PathBuf, Option<f64>)> = files
        .into_iter()
        .map(|p| {
            let t = vtk::snapshot_time(&p);
            (p, t)
        })
        .collect();
    let Some(times) = times else {
        return Ok(with_t);
    };
    let mut out: Vec<(PathBuf, Option<f64>)> = Vec::new();
    for &want in times {
        if !want.is_finite() {
            bail!("--times: {want} is not a time");
        }
        let best = with_t
            .iter()
            .filter_map(|(p, t)| t.map(|t| (p, t)))
            .min_by(|a, b| (a.1 - want).abs().total_cmp(&(b.1 - want).abs()))
            .context(
                "--times: the snapshot times are unknown (no particles.pvd or summary.json in the folder)",
            )?;
        if !out.iter().any(|(p, _)| p == best.0) {
            out.push((best.0.clone(), Some(best.1)));
        }
    }
    Ok(out)
}

/// What the folder holds for the charts.
fn read_run(dir: &Path) -> Result<figures::RunData> {
    let front = dir.join("front.csv");
    let probes = dir.join("probes.csv");
    Ok(figures::RunData {
        case: crate::run::summary::case_in(dir),
        front: front
            .is_file()
            .then(|| FrontRow::read(&front))
            .transpose()?,
        samples: probes
            .is_file()
            .then(|| Samples::read(&probes))
            .transpose()?,
    })
}

/// `mps plot DIR`: returns the files written.
pub fn run(dir: &Path, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    if !dir.is_dir() {
        return Err(tag(
            Exit::BadInput,
            anyhow::anyhow!("{} is not a folder", dir.display()),
        ));
    }
    let data = read_run(dir)?;
    let pictures = opts.snapshots || opts.times.is_some() || opts.movie_fps.is_some();
    if data.front.is_none() && data.samples.is_none() && !pictures {
        return Err(tag(
            Exit::BadInput,
            anyhow::anyhow!(
                "no front.csv or probes.csv in {}: not a run's output folder",
                dir.display()
            ),
        ));
    }
    let mut written = Vec::new();
    for (stem, chart) in figures::figures(&data) {
        written.push(canvas::save(&dir.join(stem), opts.format, &chart)?);
    }
    if !pictures {
        return Ok(written);
    }
    let files = vtk::snapshot_files(dir)?;
    if files.is_empty() {
        return Err(tag(
            Exit::BadInput,
            anyhow::anyhow!(
                "no particles_*.csv or .vtu snapshots in {} (time.snapshot_interval = 0?)",
                dir.display()
            ),
        ));
    }
    let l0 = data.case.as_ref().map(|c| c.geometry.l0);
    let name = figures::run_tag(data.case.as_ref());
    if opts.snapshots || opts.times.is_some() {
        let chosen = choose(files.clone(), opts.times.as_deref())?;
        let paths: Vec<PathBuf> = chosen.iter().map(|(p, _)| p.clone()).collect();
        // One extent and colour scale for the pictures of one call.
        let frame = snapshot::frame_of_all(&paths, l0, opts.range)?;
        for (file, t) in chosen {
            let snap = crate::output::read_snapshot(&file)?;
            let title = match t {
                Some(t) => format!("t = {t:.4} s: {name}"),
                None => name.clone(),
            };
            let pic = snapshot::SnapshotPicture {
                frame,
                snap: &snap,
                title,
                plot_width: 900.0,
            };
            let stem = file.with_extension("");
            let out = canvas::save(&stem, opts.format, &pic)
                .with_context(|| format!("drawing {}", file.display()))?;
            written.push(out);
        }
    }
    if let Some(fps) = opts.movie_fps {
        let all = choose(files, None)?;
        let gif = movie::write_gif(&dir.join("movie.gif"), &all, &name, l0, (fps, opts.range))?;
        written.push(gif);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_charts_and_snapshots_of_a_folder_without_a_summary() {
        let dir = std::env::temp_dir().join(format!("mps-plot-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("front.csv"),
            "t,T,Z_over_L,H_over_H0,cg_iters\n0,0,1,1,0\n0.1,1.14,1.3,0.8,10\n0.2,2.29,2.4,0.5,12\n",
        )
        .unwrap();
        std::fs::write(
            dir.join("particles_000000.csv"),
            "id,kind,x,y,u,v,p,n,surface\n0,0,0.0,0.0,0,0,100,6,0\n1,0,0.01,0.0,0,0,50,6,1\n2,1,0.0,-0.01,0,0,0,6,0\n3,2,0.0,-0.02,0,0,0,6,0\n",
        )
        .unwrap();
        let files = run(
            &dir,
            &PlotOptions {
                snapshots: true,
                ..Default::default()
            },
        )
        .unwrap();
        let names: Vec<String> = files
            .iter()
            .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["front.png", "height.png", "particles_000000.png"]);
        for f in &files {
            let bytes = std::fs::read(f).unwrap();
            assert_eq!(&bytes[1..4], b"PNG", "{}", f.display());
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
