//! Binary (P5) and plain (P2) PGM images with 8-bit samples, as map_saver writes them.

use std::path::Path;

use crate::error::{Error, ErrorKind};

use super::picture::Picture;

/// The binary (P5) encoding, maxval 255, as map_saver writes it (the alpha channel, if any, is
/// the caller's to have checked).
pub(super) fn encode_pgm(picture: &Picture) -> Vec<u8> {
    let header = format!(
        "P5\n# CREATOR: del-grid\n{} {}\n255\n",
        picture.width, picture.height
    );
    let mut bytes = Vec::with_capacity(header.len() + picture.pixels.len());
    bytes.extend_from_slice(header.as_bytes());
    bytes.extend_from_slice(&picture.pixels);
    bytes
}

/// A reader over the header tokens of a PGM.
struct Header<'a> {
    bytes: &'a [u8],
    position: usize,
    file: &'a Path,
}

impl Header<'_> {
    fn error(&self, offset: usize, message: impl Into<String>) -> Error {
        Error::new(ErrorKind::Image {
            file: self.file.to_path_buf(),
            offset: Some(offset),
            message: message.into(),
        })
    }

    /// Skip whitespace and `#` comments (which run to the end of the line).
    fn skip_separators(&mut self) {
        while let Some(&b) = self.bytes.get(self.position) {
            if b.is_ascii_whitespace() {
                self.position += 1;
            } else if b == b'#' {
                while self.bytes.get(self.position).is_some_and(|&b| b != b'\n') {
                    self.position += 1;
                }
            } else {
                break;
            }
        }
    }

    /// The next unsigned decimal number, named `field` in errors.
    fn number(&mut self, field: &str) -> Result<usize, Error> {
        self.skip_separators();
        let start = self.position;
        while self
            .bytes
            .get(self.position)
            .is_some_and(u8::is_ascii_digit)
        {
            self.position += 1;
        }
        if start == self.position {
            return Err(match self.bytes.get(start) {
                None => self.error(start, format!("file ends before the {field}")),
                Some(_) => self.error(start, format!("expected the {field}, a decimal number")),
            });
        }
        let text = std::str::from_utf8(&self.bytes[start..self.position]).unwrap_or_default();
        text.parse()
            .map_err(|_| self.error(start, format!("{field} `{text}` is too large")))
    }
}

/// Parse a PGM image; `file` is named in errors.
///
/// # Errors
/// [`ErrorKind::Image`] naming the file and byte offset: a magic other than `P5` or `P2`, a
/// missing or malformed width, height or maxval, a maxval other than 255, a zero size, too few
/// or too many samples, a plain sample above 255.
pub fn parse_pgm(bytes: &[u8], file: &Path) -> Result<Picture, Error> {
    let mut header = Header {
        bytes,
        position: 0,
        file,
    };
    let binary = match bytes.get(..2) {
        Some(b"P5") => true,
        Some(b"P2") => false,
        _ => return Err(header.error(0, "not a PGM image (expected magic `P5` or `P2`)")),
    };
    header.position = 2;
    let width_offset = header.position;
    let width = header.number("width")?;
    let height = header.number("height")?;
    if width == 0 || height == 0 {
        return Err(header.error(
            width_offset,
            format!("image size {width}x{height} is empty"),
        ));
    }
    let maxval_offset = header.position;
    let maxval = header.number("maxval")?;
    if maxval != 255 {
        return Err(header.error(
            maxval_offset,
            format!("maxval {maxval} is not supported (map files use 8-bit samples, maxval 255)"),
        ));
    }
    let count = width
        .checked_mul(height)
        .filter(|&n| n <= u32::MAX as usize)
        .ok_or_else(|| {
            header.error(
                width_offset,
                format!("image size {width}x{height} is too large"),
            )
        })?;
    let pixels = if binary {
        // Exactly one whitespace byte separates the maxval from the samples.
        match bytes.get(header.position) {
            Some(b) if b.is_ascii_whitespace() => header.position += 1,
            _ => return Err(header.error(header.position, "expected whitespace after the maxval")),
        }
        let samples = &bytes[header.position..];
        if samples.len() != count {
            let what = if samples.len() < count {
                "truncated"
            } else {
                "trailing data"
            };
            return Err(header.error(
                header.position,
                format!(
                    "{what}: expected {count} samples for {width}x{height}, found {}",
                    samples.len()
                ),
            ));
        }
        samples.to_vec()
    } else {
        // Each plain sample takes at least two bytes, so the file bounds what to reserve.
        let mut pixels = Vec::with_capacity(count.min(bytes.len() / 2 + 1));
        for _ in 0..count {
            let offset = header.position;
            let sample = header.number("sample")?;
            pixels.push(u8::try_from(sample).map_err(|_| {
                header.error(offset, format!("sample {sample} is above maxval 255"))
            })?);
        }
        header.skip_separators();
        if header.position != bytes.len() {
            return Err(header.error(header.position, "trailing data after the last sample"));
        }
        pixels
    };
    Ok(Picture::opaque(width, height, pixels))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_and_plain_read_alike() {
        let image = Picture::opaque(3, 2, vec![0, 205, 254, 254, 254, 0]);
        let file = Path::new("m.pgm");
        assert_eq!(parse_pgm(&encode_pgm(&image), file).unwrap(), image);
        let plain = b"P2\n# comment\n3 2\n255\n0 205 254\n254 254 0\n";
        assert_eq!(parse_pgm(plain, file).unwrap(), image);
    }

    #[test]
    fn malformed_images_name_file_and_offset() {
        let file = Path::new("m.pgm");
        let message = |bytes: &[u8]| parse_pgm(bytes, file).unwrap_err().to_string();
        assert!(message(b"P6\n1 1\n255\n\0").contains("m.pgm (byte 0): not a PGM"));
        assert!(message(b"P5\n2 x\n255\n\0\0").contains("expected the height"));
        assert!(message(b"P5\n2 2\n65535\n").contains("maxval 65535"));
        assert!(message(b"P5\n2 2\n255\n\0\0\0").contains("truncated: expected 4 samples"));
        assert!(message(b"P5\n1 1\n255\n\0\0").contains("trailing data"));
        assert!(message(b"P5\n0 1\n255\n").contains("empty"));
        assert!(message(b"P2\n1 1\n255\n256\n").contains("above maxval"));
        assert!(message(b"P5\n99999999999999999999999 1\n255\n").contains("too large"));
        assert!(message(b"P5").contains("file ends before the width"));
    }
}
