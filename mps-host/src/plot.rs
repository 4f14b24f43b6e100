//! `mps plot DIR`: PNG charts of a run's output, with the reference data built in.
//!
//! - `front.png`: Z/L against T = t sqrt(2g/L), with Martin & Moyce (1952) Table 2
//!   (n^2 = 2) and the MPS curve of Koshizuka & Oka (1996);
//! - `height.png`: H/H0 at the back wall against T, with Martin & Moyce (1952)
//!   Table 6 (their tau = t sqrt(g/a) converted to T = sqrt(2) tau);
//! - with `--snapshots`, `particles_NNNNNN.png` of each snapshot (or of those
//!   closest to `--times`), fluid coloured by pressure.
//!
//! Text is drawn with the DejaVu Sans font (fonts-dejavu-core 2.37) compiled into the binary
//! (`assets/fonts/`, Bitstream Vera licence beside it), so no system font or
//! fontconfig is needed.

use crate::vtk::{self, write_atomic, Snapshot};
use anyhow::{bail, Context, Result};
use mps_nostd::Kind;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Martin & Moyce (1952), front position, n^2 = 2.
pub const MARTIN_MOYCE_FRONT: &str = include_str!("../../cases/data/martin_moyce_n2.csv");
/// Koshizuka & Oka (1996) and others, front position.
pub const KOSHIZUKA_OKA_FRONT: &str = include_str!("../../cases/data/koshizuka_oka_1996_front.csv");
/// Martin & Moyce (1952), residual height at the back wall, n^2 = 2.
pub const MARTIN_MOYCE_HEIGHT: &str = include_str!("../../cases/data/martin_moyce_n2_height.csv");

static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

fn register_font() -> Result<()> {
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *DONE
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        bail!("the bundled font could not be loaded")
    }
}

/// What `mps plot` draws besides `front.png` and `height.png`.
#[derive(Clone, Debug, Default)]
pub struct PlotOptions {
    /// Also draw particle snapshots.
    pub snapshots: bool,
    /// Only the snapshots closest to these times (s); implies `snapshots`.
    pub times: Option<Vec<f64>>,
}

