//! PNG pictures: the grey map, provenance colours per source, and a stage heat map with a legend.
//!
//! Pictures are drawn the way a map is looked at: the top row of the image is the last row of
//! the grid (the side away from the origin), as in a map_saver PGM.

use std::path::Path;

use crate::error::{Error, ErrorKind};
use crate::fusion::KnowledgeMap;
use crate::geometry::GridGeometry;
use crate::mapfile::write_atomically;
use crate::occupancy::{CellState, OccupancyGrid, UNKNOWN};
use crate::region::Region;

/// An RGB colour.
pub type Rgb = [u8; 3];

/// The grey of unknown cells, as map_saver writes them.
pub const UNKNOWN_GREY: Rgb = [205, 205, 205];

/// One colour per source, in source order (repeating after eight): blue, orange, green, red,
/// purple, brown, pink, olive.
pub const SOURCE_PALETTE: [Rgb; 8] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [188, 189, 34],
];

/// The largest picture [`RgbImage::scaled`] draws: 2^28 pixels (768 MiB of RGB).
const MAX_PIXELS: usize = 1 << 28;

/// An 8-bit RGB image, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbImage {
    width: usize,
    height: usize,
    pixels: Vec<u8>,
}

impl RgbImage {
    /// An image filled with one colour (sizes come from grids, whose cell counts are bounded).
    pub(crate) fn filled(width: usize, height: usize, colour: Rgb) -> RgbImage {
        RgbImage {
            width,
            height,
            pixels: colour.repeat(width * height),
        }
    }

    /// Pixels per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The RGB bytes, row-major from the top.
    pub fn pixels(&self) -> &[u8] {
        &self.pixels
    }

    /// The colour of a pixel (column `x`, row `y` from the top), `None` outside.
    pub fn pixel(&self, x: usize, y: usize) -> Option<Rgb> {
        (x < self.width && y < self.height).then(|| {
            let i = 3 * (y * self.width + x);
            [self.pixels[i], self.pixels[i + 1], self.pixels[i + 2]]
        })
    }

    fn put(&mut self, x: usize, y: usize, colour: Rgb) {
        if x < self.width && y < self.height {
            let i = 3 * (y * self.width + x);
            self.pixels[i..i + 3].copy_from_slice(&colour);
        }
    }

    /// The image with each pixel drawn as a `factor × factor` block (a factor of 0 counts as 1).
    ///
    /// # Errors
    /// [`ErrorKind::OutOfRange`] naming `scale` when the result would exceed 2^28 pixels.
    pub fn scaled(&self, factor: usize) -> Result<RgbImage, Error> {
        let factor = factor.max(1);
        let pixels = (self.width * self.height)
            .checked_mul(factor)
            .and_then(|n| n.checked_mul(factor));
        if pixels.is_none_or(|n| n > MAX_PIXELS) {
            return Err(Error::out_of_range(
                "scale",
                factor,
                "at most 2^28 pixels in the picture",
            ));
        }
        let mut out = RgbImage::filled(self.width * factor, self.height * factor, [0, 0, 0]);
        for y in 0..out.height {
            for x in 0..out.width {
                let colour = self
                    .pixel(x / factor, y / factor)
                    .expect("inside the source");
                out.put(x, y, colour);
            }
        }
        Ok(out)
    }

    /// The PNG encoding.
    ///
    /// # Errors
    /// [`ErrorKind::Unrepresentable`] if the encoder refuses the image (e.g. a zero size).
    pub fn encode_png(&self) -> Result<Vec<u8>, Error> {
        let fail = |e: png::EncodingError| {
            Error::new(ErrorKind::Unrepresentable {
                message: format!(
                    "PNG encoding of a {}x{} image failed: {e}",
                    self.width, self.height
                ),
            })
        };
        let (width, height) = (
            u32::try_from(self.width)
                .map_err(|_| Error::out_of_range("width", self.width, "<= 2^32 - 1"))?,
            u32::try_from(self.height)
                .map_err(|_| Error::out_of_range("height", self.height, "<= 2^32 - 1"))?,
        );
        let mut bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut bytes, width, height);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let mut writer = encoder.write_header().map_err(fail)?;
            writer.write_image_data(&self.pixels).map_err(fail)?;
            writer.finish().map_err(fail)?;
        }
        Ok(bytes)
    }

    /// Write the image as a PNG file, atomically (a temporary file, then a rename).
    ///
    /// # Errors
    /// As [`RgbImage::encode_png`], or [`ErrorKind::Io`] naming the file.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        write_atomically(path, &self.encode_png()?)
    }
}

/// Draw one colour per cell: `colour(index)` for the cell at a row-major grid index.
fn draw_cells(geometry: &GridGeometry, colour: impl Fn(usize) -> Rgb) -> RgbImage {
    let (width, height) = (geometry.width(), geometry.height());
    let mut image = RgbImage::filled(width, height, UNKNOWN_GREY);
    for row in 0..height {
        for x in 0..width {
            image.put(x, height - 1 - row, colour(row * width + x));
        }
    }
    image
}

