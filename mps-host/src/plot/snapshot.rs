//! Particle snapshots as pictures: fluid coloured by pressure, wall and dummy particles
//! in two greys named in the legend.

use super::canvas::{perr, Picture, FAMILY};
use crate::output::snapshot::Snapshot;
use anyhow::{bail, Context, Result};
use mps_nostd::Kind;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

/// Viridis (plotters' `ViridisRGB`, matplotlib's default map) at `s` in [0, 1]; values
/// beyond take the end colours, a non-finite one the bottom colour.
pub fn colormap(s: f64) -> RGBColor {
    let s = if s.is_finite() {
        s.clamp(0.0, 1.0)
    } else {
        0.0
    };
    ViridisRGB::get_color(s)
}

/// The extent, spacing and colour scale of a snapshot picture (the pictures of one
/// `mps plot` call and a movie keep one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// `(x0, x1, y0, y1)`, one spacing beyond the particles.
    pub bounds: (f64, f64, f64, f64),
    /// Particle spacing (m).
    pub l0: f64,
    /// The pressure of the bottom colour (Pa): 0, or the low end of `--range`.
    pub plow: f64,
    /// The pressure of the top colour (Pa): the 98th percentile of the fluid pressures,
    /// or the high end of `--range`.
    pub pscale: f64,
    /// Of a 3D snapshot, the z range of the slab drawn.
    pub slab: Option<(f64, f64)>,
}

/// The particles drawn: not retired, at a finite position; of a 3D snapshot, those
/// within `l0` of the middle plane of its z range (the tank's centre section, a slab two
/// spacings thick: at least two lattice layers, and the water that left them), so that
/// the side walls do not cover the picture.
fn live(snap: &Snapshot, l0: f64) -> impl Iterator<Item = usize> + '_ {
    let slab = middle_slab(snap, l0);
    (0..snap.len()).filter(move |&i| {
        let in_slab = slab.is_none_or(|(zc, half)| (snap.z[i] - zc).abs() <= half);
        snap.kind[i] != Kind::Retired && snap.x[i].is_finite() && snap.y[i].is_finite() && in_slab
    })
}

/// Of a 3D snapshot, the middle plane of the z range of its particles and the slab's
/// half width `l0` (a hair more, for the layers on its faces); `None` in 2D.
fn middle_slab(snap: &Snapshot, l0: f64) -> Option<(f64, f64)> {
    if snap.z.is_empty() {
        return None;
    }
    let zs = (0..snap.len())
        .filter(|&i| snap.kind[i] != Kind::Retired && snap.z[i].is_finite())
        .map(|i| snap.z[i]);
    let (lo, hi) = zs.fold((f64::MAX, f64::MIN), |(a, b), z| (a.min(z), b.max(z)));
    Some((0.5 * (lo + hi), l0 * (1.0 + 1e-6)))
}

impl Frame {
    /// The frame that fits `snap`; `l0` from the case when known.
    pub fn of(snap: &Snapshot, l0: Option<f64>) -> Result<Self> {
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let mut count = 0usize;
        // A 3D snapshot's slab needs the spacing first: the case's, else the cube root
        // of the volume per particle.
        let l0_3d = match (l0, snap.z.is_empty()) {
            (Some(l), _) => l,
            (None, true) => 0.0,
            (None, false) => volume_spacing(snap),
        };
        for i in live(snap, l0_3d) {
            x0 = x0.min(snap.x[i]);
            x1 = x1.max(snap.x[i]);
            y0 = y0.min(snap.y[i]);
            y1 = y1.max(snap.y[i]);
            count += 1;
        }
        if count == 0 {
            bail!("snapshot has no particles to draw");
        }
        let l0 = match l0 {
            Some(l) => l,
            None if l0_3d > 0.0 => l0_3d,
            None => ((x1 - x0) * (y1 - y0) / count as f64).sqrt(),
        };
        // Colour scale to the 98th percentile of the fluid pressures, so that a few
        // spikes do not wash out the field (higher values get the top colour).
        let mut ps: Vec<f64> = live(snap, l0)
            .filter(|&i| snap.kind[i] == Kind::Fluid && snap.p[i].is_finite())
            .map(|i| snap.p[i])
            .collect();
        ps.sort_by(f64::total_cmp);
        let pmax = ps
            .get(((ps.len() as f64 * 0.98) as usize).min(ps.len().saturating_sub(1)))
            .copied()
            .unwrap_or(0.0);
        Ok(Frame {
            bounds: (x0 - l0, x1 + l0, y0 - l0, y1 + l0),
            l0,
            plow: 0.0,
            pscale: if pmax > 0.0 { pmax } else { 1.0 },
            slab: middle_slab(snap, l0).map(|(zc, half)| (zc - half, zc + half)),
        })
    }