/// The `(x, y)` rows of a reference CSV (`source,...` header, `#` comments) whose
/// source satisfies `keep`, taking columns `xcol` and `ycol` by name; duplicate
/// points (several transcriptions of one table) are dropped.
pub fn reference(
    text: &str,
    keep: impl Fn(&str) -> bool,
    xcol: &str,
    ycol: &str,
) -> Vec<(f64, f64)> {
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let Some(header) = lines.next() else {
        return Vec::new();
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let (Some(cx), Some(cy)) = (
        names.iter().position(|n| *n == xcol),
        names.iter().position(|n| *n == ycol),
    ) else {
        return Vec::new();
    };
    let mut out: Vec<(f64, f64)> = Vec::new();
    for l in lines {
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        if f.len() <= cx.max(cy) || !keep(f[0]) {
            continue;
        }
        if let (Ok(x), Ok(y)) = (f[cx].parse::<f64>(), f[cy].parse::<f64>()) {
            if !out
                .iter()
                .any(|&(a, b)| (a - x).abs() < 1e-9 && (b - y).abs() < 1e-9)
            {
                out.push((x, y));
            }
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Martin & Moyce Table 2 front points `(T, Z/L)`.
pub fn mm_front() -> Vec<(f64, f64)> {
    reference(
        MARTIN_MOYCE_FRONT,
        |s| s.starts_with("MM1952_Table2"),
        "T",
        "Z",
    )
}

/// Koshizuka & Oka (1996) MPS front curve `(T, Z/L)`.
pub fn ko_front() -> Vec<(f64, f64)> {
    reference(
        KOSHIZUKA_OKA_FRONT,
        |s| s == "KO1996_MPS_curve_via_openmps",
        "T",
        "Z",
    )
}

/// Martin & Moyce Table 6 heights `(T, H/H0)`, with T = sqrt(2) tau.
pub fn mm_height() -> Vec<(f64, f64)> {
    reference(
        MARTIN_MOYCE_HEIGHT,
        |s| s.starts_with("MM1952_Table6"),
        "tau",
        "H",
    )
    .into_iter()
    .map(|(tau, h)| (std::f64::consts::SQRT_2 * tau, h))
    .collect()
}

/// The rows `(T, Z/L, H/H0)` of a `front.csv`.
pub fn read_front(path: &Path) -> Result<Vec<(f64, f64, f64)>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .with_context(|| format!("{} is empty", path.display()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |n: &str| {
        names
            .iter()
            .position(|c| *c == n)
            .with_context(|| format!("{} has no `{n}` column", path.display()))
    };
    let (ct, cz, ch) = (col("T")?, col("Z_over_L")?, col("H_over_H0")?);
    let mut rows = Vec::new();
    for (k, l) in lines.enumerate() {
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        let num = |c: usize| -> Result<f64> {
            f.get(c)
                .and_then(|s| s.parse().ok())
                .with_context(|| format!("{} line {}: bad number", path.display(), k + 2))
        };
        rows.push((num(ct)?, num(cz)?, num(ch)?));
    }
    Ok(rows)
}

fn perr<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing: {e}")
}

/// Draws into a `w x h` RGB buffer and writes it as PNG to `path`.
fn render(
    path: &Path,
    (w, h): (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend, Shift>) -> Result<()>,
) -> Result<()> {
    register_font()?;
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        draw(&root)?;
        root.present().map_err(perr)?;
    }
    let mut png_bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut png_bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().context("encoding PNG")?;
        wr.write_image_data(&buf).context("encoding PNG")?;
    }
    write_atomic(path, &png_bytes)
}

/// One line or marker series of a chart.
struct Series<'a> {
    label: &'a str,
    points: &'a [(f64, f64)],
    color: RGBColor,
    markers: bool,
}

/// Draws a chart; the T axis runs to `xmax`, points beyond it are left out.
fn chart(
    path: &Path,
    title: &str,
    ylabel: &str,
    series: &[Series],
    (xmax, yfloor): (f64, f64),
    legend: SeriesLabelPosition,
) -> Result<()> {
    let inside = |&&(x, y): &&(f64, f64)| x.is_finite() && y.is_finite() && x <= xmax;
    let (mut ymin, mut ymax) = (yfloor, yfloor + 0.1);
    for &(_, y) in series.iter().flat_map(|s| s.points.iter()).filter(inside) {
        ymin = ymin.min(y);
        ymax = ymax.max(y);
    }
    let pad = 0.05 * (ymax - ymin);
    let (ymin, ymax) = (ymin - pad, ymax + pad);
    render(path, (900, 640), |root| {
        let mut c = ChartBuilder::on(root)
            .caption(title, (FAMILY, 24))
            .margin(18)
            .x_label_area_size(50)
            .y_label_area_size(65)
            .build_cartesian_2d(0f64..xmax, ymin..ymax)
            .map_err(perr)?;
        c.configure_mesh()
            .x_desc("T = t sqrt(2g/L)")
            .y_desc(ylabel)
            .label_style((FAMILY, 16))
            .axis_desc_style((FAMILY, 18))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(perr)?;
        for s in series {
            let color = s.color;
            if s.markers {
                c.draw_series(
                    s.points
                        .iter()
                        .filter(inside)
                        .map(|&p| Circle::new(p, 4, color.filled())),
                )
                .map_err(perr)?
                .label(s.label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
            } else {
                c.draw_series(LineSeries::new(
                    s.points.iter().filter(inside).copied(),
                    color.stroke_width(2),
                ))
                .map_err(perr)?
                .label(s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            }
        }
        c.configure_series_labels()
            .position(legend)
            .label_font((FAMILY, 16))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(perr)?;
        Ok(())
    })
}

/// Draws `front.png` and `height.png` of `rows` (from `front.csv`) into `dir`.
pub fn front_charts(dir: &Path, rows: &[(f64, f64, f64)]) -> Result<Vec<PathBuf>> {
    let z: Vec<(f64, f64)> = rows.iter().map(|r| (r.0, r.1)).collect();
    let h: Vec<(f64, f64)> = rows.iter().map(|r| (r.0, r.2)).collect();
    let mm = mm_front();
    let ko = ko_front();
    let mmh = mm_height();
    // The references go further than a run usually does (Table 6 to T = 10): the
    // axis covers the run and at least T = 3.2, the range of Koshizuka & Oka's figure.
    let tmax = rows
        .iter()
        .map(|r| r.0)
        .filter(|t| t.is_finite())
        .fold(3.2, f64::max);
    let xmax = 1.04 * tmax;
    let front = dir.join("front.png");
    chart(
        &front,
        "Dam break: surge front position",
        "Z/L",
        &[
            Series {
                label: "Koshizuka & Oka (1996), MPS",
                points: &ko,
                color: RGBColor(220, 50, 32),
                markers: false,
            },
            Series {
                label: "Martin & Moyce (1952), Table 2",
                points: &mm,
                color: BLACK,
                markers: true,
            },
            Series {
                label: "this run",
                points: &z,
                color: RGBColor(0, 90, 200),
                markers: false,
            },
        ],
        (xmax, 1.0),
        SeriesLabelPosition::UpperLeft,
    )?;
    let height = dir.join("height.png");
    chart(
        &height,
        "Dam break: residual column height at the back wall",
        "H/H0",
        &[
            Series {
                label: "Martin & Moyce (1952), Table 6",
                points: &mmh,
                color: BLACK,
                markers: true,
            },
            Series {
                label: "this run",
                points: &h,
                color: RGBColor(0, 90, 200),
                markers: false,
            },
        ],
        (xmax, 0.0),
        SeriesLabelPosition::UpperRight,
    )?;
    Ok(vec![front, height])
}

/// Viridis, from five control points.
pub fn colormap(s: f64) -> RGBColor {
    const C: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let s = if s.is_finite() {
        s.clamp(0.0, 1.0)
    } else {
        0.0
    } * 4.0;
    let k = (s.floor() as usize).min(3);
    let f = s - k as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    RGBColor(
        mix(C[k].0, C[k + 1].0),
        mix(C[k].1, C[k + 1].1),
        mix(C[k].2, C[k + 1].2),
    )
}

/// Draws one snapshot, fluid coloured by pressure, into `path`.
pub fn snapshot_png(
    path: &Path,
    snap: &Snapshot,
    time: Option<f64>,
    l0: Option<f64>,
) -> Result<()> {
    let live: Vec<usize> = (0..snap.len())
        .filter(|&i| {
            snap.kind[i] != Kind::Retired && snap.x[i].is_finite() && snap.y[i].is_finite()
        })
        .collect();
    if live.is_empty() {
        bail!("snapshot has no particles to draw");
    }
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &i in &live {
        x0 = x0.min(snap.x[i]);
        x1 = x1.max(snap.x[i]);
        y0 = y0.min(snap.y[i]);
        y1 = y1.max(snap.y[i]);
    }
    let l0 = l0.unwrap_or_else(|| ((x1 - x0) * (y1 - y0) / live.len() as f64).sqrt());
    let (x0, x1, y0, y1) = (x0 - l0, x1 + l0, y0 - l0, y1 + l0);
    // Colour scale to the 98th percentile of the fluid pressures, so that a few
    // spikes do not wash out the field (higher values get the top colour).
    let mut ps: Vec<f64> = live
        .iter()
        .filter(|&&i| snap.kind[i] == Kind::Fluid && snap.p[i].is_finite())
        .map(|&i| snap.p[i])
        .collect();
    ps.sort_by(f64::total_cmp);
    let pmax = ps
        .get(((ps.len() as f64 * 0.98) as usize).min(ps.len().saturating_sub(1)))
        .copied()
        .unwrap_or(0.0);
    let pscale = if pmax > 0.0 { pmax } else { 1.0 };
    // Plot area ~900 px wide with equal scales on both axes.
    let plot_w = 900.0;
    let plot_h = (plot_w * (y1 - y0) / (x1 - x0)).clamp(200.0, 1400.0);
    let (bar_w, left, bottom, top) = (150u32, 80u32, 55u32, 60u32);
    let w = plot_w as u32 + left + 30 + bar_w;
    let h = plot_h as u32 + bottom + top;
    let radius = ((0.5 * l0 * plot_w / (x1 - x0)).round() as i32).max(1);
    let title = match time {
        Some(t) => format!("Particles at t = {t:.4} s, fluid coloured by pressure"),
        None => "Particles, fluid coloured by pressure".to_string(),
    };
    render(path, (w, h), |root| {
        let (main, bar) = root.split_horizontally(w - bar_w);
        let mut c = ChartBuilder::on(&main)
            .caption(&title, (FAMILY, 22))
            .margin_top(10)
            .margin_left(12)
            .margin_right(30)
            .x_label_area_size(bottom)
            .y_label_area_size(left)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(perr)?;
        c.configure_mesh()
            .disable_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 17))
            .draw()
            .map_err(perr)?;
        let walls = live.iter().filter(|&&i| snap.kind[i] != Kind::Fluid);
        c.draw_series(walls.map(|&i| {
            let col = if snap.kind[i] == Kind::Wall {
                RGBColor(120, 120, 120)
            } else {
                RGBColor(200, 200, 200)
            };
            Circle::new((snap.x[i], snap.y[i]), radius, col.filled())
        }))
        .map_err(perr)?;
        let fluid = live.iter().filter(|&&i| snap.kind[i] == Kind::Fluid);
        c.draw_series(fluid.map(|&i| {
            let col = colormap(snap.p[i] / pscale);
            Circle::new((snap.x[i], snap.y[i]), radius, col.filled())
        }))
        .map_err(perr)?;

        let mut b = ChartBuilder::on(&bar)
            .margin_top(top as i32)
            .margin_bottom(bottom as i32)
            .margin_right(10)
            .y_label_area_size(75)
            .build_cartesian_2d(0f64..1f64, 0f64..pscale)
            .map_err(perr)?;
        b.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc("pressure (Pa), top: 98th percentile and above")
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 15))
            .draw()
            .map_err(perr)?;
        let steps = 100;
        b.draw_series((0..steps).map(|k| {
            let a = k as f64 / steps as f64;
            let z = (k + 1) as f64 / steps as f64;
            Rectangle::new(
                [(0.0, a * pscale), (1.0, z * pscale)],
                colormap(0.5 * (a + z)).filled(),
            )
        }))
        .map_err(perr)?;
        Ok(())
    })
}

