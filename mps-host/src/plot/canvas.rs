//! Where pictures are drawn: a [`Picture`] draws itself on any plotters backend, and
//! [`save`] writes it as PNG (bitmap, text from the bundled font) or SVG; [`rgb`] gives
//! its pixels for the frames of a movie.

use crate::output::files::write_atomic;
use anyhow::{bail, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
/// The font family every picture uses (the bundled DejaVu Sans in PNG).
pub const FAMILY: &str = "sans-serif";

/// The file format of `mps plot`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// PNG bitmaps.
    #[default]
    Png,
    /// SVG vector drawings.
    Svg,
}

impl Format {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

/// Something `mps plot` draws.
pub trait Picture {
    /// Width and height (px).
    fn size(&self) -> (u32, u32);
    /// Draws on `root`, already filled white.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// A drawing error as an `anyhow` error.
pub fn perr<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing: {e}")
}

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

/// The RGB pixels of `pic` (row-major, 3 bytes per pixel).
pub fn rgb(pic: &impl Picture) -> Result<Vec<u8>> {
    register_font()?;
    let (w, h) = pic.size();
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        pic.draw(&root)?;
        root.present().map_err(perr)?;
    }
    Ok(buf)
}

/// Writes `pic` as `stem.<png|svg>`; returns the path written.
pub fn save(stem: &Path, format: Format, pic: &impl Picture) -> Result<PathBuf> {
    let path = stem.with_extension(format.extension());
    let bytes = match format {
        Format::Png => {
            let (w, h) = pic.size();
            png_bytes(&rgb(pic)?, w, h)?
        }
        Format::Svg => {
            register_font()?;
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, pic.size()).into_drawing_area();
                root.fill(&WHITE).map_err(perr)?;
                pic.draw(&root)?;
                root.present().map_err(perr)?;
            }
            text.into_bytes()
        }
    };
    write_atomic(&path, &bytes).with_context(|| format!("drawing {}", path.display()))?;
    Ok(path)
}

fn png_bytes(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut wr = enc.write_header().context("encoding PNG")?;
    wr.write_image_data(rgb).context("encoding PNG")?;
    wr.finish().context("encoding PNG")?;
    Ok(out)
}