    /// The smallest frame holding both, on the larger of their colour scales: the
    /// pictures of one call share the scale of its most loaded snapshot, so a first
    /// frame at rest (every pressure 0) does not saturate the rest.
    pub fn union(self, o: Frame) -> Frame {
        let (a, b) = (self.bounds, o.bounds);
        Frame {
            bounds: (a.0.min(b.0), a.1.max(b.1), a.2.min(b.2), a.3.max(b.3)),
            pscale: self.pscale.max(o.pscale),
            ..self
        }
    }

    /// The frame on the colour scale `[lo, hi]` (Pa) instead of its own (`--range`).
    pub fn with_range(self, (lo, hi): (f64, f64)) -> Frame {
        Frame {
            plow: lo,
            pscale: hi,
            ..self
        }
    }

    /// Where `p` lies on the colour scale, 0 at `plow` and 1 at `pscale`.
    fn level(&self, p: f64) -> f64 {
        (p - self.plow) / (self.pscale - self.plow)
    }
}

/// The frame of the snapshot files `files` together: every one's extent, the largest
/// colour scale, or `range` when given.
pub fn frame_of_all(
    files: &[PathBuf],
    l0: Option<f64>,
    range: Option<(f64, f64)>,
) -> Result<Frame> {
    let mut frame: Option<Frame> = None;
    for p in files {
        let f = Frame::of(&crate::output::read_snapshot(p)?, l0)
            .with_context(|| format!("framing {}", p.display()))?;
        frame = Some(frame.map_or(f, |a| a.union(f)));
    }
    let frame = frame.context("no snapshot to frame")?;
    Ok(range.map_or(frame, |r| frame.with_range(r)))
}

/// The `--range LO,HI` of a colour scale (Pa), checked: two finite numbers, LO < HI.
pub fn parse_range(text: &str) -> Result<(f64, f64)> {
    let v: Vec<f64> = text
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow::anyhow!("--range {text}: give two numbers LO,HI (Pa)"))?;
    match v[..] {
        [lo, hi] if lo.is_finite() && hi.is_finite() && lo < hi => Ok((lo, hi)),
        _ => bail!("--range {text}: give two finite numbers LO,HI (Pa) with LO < HI"),
    }
}

/// The spacing of a 3D snapshot from its bounding box: `(volume / count)^(1/3)`.
fn volume_spacing(snap: &Snapshot) -> f64 {
    let span = |v: &[f64]| {
        let (a, b) = v
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &c| (a.min(c), b.max(c)));
        (b - a).max(0.0)
    };
    let volume = span(&snap.x) * span(&snap.y) * span(&snap.z);
    (volume / snap.len().max(1) as f64).cbrt()
}

/// Margins of the picture (px): colour bar width, left, bottom, top.
const MARGINS: (u32, u32, u32, u32) = (150, 80, 55, 60);

/// One snapshot drawn: fluid coloured by pressure, wall and dummy particles in two
/// labelled greys, a colour bar.
pub struct SnapshotPicture<'a> {
    /// The particles.
    pub snap: &'a Snapshot,
    /// Extent and colour scale.
    pub frame: Frame,
    /// Title.
    pub title: String,
    /// Width of the plot area (px); the height follows at equal scales.
    pub plot_width: f64,
}

impl SnapshotPicture<'_> {
    fn plot_height(&self) -> f64 {
        let (x0, x1, y0, y1) = self.frame.bounds;
        (self.plot_width * (y1 - y0) / (x1 - x0)).clamp(200.0, 1400.0)
    }
}

