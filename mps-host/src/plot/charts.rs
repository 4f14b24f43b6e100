//! The line chart every time series of `mps plot` is drawn as: a title naming the case,
//! its spacing and scheme, lines and marker series with a legend.

use super::canvas::{perr, Picture, FAMILY};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The colour of the run's own curves.
pub const RUN: RGBColor = RGBColor(0, 90, 200);
/// The colour of a numerical reference.
pub const NUMERICAL: RGBColor = RGBColor(220, 50, 32);
/// The colour of measurements.
pub const MEASURED: RGBColor = BLACK;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A line 2 px wide.
    Line,
    /// A line 1 px wide (a raw signal under its mean).
    Thin,
    /// Dots (measurements).
    Markers,
}

/// One series of a chart.
#[derive(Clone, Debug)]
pub struct Line {
    /// Legend text.
    pub label: String,
    /// `(x, y)` points.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Line or dots.
    pub style: Style,
}

impl Line {
    /// A series.
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: RGBColor,
        style: Style,
    ) -> Self {
        Line {
            label: label.into(),
            points,
            color,
            style,
        }
    }
}

/// A chart: title, axes, series.
#[derive(Clone, Debug)]
pub struct Chart {
    /// Title (what is drawn and of which run).
    pub title: String,
    /// x-axis label.
    pub xlabel: String,
    /// y-axis label.
    pub ylabel: String,
    /// The series.
    pub lines: Vec<Line>,
    /// x range; points outside it are left out.
    pub x: (f64, f64),
    /// The y range always includes this value (0 for depths and pressures).
    pub y_includes: f64,
    /// Where the legend goes.
    pub legend: SeriesLabelPosition,
}

impl Chart {
    /// The x range covering every finite point of the series `which` (indices into
    /// `lines`), or `(0, 1)` when they have none.
    pub fn x_of(lines: &[Line], which: &[usize]) -> (f64, f64) {
        let xs = which
            .iter()
            .flat_map(|&k| lines[k].points.iter().map(|p| p.0))
            .filter(|x| x.is_finite());
        let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        if lo < hi {
            (lo, hi)
        } else {
            (0.0, 1.0)
        }
    }

    fn y_range(&self) -> (f64, f64) {
        let (x0, x1) = self.x;
        let (mut lo, mut hi) = (self.y_includes, self.y_includes);
        for &(x, y) in self.lines.iter().flat_map(|l| l.points.iter()) {
            if x.is_finite() && y.is_finite() && x >= x0 && x <= x1 {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
        if hi - lo < 1e-12 {
            hi = lo + 1.0;
        }
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

impl Picture for Chart {
    fn size(&self) -> (u32, u32) {
        (1000, 660)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let (x0, x1) = self.x;
        let (y0, y1) = self.y_range();
        let inside = |&&(x, y): &&(f64, f64)| x.is_finite() && y.is_finite() && x >= x0 && x <= x1;
        let mut c = ChartBuilder::on(root)
            .caption(&self.title, (FAMILY, caption_size(&self.title)))
            .margin(18)
            .x_label_area_size(50)
            .y_label_area_size(75)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(perr)?;
        c.configure_mesh()
            .x_desc(&self.xlabel)
            .y_desc(&self.ylabel)
            .label_style((FAMILY, 16))
            .axis_desc_style((FAMILY, 18))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(perr)?;
        for s in &self.lines {
            let color = s.color;
            let pts = s.points.iter().filter(inside);
            let drawn = match s.style {
                Style::Markers => c
                    .draw_series(pts.map(|&p| Circle::new(p, 4, color.filled())))
                    .map_err(perr)?,
                Style::Line | Style::Thin => {
                    let w = if s.style == Style::Line { 2 } else { 1 };
                    c.draw_series(LineSeries::new(pts.copied(), color.stroke_width(w)))
                        .map_err(perr)?
                }
            };
            match s.style {
                Style::Markers => drawn
                    .label(&s.label)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled())),
                _ => drawn.label(&s.label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                }),
            };
        }
        c.configure_series_labels()
            .position(self.legend.clone())
            .label_font((FAMILY, 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(perr)?;
        Ok(())
    }
}

/// The caption's font size (px): 19, smaller for a title of more than 95 characters so
/// that it fits the chart's width (about 10 px a character at 19 px), never below 10.
fn caption_size(title: &str) -> f64 {
    let n = title.chars().count() as f64;
    (19.0 * 95.0 / n).clamp(10.0, 19.0)
}

#[cfg(test)]
mod tests {
    use super::caption_size;

    #[test]
    fn a_long_title_gets_a_smaller_caption_that_fits() {
        assert_eq!(
            caption_size("Surge front: dam_break_dry, l0 = 0.005 m"),
            19.0
        );
        let long = "x".repeat(160);
        let size = caption_size(&long);
        assert!(size < 19.0 && 160.0 * size * 10.0 / 19.0 <= 960.0, "{size}");
        assert_eq!(caption_size(&"x".repeat(400)), 10.0);
    }
}