/// The grey map: unknown 205, and known values from white (0, free) to black (100, occupied).
pub fn grey(grid: &OccupancyGrid) -> RgbImage {
    let data = grid.data();
    draw_cells(grid.geometry(), |i| match data[i] {
        UNKNOWN => UNKNOWN_GREY,
        v => {
            let shade = (255.0 * (1.0 - f64::from(v) / 100.0)).round() as u8;
            [shade; 3]
        }
    })
}

/// The knowledge map coloured by provenance: each known cell in the colour of the source its
/// fused value comes from ([`SOURCE_PALETTE`]), light for free and dark for occupied; unknown
/// cells grey.
pub fn provenance(knowledge: &KnowledgeMap) -> RgbImage {
    let sources = knowledge.provenance();
    let fused = knowledge.fused().data();
    let thresholds = knowledge.thresholds();
    draw_cells(knowledge.geometry(), |i| match sources[i] {
        None => UNKNOWN_GREY,
        Some(source) => {
            let base = SOURCE_PALETTE[source.index() % SOURCE_PALETTE.len()];
            match thresholds.classify(fused[i]) {
                CellState::Occupied => mix(base, [0, 0, 0], 0.55),
                CellState::Free => mix(base, [255, 255, 255], 0.55),
                CellState::Unknown => base,
            }
        }
    })
}

/// Outline a region on a picture of its grid: the region's cells that have a 4-neighbour outside
/// it are painted `colour` (the red box of the report's Figure 2).
///
/// # Errors
/// [`ErrorKind::DataLength`] if the image is not one pixel per cell of the region's grid.
pub fn outline(image: &mut RgbImage, region: &Region, colour: Rgb) -> Result<(), Error> {
    let geometry = region.geometry();
    if image.width * image.height != geometry.cell_count() || image.width != geometry.width() {
        return Err(Error::data_length(
            "image",
            geometry.cell_count(),
            image.width * image.height,
        ));
    }
    let (width, height) = (geometry.width(), geometry.height());
    let inside = |x: isize, y: isize| {
        x >= 0
            && y >= 0
            && (x as usize) < width
            && (y as usize) < height
            && region.mask().contains(y as usize * width + x as usize)
    };
    for cell in region.cells() {
        let (x, y) = (cell.x as isize, cell.y as isize);
        if !(inside(x - 1, y) && inside(x + 1, y) && inside(x, y - 1) && inside(x, y + 1)) {
            image.put(cell.x, height - 1 - cell.y, colour);
        }
    }
    Ok(())
}

/// The colour of cells never reached in a stage heat map.
pub const NEVER_COLOUR: Rgb = [235, 235, 235];

/// Control points of the heat map's colour scale (dark purple through teal to yellow, close to
/// viridis), spaced evenly from the first stage to the last.
const SCALE: [Rgb; 5] = [
    [68, 1, 84],
    [59, 82, 139],
    [33, 145, 140],
    [94, 201, 98],
    [253, 231, 37],
];

fn scale_colour(t: f64) -> Rgb {
    let t = t.clamp(0.0, 1.0) * (SCALE.len() - 1) as f64;
    let k = (t.floor() as usize).min(SCALE.len() - 2);
    mix(SCALE[k], SCALE[k + 1], t - k as f64)
}

fn mix(a: Rgb, b: Rgb, t: f64) -> Rgb {
    let channel =
        |i: usize| (f64::from(a[i]) + (f64::from(b[i]) - f64::from(a[i])) * t).round() as u8;
    [channel(0), channel(1), channel(2)]
}

/// A stage heat map: each cell coloured by the stage (e.g. the fixed-point iteration) at which it
/// entered, [`NEVER_COLOUR`] where it holds `never`, drawn `scale` pixels per cell, with a legend
/// beneath: the colour bar from the first stage to the last, labelled with both.
///
/// # Errors
/// [`ErrorKind::DataLength`] if `stages` does not have one entry per cell, or as
/// [`RgbImage::scaled`] for a scale too large.
pub fn stage_heat_map(
    geometry: &GridGeometry,
    stages: &[u32],
    never: u32,
    scale: usize,
) -> Result<RgbImage, Error> {
    if stages.len() != geometry.cell_count() {
        return Err(Error::data_length(
            "stages",
            geometry.cell_count(),
            stages.len(),
        ));
    }
    let reached = stages.iter().copied().filter(|&s| s != never);
    let (first, last) = reached.fold((u32::MAX, 0), |(lo, hi), s| (lo.min(s), hi.max(s)));
    let span = f64::from(last.saturating_sub(first)).max(1.0);
    let map = draw_cells(geometry, |i| match stages[i] {
        s if s == never => NEVER_COLOUR,
        s => scale_colour(f64::from(s - first) / span),
    })
    .scaled(scale)?;
    if first > last {
        return Ok(map);
    }
    Ok(with_legend(map, first, last))
}