impl Picture for SnapshotPicture<'_> {
    fn size(&self) -> (u32, u32) {
        let (bar_w, left, bottom, top) = MARGINS;
        (
            self.plot_width as u32 + left + 30 + bar_w,
            self.plot_height() as u32 + bottom + top,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let (w, h) = self.size();
        let (main, side) = root.split_horizontally(w - MARGINS.0);
        draw_particles(&main, self)?;
        let (bar, legend) = side.split_vertically(h.saturating_sub(LEGEND_HEIGHT));
        draw_colour_bar(&bar, &self.frame)?;
        draw_legend(&legend, self.frame.slab)
    }
}

/// The grey of wall particles.
pub const WALL_GREY: RGBColor = RGBColor(110, 110, 110);
/// The grey of dummy particles.
pub const DUMMY_GREY: RGBColor = RGBColor(205, 205, 205);

/// Height of the legend under the colour bar (px).
const LEGEND_HEIGHT: u32 = 120;

/// The marker of a particle: a disc of radius `l0 / sqrt(2)` (the circle through the
/// corners of its lattice cell), `px` pixels to the metre, rounded up: a lattice of
/// spacing `l0` is covered without gaps (no white grid lines across the water, whatever
/// the picture's scale), and a disordered flow shows its real gaps only.
fn marker(x: f64, y: f64, l0: f64, px: f64, col: RGBColor) -> Circle<(f64, f64), i32> {
    let r = (l0 * std::f64::consts::FRAC_1_SQRT_2 * px).ceil().max(1.0) as i32;
    Circle::new((x, y), r, col.filled())
}

fn draw_particles<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pic: &SnapshotPicture,
) -> Result<()> {
    let (snap, frame) = (pic.snap, &pic.frame);
    let (x0, x1, y0, y1) = frame.bounds;
    let (_, left, bottom, _) = MARGINS;
    let mut c = ChartBuilder::on(area)
        .caption(&pic.title, (FAMILY, 19))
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
    let l0 = frame.l0;
    let px = pic.plot_width / (x1 - x0);
    for (kind, col) in [(Kind::Wall, WALL_GREY), (Kind::Dummy, DUMMY_GREY)] {
        let of_kind = live(snap, l0).filter(|&i| snap.kind[i] == kind);
        c.draw_series(of_kind.map(|i| marker(snap.x[i], snap.y[i], l0, px, col)))
            .map_err(perr)?;
    }
    let fluid = live(snap, l0).filter(|&i| snap.kind[i] == Kind::Fluid);
    c.draw_series(fluid.map(|i| {
        let col = colormap(frame.level(snap.p[i]));
        marker(snap.x[i], snap.y[i], l0, px, col)
    }))
    .map_err(perr)?;
    Ok(())
}

/// The legend beside the plot, under the colour bar (it covers no particle): the three
/// kinds and, of a 3D snapshot, the slab drawn.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    slab: Option<(f64, f64)>,
) -> Result<()> {
    let style = (FAMILY, 13).into_font().color(&BLACK);
    let rows = [
        (colormap(0.6), "fluid (by pressure)"),
        (WALL_GREY, "wall particles"),
        (DUMMY_GREY, "dummy particles"),
    ];
    for (k, (col, label)) in rows.iter().enumerate() {
        let y = 8 + 20 * k as i32;
        area.draw(&Rectangle::new([(6, y), (18, y + 12)], col.filled()))
            .map_err(perr)?;
        area.draw(&Text::new(*label, (24, y), style.clone()))
            .map_err(perr)?;
    }
    if let Some((z0, z1)) = slab {
        let text = format!("slab: z {z0:.3} to {z1:.3} m");
        area.draw(&Text::new(text, (6, 8 + 20 * 3), style))
            .map_err(perr)?;
    }
    Ok(())
}

/// Decimals that tell apart ten ticks over `span`: none for a span of 10 or more.
fn tick_decimals(span: f64) -> usize {
    let step = span / 10.0;
    if step >= 1.0 || step <= 0.0 || !step.is_finite() {
        0
    } else {
        ((-step.log10()).ceil() as usize).min(6)
    }
}

