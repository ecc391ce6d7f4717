//! The picture half of a map file: grey samples and an optional alpha channel, in PGM or PNG.

use std::path::Path;

use crate::error::{Error, ErrorKind};

use super::{pgm, png_file};

/// The image formats a map's picture may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum ImageFormat {
    /// Binary PGM (P5), what map_saver writes by default; no alpha channel.
    #[default]
    Pgm,
    /// PNG, 8-bit grey, with an alpha channel when some pixel is transparent.
    Png,
}

impl ImageFormat {
    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Pgm => "pgm",
            ImageFormat::Png => "png",
        }
    }
}

/// A greyscale picture, rows top to bottom as in the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Picture {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `width * height` grey samples, row-major, first row at the top of the picture.
    pub pixels: Vec<u8>,
    /// One alpha sample per pixel (255 opaque), when the file has an alpha channel.
    pub alpha: Option<Vec<u8>>,
}

impl Picture {
    /// An opaque picture.
    pub fn opaque(width: usize, height: usize, pixels: Vec<u8>) -> Picture {
        Picture {
            width,
            height,
            pixels,
            alpha: None,
        }
    }

    /// The picture encoded in a format.
    ///
    /// # Errors
    /// [`ErrorKind::DataLength`] if the samples are not `width * height`;
    /// [`ErrorKind::Unrepresentable`] for a transparent pixel in a PGM, which has no alpha
    /// channel; for a PNG, as the encoder reports.
    pub fn encode(&self, format: ImageFormat) -> Result<Vec<u8>, Error> {
        let samples = self.width.saturating_mul(self.height);
        if self.pixels.len() != samples {
            return Err(Error::data_length("pixels", samples, self.pixels.len()));
        }
        if let Some(alpha) = self.alpha.as_ref().filter(|a| a.len() != samples) {
            return Err(Error::data_length("alpha", samples, alpha.len()));
        }
        match format {
            ImageFormat::Pgm => {
                if let Some(index) = self
                    .alpha
                    .as_ref()
                    .and_then(|alpha| alpha.iter().position(|&a| a < 255))
                {
                    return Err(Error::new(ErrorKind::Unrepresentable {
                        message: format!(
                            "pixel {index} is transparent, and a PGM has no alpha channel; write a PNG instead"
                        ),
                    }));
                }
                Ok(pgm::encode_pgm(self))
            }
            ImageFormat::Png => png_file::encode_png(self),
        }
    }
}

/// Parse a map picture, PGM or PNG by its first bytes; `file` is named in errors.
///
/// # Errors
/// [`ErrorKind::Image`] naming the file: neither format, or malformed (see [`parse_pgm`] and
/// [`parse_png`]).
///
/// [`parse_pgm`]: super::parse_pgm
/// [`parse_png`]: super::parse_png
pub fn parse_image(bytes: &[u8], file: &Path) -> Result<Picture, Error> {
    if bytes.starts_with(png_file::SIGNATURE) {
        png_file::parse_png(bytes, file)
    } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
        pgm::parse_pgm(bytes, file)
    } else {
        Err(Error::new(ErrorKind::Image {
            file: file.to_path_buf(),
            offset: Some(0),
            message: "neither a PGM (`P5`, `P2`) nor a PNG image".into(),
        }))
    }
}