/// The map with a legend strip beneath it: a colour bar, the first stage at its left end and the
/// last at its right.
fn with_legend(map: RgbImage, first: u32, last: u32) -> RgbImage {
    let glyph_scale = 2;
    let text_height = 5 * glyph_scale;
    let bar_height = 8;
    let margin = 4;
    let legend_height = margin + bar_height + margin + text_height + margin;
    // Wide enough for both labels and a gap between them; a narrower map is padded with white.
    let labels = text_width(&first.to_string(), glyph_scale)
        + text_width(&last.to_string(), glyph_scale)
        + 4 * glyph_scale;
    let width = map.width.max(2 * margin + labels);
    let mut image = RgbImage::filled(width, map.height + legend_height, [255, 255, 255]);
    for y in 0..map.height {
        for x in 0..map.width {
            image.put(x, y, map.pixel(x, y).expect("inside the map"));
        }
    }
    let bar_top = map.height + margin;
    let bar_width = width - 2 * margin;
    for x in 0..bar_width {
        let colour = scale_colour(x as f64 / (bar_width.max(2) - 1) as f64);
        for y in bar_top..bar_top + bar_height {
            image.put(margin + x, y, colour);
        }
    }
    let text_top = bar_top + bar_height + margin;
    draw_text(
        &mut image,
        &first.to_string(),
        margin,
        text_top,
        glyph_scale,
    );
    let last_text = last.to_string();
    let right = width - margin - text_width(&last_text, glyph_scale);
    draw_text(&mut image, &last_text, right, text_top, glyph_scale);
    image
}

/// Digits 0–9 in a 3 × 5 pixel font, one row per entry, most significant bit on the left.
const DIGITS: [[u8; 5]; 10] = [
    [0b111, 0b101, 0b101, 0b101, 0b111],
    [0b010, 0b110, 0b010, 0b010, 0b111],
    [0b111, 0b001, 0b111, 0b100, 0b111],
    [0b111, 0b001, 0b111, 0b001, 0b111],
    [0b101, 0b101, 0b111, 0b001, 0b001],
    [0b111, 0b100, 0b111, 0b001, 0b111],
    [0b111, 0b100, 0b111, 0b101, 0b111],
    [0b111, 0b001, 0b010, 0b010, 0b010],
    [0b111, 0b101, 0b111, 0b101, 0b111],
    [0b111, 0b101, 0b111, 0b001, 0b111],
];

fn text_width(text: &str, scale: usize) -> usize {
    text.len() * 4 * scale
}

fn draw_text(image: &mut RgbImage, text: &str, left: usize, top: usize, scale: usize) {
    for (k, digit) in text.bytes().filter(u8::is_ascii_digit).enumerate() {
        let glyph = DIGITS[usize::from(digit - b'0')];
        for (row, bits) in glyph.iter().enumerate() {
            for column in 0..3 {
                if bits & (0b100 >> column) != 0 {
                    for dy in 0..scale {
                        for dx in 0..scale {
                            image.put(
                                left + (4 * k + column) * scale + dx,
                                top + row * scale + dy,
                                [0, 0, 0],
                            );
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Cell, Pose2};

    #[test]
    fn top_row_of_the_picture_is_the_far_row_of_the_grid() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 2, 2).unwrap();
        let grid = OccupancyGrid::from_data(g, vec![100, 0, -1, 50]).unwrap();
        let image = grey(&grid);
        assert_eq!(image.pixel(0, 1), Some([0, 0, 0]));
        assert_eq!(image.pixel(1, 1), Some([255, 255, 255]));
        assert_eq!(image.pixel(0, 0), Some(UNKNOWN_GREY));
        assert_eq!(image.pixel(1, 0), Some([128, 128, 128]));
    }

    #[test]
    fn heat_map_has_a_legend_and_marks_never() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 20, 2).unwrap();
        let mut stages = vec![u32::MAX; 40];
        stages[0] = 0;
        stages[1] = 12;
        let image = stage_heat_map(&g, &stages, u32::MAX, 3).unwrap();
        assert!(image.height() > 6);
        assert_eq!(image.pixel(0, 5), Some(SCALE[0]));
        assert_eq!(image.pixel(3, 5), Some(SCALE[4]));
        assert_eq!(image.pixel(6, 5), Some(NEVER_COLOUR));
        assert!(stage_heat_map(&g, &stages[1..], u32::MAX, 1).is_err());
        let png = image.encode_png().unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }

    #[test]
    fn outline_paints_the_border_only() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 5, 5).unwrap();
        let mut image = grey(&OccupancyGrid::free(g));
        let region = Region::from_cell_box(g, 1..4, 1..4);
        outline(&mut image, &region, [255, 0, 0]).unwrap();
        assert_eq!(image.pixel(1, 1), Some([255, 0, 0]));
        assert_eq!(image.pixel(2, 2), Some([255, 255, 255]));
        assert!(region.contains(Cell::new(2, 2)));
    }
}