fn draw_colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, frame: &Frame) -> Result<()> {
    let (_, _, _, top) = MARGINS;
    let (lo, hi) = (frame.plow, frame.pscale);
    let decimals = tick_decimals(hi - lo);
    let mut b = ChartBuilder::on(area)
        .margin_top(top as i32)
        .margin_bottom(10)
        .margin_right(10)
        .y_label_area_size(75)
        .build_cartesian_2d(0f64..1f64, lo..hi)
        .map_err(perr)?;
    b.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc("pressure (Pa)")
        .y_label_formatter(&|v| format!("{v:.decimals$}"))
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 15))
        .draw()
        .map_err(perr)?;
    let steps = 100;
    b.draw_series((0..steps).map(|k| {
        let a = k as f64 / steps as f64;
        let z = (k + 1) as f64 / steps as f64;
        Rectangle::new(
            [(0.0, lo + a * (hi - lo)), (1.0, lo + z * (hi - lo))],
            colormap(0.5 * (a + z)).filled(),
        )
    }))
    .map_err(perr)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_union_of_frames_takes_the_larger_colour_scale() {
        let at = |pscale| Frame {
            bounds: (0.0, 1.0, 0.0, 1.0),
            l0: 0.01,
            plow: 0.0,
            pscale,
            slab: None,
        };
        assert_eq!(at(1.0).union(at(2100.0)).pscale, 2100.0);
        assert_eq!(at(3500.0).union(at(2100.0)).pscale, 3500.0);
    }

    #[test]
    fn ticks_read_at_any_span_and_a_range_is_checked() {
        assert_eq!(tick_decimals(3500.0), 0);
        assert_eq!(tick_decimals(1.0), 1);
        assert_eq!(tick_decimals(0.05), 3);
        let labels: Vec<String> = (0..=10)
            .map(|k| format!("{:.*}", tick_decimals(1.0), k as f64 * 0.1))
            .collect();
        let distinct: std::collections::BTreeSet<_> = labels.iter().collect();
        assert_eq!(distinct.len(), 11, "{labels:?}");
        assert_eq!(parse_range("0,4000").unwrap(), (0.0, 4000.0));
        assert_eq!(parse_range("-500, 2e3").unwrap(), (-500.0, 2000.0));
        for bad in ["4000", "5,1", "0,nan", "a,b", "1,2,3"] {
            assert!(parse_range(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_3d_picture_draws_every_particle_within_a_spacing_of_the_middle_plane() {
        // Six lattice layers across 0.06 m (l0 = 0.01 m), each particle moved off its
        // layer by up to 0.45 l0 in z, as a flow moves them.
        let l0 = 0.01;
        let mut snap = Snapshot::default();
        for k in 0..6 {
            for i in 0..50 {
                let jitter = 0.45 * l0 * (((i * 7 + k * 3) % 11) as f64 / 5.0 - 1.0);
                snap.kind.push(Kind::Fluid);
                snap.x.push(i as f64 * l0);
                snap.y.push(0.0);
                snap.z.push((k as f64 + 0.5) * l0 + jitter);
                for v in [
                    &mut snap.u,
                    &mut snap.v,
                    &mut snap.w,
                    &mut snap.p,
                    &mut snap.n,
                ] {
                    v.push(0.0);
                }
                snap.surface.push(false);
            }
        }
        let drawn: Vec<usize> = live(&snap, l0).collect();
        let (lo, hi) = snap
            .z
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &z| (a.min(z), b.max(z)));
        let mid = 0.5 * (lo + hi);
        // The two middle layers (k = 2, 3) are drawn whole; the slab is stated.
        for i in 100..200 {
            assert!(
                drawn.contains(&i),
                "particle {i} at z = {} dropped",
                snap.z[i]
            );
        }
        assert!(drawn
            .iter()
            .all(|&i| (snap.z[i] - mid).abs() <= l0 * (1.0 + 1e-6)));
        let slab = Frame::of(&snap, Some(l0)).unwrap().slab.unwrap();
        assert!((slab.1 - slab.0 - 2.0 * l0).abs() < 1e-6, "{slab:?}");
    }

    #[test]
    fn colormap_ends() {
        assert_eq!(colormap(0.0), RGBColor(68, 1, 84));
        assert_eq!(colormap(1.0), RGBColor(254, 232, 37));
        assert_eq!(colormap(7.0), RGBColor(254, 232, 37));
        assert_eq!(colormap(f64::NAN), RGBColor(68, 1, 84));
    }
}