fn summary_l0(dir: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    json.pointer("/parameters/geometry/l0")?.as_f64()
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

/// `mps plot DIR`: returns the files written.
pub fn run(dir: &Path, opts: &PlotOptions) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let front = dir.join("front.csv");
    let snapshots = opts.snapshots || opts.times.is_some();
    if front.is_file() {
        let rows = read_front(&front)?;
        written.extend(front_charts(dir, &rows)?);
    } else if !snapshots {
        bail!("no front.csv in {}", dir.display());
    }
    if snapshots {
        let files = vtk::snapshot_files(dir)?;
        if files.is_empty() {
            bail!("no particles_*.csv snapshots in {}", dir.display());
        }
        let l0 = summary_l0(dir);
        for (csv, t) in choose(files, opts.times.as_deref())? {
            let snap = Snapshot::read_csv(&csv)?;
            let png = csv.with_extension("png");
            snapshot_png(&png, &snap, t, l0)
                .with_context(|| format!("drawing {}", png.display()))?;
            written.push(png);
        }
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_data_is_compiled_in() {
        let mm = mm_front();
        assert!(mm.len() >= 14, "{}", mm.len());
        assert!(mm.iter().all(|&(t, z)| t >= 0.0 && (1.0..5.0).contains(&z)));
        let ko = ko_front();
        assert!(ko.len() >= 60);
        let h = mm_height();
        assert!(h.len() >= 13);
        // tau = 0.56 -> T = 0.79.
        assert!(h
            .iter()
            .any(|&(t, hh)| (t - 0.56 * 2f64.sqrt()).abs() < 1e-9 && hh == 0.94));
    }

    #[test]
    fn colormap_ends() {
        assert_eq!(colormap(0.0), RGBColor(68, 1, 84));
        assert_eq!(colormap(1.0), RGBColor(253, 231, 37));
        assert_eq!(colormap(f64::NAN), RGBColor(68, 1, 84));
    }

    #[test]
    fn draws_pngs() {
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
                times: None,
            },
        )
        .unwrap();
        assert_eq!(files.len(), 3);
        for f in &files {
            let bytes = std::fs::read(f).unwrap();
            assert_eq!(&bytes[1..4], b"PNG", "{}", f.display());
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
