//! Particle snapshots as pictures: fluid coloured by pressure, wall and dummy particles
//! in two greys named in the legend.

use super::canvas::{perr, Picture, FAMILY};
use crate::output::snapshot::Snapshot;
use anyhow::{bail, Result};
use mps_nostd::Kind;
use plotters::coord::Shift;
use plotters::prelude::*;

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

/// The extent, spacing and colour scale of a snapshot picture (one movie keeps one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// `(x0, x1, y0, y1)`, one spacing beyond the particles.
    pub bounds: (f64, f64, f64, f64),
    /// Particle spacing (m).
    pub l0: f64,
    /// The pressure of the top colour: the 98th percentile of the fluid pressures.
    pub pscale: f64,
}

/// The particles drawn: not retired, at a finite position; of a 3D snapshot, those
/// within `l0 / 2` of the middle plane of its z range (the tank's centre section; one or
/// two lattice layers), so that the side walls do not cover the picture.
fn live(snap: &Snapshot, l0: f64) -> impl Iterator<Item = usize> + '_ {
    let slab = middle_slab(snap, l0);
    (0..snap.len()).filter(move |&i| {
        let in_slab = slab.is_none_or(|(zc, half)| (snap.z[i] - zc).abs() <= half);
        snap.kind[i] != Kind::Retired && snap.x[i].is_finite() && snap.y[i].is_finite() && in_slab
    })
}

/// Of a 3D snapshot, the middle plane of the z range of its particles and the slab's
/// half width `l0 / 2` (a hair more, for the layers on its faces); `None` in 2D.
fn middle_slab(snap: &Snapshot, l0: f64) -> Option<(f64, f64)> {
    if snap.z.is_empty() {
        return None;
    }
    let zs = (0..snap.len())
        .filter(|&i| snap.kind[i] != Kind::Retired && snap.z[i].is_finite())
        .map(|i| snap.z[i]);
    let (lo, hi) = zs.fold((f64::MAX, f64::MIN), |(a, b), z| (a.min(z), b.max(z)));
    Some((0.5 * (lo + hi), 0.5 * l0 * (1.0 + 1e-6)))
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
            pscale: if pmax > 0.0 { pmax } else { 1.0 },
        })
    }

    /// The smallest frame holding both, on the larger of their colour scales: a movie's
    /// frames share the scale of its most loaded snapshot, so a first frame at rest
    /// (every pressure 0) does not saturate the rest.
    pub fn union(self, o: Frame) -> Frame {
        let (a, b) = (self.bounds, o.bounds);
        Frame {
            bounds: (a.0.min(b.0), a.1.max(b.1), a.2.min(b.2), a.3.max(b.3)),
            pscale: self.pscale.max(o.pscale),
            ..self
        }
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
        let (w, _) = self.size();
        let (x0, x1, _, _) = self.frame.bounds;
        let radius = ((0.5 * self.frame.l0 * self.plot_width / (x1 - x0)).round() as i32).max(1);
        let (main, bar) = root.split_horizontally(w - MARGINS.0);
        draw_particles(&main, self, radius)?;
        draw_colour_bar(&bar, self.frame.pscale)
    }
}

/// The grey of wall particles.
pub const WALL_GREY: RGBColor = RGBColor(110, 110, 110);
/// The grey of dummy particles.
pub const DUMMY_GREY: RGBColor = RGBColor(205, 205, 205);

fn draw_particles<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pic: &SnapshotPicture,
    radius: i32,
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
    for (kind, col, label) in [
        (Kind::Wall, WALL_GREY, "wall particles"),
        (Kind::Dummy, DUMMY_GREY, "dummy particles"),
    ] {
        let of_kind = live(snap, frame.l0).filter(|&i| snap.kind[i] == kind);
        c.draw_series(of_kind.map(|i| Circle::new((snap.x[i], snap.y[i]), radius, col.filled())))
            .map_err(perr)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 8, y), 5, col.filled()));
    }
    let fluid = live(snap, frame.l0).filter(|&i| snap.kind[i] == Kind::Fluid);
    c.draw_series(fluid.map(|i| {
        let col = colormap(snap.p[i] / frame.pscale);
        Circle::new((snap.x[i], snap.y[i]), radius, col.filled())
    }))
    .map_err(perr)?
    .label("fluid, coloured by pressure")
    .legend(|(x, y)| Circle::new((x + 8, y), 5, colormap(0.6).filled()));
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FAMILY, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(perr)?;
    Ok(())
}

fn draw_colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, pscale: f64) -> Result<()> {
    let (_, _, bottom, top) = MARGINS;
    let mut b = ChartBuilder::on(area)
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_union_of_frames_takes_the_larger_colour_scale() {
        let at = |pscale| Frame {
            bounds: (0.0, 1.0, 0.0, 1.0),
            l0: 0.01,
            pscale,
        };
        assert_eq!(at(1.0).union(at(2100.0)).pscale, 2100.0);
        assert_eq!(at(3500.0).union(at(2100.0)).pscale, 3500.0);
    }

    #[test]
    fn colormap_ends() {
        assert_eq!(colormap(0.0), RGBColor(68, 1, 84));
        assert_eq!(colormap(1.0), RGBColor(253, 231, 37));
        assert_eq!(colormap(f64::NAN), RGBColor(68, 1, 84));
    }
}
