//! PNG map pictures: read in any 8- or 16-bit colour type as grey (+ alpha), written as 8-bit grey.

use std::io::Cursor;
use std::path::Path;

use crate::error::{Error, ErrorKind};

use super::picture::Picture;

/// The most pixels a map picture may have (16384 × 16384).
const MAX_PIXELS: usize = 1 << 28;

/// The first eight bytes of every PNG file.
pub(super) const SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

fn image_error(file: &Path, message: String) -> Error {
    Error::new(ErrorKind::Image {
        file: file.to_path_buf(),
        offset: None,
        message,
    })
}

/// Parse a PNG picture; `file` is named in errors.
///
/// Palette and low bit depths are expanded and 16-bit samples reduced to 8 bits; a colour pixel
/// reads as the mean of its red, green and blue samples (map_server's rule), and an alpha channel
/// (or a transparency chunk) is kept.
///
/// # Errors
/// [`ErrorKind::Image`] naming the file, with the decoder's message; a picture of more than
/// 2^28 pixels is refused.
pub fn parse_png(bytes: &[u8], file: &Path) -> Result<Picture, Error> {
    let fail = |e: png::DecodingError| image_error(file, format!("malformed PNG: {e}"));
    // A small compressed file can claim a huge picture: the decoder may allocate at most
    // 1 GiB, and the picture may hold at most 2^28 pixels.
    let mut decoder =
        png::Decoder::new_with_limits(Cursor::new(bytes), png::Limits { bytes: 1 << 30 });
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().map_err(fail)?;
    let (width, height) = {
        let info = reader.info();
        (info.width as usize, info.height as usize)
    };
    if width
        .checked_mul(height)
        .is_none_or(|n| n == 0 || n > MAX_PIXELS)
    {
        return Err(image_error(
            file,
            format!("image size {width}x{height} is not supported"),
        ));
    }
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| image_error(file, format!("image size {width}x{height} is too large")))?;
    let mut buffer = vec![0; size];
    let frame = reader.next_frame(&mut buffer).map_err(fail)?;
    buffer.truncate(frame.buffer_size());
    let channels = frame.color_type.samples();
    if frame.bit_depth != png::BitDepth::Eight || buffer.len() < width * height * channels {
        return Err(image_error(
            file,
            "unexpected sample layout after decoding".into(),
        ));
    }
    let pixel_count = width * height;
    let samples = |k: usize| {
        buffer
            .chunks_exact(channels)
            .take(pixel_count)
            .map(move |p| p[k])
    };
    let (pixels, alpha): (Vec<u8>, Option<Vec<u8>>) = match frame.color_type {
        png::ColorType::Grayscale => (samples(0).collect(), None),
        png::ColorType::GrayscaleAlpha => (samples(0).collect(), Some(samples(1).collect())),
        png::ColorType::Rgb | png::ColorType::Rgba => {
            let grey = buffer
                .chunks_exact(channels)
                .take(pixel_count)
                .map(|p| {
                    ((u16::from(p[0]) + u16::from(p[1]) + u16::from(p[2])) as f64 / 3.0).round()
                        as u8
                })
                .collect();
            let alpha = (frame.color_type == png::ColorType::Rgba).then(|| samples(3).collect());
            (grey, alpha)
        }
        png::ColorType::Indexed => {
            return Err(image_error(
                file,
                "palette left unexpanded by the decoder".into(),
            ))
        }
    };
    Ok(Picture {
        width,
        height,
        pixels,
        alpha,
    })
}

/// The PNG encoding: 8-bit grey, or grey + alpha when the picture has an alpha channel.
pub(super) fn encode_png(picture: &Picture) -> Result<Vec<u8>, Error> {
    let fail = |e: png::EncodingError| {
        Error::new(ErrorKind::Unrepresentable {
            message: format!(
                "PNG encoding of a {}x{} picture failed: {e}",
                picture.width, picture.height
            ),
        })
    };
    let width = u32::try_from(picture.width)
        .map_err(|_| Error::out_of_range("width", picture.width, "<= 2^32 - 1"))?;
    let height = u32::try_from(picture.height)
        .map_err(|_| Error::out_of_range("height", picture.height, "<= 2^32 - 1"))?;
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_depth(png::BitDepth::Eight);
        let data = match &picture.alpha {
            None => {
                encoder.set_color(png::ColorType::Grayscale);
                picture.pixels.clone()
            }
            Some(alpha) => {
                encoder.set_color(png::ColorType::GrayscaleAlpha);
                picture
                    .pixels
                    .iter()
                    .zip(alpha)
                    .flat_map(|(&g, &a)| [g, a])
                    .collect()
            }
        };
        let mut writer = encoder.write_header().map_err(fail)?;
        writer.write_image_data(&data).map_err(fail)?;
        writer.finish().map_err(fail)?;
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grey_and_alpha_round_trip() {
        let picture = Picture {
            width: 3,
            height: 2,
            pixels: vec![0, 205, 254, 10, 20, 30],
            alpha: Some(vec![255, 0, 255, 255, 255, 128]),
        };
        let bytes = encode_png(&picture).unwrap();
        assert_eq!(parse_png(&bytes, Path::new("m.png")).unwrap(), picture);
        let opaque = Picture::opaque(3, 2, picture.pixels.clone());
        let bytes = encode_png(&opaque).unwrap();
        assert_eq!(parse_png(&bytes, Path::new("m.png")).unwrap(), opaque);
    }

    #[test]
    fn colour_reads_as_the_mean_of_its_channels() {
        let mut bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut bytes, 2, 1);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let mut writer = encoder.write_header().unwrap();
            writer.write_image_data(&[255, 0, 0, 10, 20, 31]).unwrap();
        }
        let picture = parse_png(&bytes, Path::new("c.png")).unwrap();
        assert_eq!(picture.pixels, vec![85, 20]);
        assert_eq!(picture.alpha, None);
    }

    #[test]
    fn a_broken_png_names_the_file() {
        let mut bytes = encode_png(&Picture::opaque(2, 2, vec![0; 4])).unwrap();
        bytes.truncate(bytes.len() - 20);
        let message = parse_png(&bytes, Path::new("broken.png"))
            .unwrap_err()
            .to_string();
        assert!(
            message.starts_with("broken.png: malformed PNG"),
            "{message}"
        );
    }
}
