//! Map files as nav2 map_server reads them and map_saver writes them: an image and a YAML file.
//!
//! The image is a PGM (what map_saver writes by default) or a PNG (which can carry the alpha
//! channel scale mode uses for unknown cells).
//!
//! The image's first row is the *top* of the map, while a grid's row 0 lies at the origin (the
//! bottom): [`decode`] and [`encode`] flip the rows. Pixels map to occupancy as in map_server:
//! the occupancy of a pixel `p` is `(255 − p) / 255` (`p / 255` with `negate`), and then
//!
//! - **trinary**: occupied (100) if at least `occupied_thresh`, free (0) if at most
//!   `free_thresh`, unknown (−1) otherwise. Written as 0 / 254 / 205, as map_saver writes it;
//!   so grey 205 (occupancy 0.19608) reads back unknown against `free_thresh: 0.196`.
//! - **scale**: as trinary at the ends, `rint(100 (occ − free) / (occupied − free))` in
//!   between; unknown cells are written as transparent pixels. A PGM has no alpha channel, so a
//!   grid with unknown cells cannot be written to one in this mode
//!   ([`ErrorKind::Unrepresentable`]) rather than be written wrong. With thresholds 0 and 1 every
//!   value 0..=100 round-trips exactly.
//! - **raw**: the pixel is the value, 255 is unknown; `negate` does not apply. Other pixels
//!   (101..=254) are refused, where map_server would quietly read them as unknown.
//!
//! In trinary and scale mode a pixel that is not fully opaque reads as unknown, as in
//! map_server.
//!
//! Round trips (writing a grid and reading it back) are exact: in raw mode for every grid; in
//! trinary mode for grids of −1, 0 and 100, and for any grid up to its reading (every cell reads
//! free, occupied or unknown as before); in scale mode with thresholds 0 and 1.
//!
//! Files are written to a temporary file beside the target and renamed over it, so a failed
//! write never leaves a broken file where a good one was.

mod pgm;
mod picture;
mod png_file;
mod yaml;

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

pub use pgm::parse_pgm;
pub use picture::{parse_image, ImageFormat, Picture};
pub use png_file::parse_png;
pub use yaml::{parse_metadata, MapMetadata, MapMode};

use crate::error::{Error, ErrorKind};
use crate::geometry::GridGeometry;
use crate::occupancy::{CellState, OccupancyGrid, Thresholds, FREE, OCCUPIED, UNKNOWN};

/// A map read from disk: the grid and the metadata it was read with.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedMap {
    /// The occupancy grid, row 0 at the origin.
    pub grid: OccupancyGrid,
    /// What the YAML file said.
    pub metadata: MapMetadata,
    /// The image file as opened (the YAML's `image` resolved against the YAML's directory).
    pub image_path: PathBuf,
}

/// Read a map from its YAML file (and the image it names).
///
/// # Errors
/// [`ErrorKind::Io`] naming the file that could not be read, [`ErrorKind::Yaml`] or
/// [`ErrorKind::Image`] naming the place of a malformed file.
///
/// # Example
/// ```no_run
/// let map = del_grid::mapfile::load_map("maps/floor.yaml")?;
/// println!("{}", map.grid.geometry());
/// # Ok::<(), del_grid::Error>(())
/// ```
pub fn load_map(yaml_path: impl AsRef<Path>) -> Result<LoadedMap, Error> {
    let yaml_path = yaml_path.as_ref();
    let text = fs::read_to_string(yaml_path).map_err(|e| Error::io(yaml_path, e))?;
    let metadata = parse_metadata(&text, yaml_path)?;
    let image_path = yaml_path
        .parent()
        .unwrap_or_else(|| Path::new(""))
        .join(&metadata.image);
    let bytes = fs::read(&image_path).map_err(|e| Error::io(&image_path, e))?;
    let image = parse_image(&bytes, &image_path)?;
    let grid = decode(&image, &metadata, &image_path)?;
    Ok(LoadedMap {
        grid,
        metadata,
        image_path,
    })
}

/// The grid an image stands for under its metadata; `file` is named in errors.
///
/// # Errors
/// [`ErrorKind::Image`] naming `file` for a raw-mode pixel outside 0..=100 and 255, or a picture
/// too large for a grid; [`ErrorKind::DataLength`] for a picture whose sample count is not
/// `width * height`.
pub fn decode(
    image: &Picture,
    metadata: &MapMetadata,
    file: &Path,
) -> Result<OccupancyGrid, Error> {
    let geometry = GridGeometry::new(
        metadata.origin,
        metadata.resolution,
        image.width,
        image.height,
    )
    .map_err(|e| {
        Error::new(ErrorKind::Image {
            file: file.to_path_buf(),
            offset: None,
            message: format!("the picture cannot be a grid: {e}"),
        })
    })?;
    let thresholds = metadata.thresholds;
    let mut data = vec![UNKNOWN; geometry.cell_count()];
    let cells = geometry.cell_count();
    if image.pixels.len() != cells {
        return Err(Error::data_length("pixels", cells, image.pixels.len()));
    }
    if let Some(alpha) = image.alpha.as_ref().filter(|a| a.len() != cells) {
        return Err(Error::data_length("alpha", cells, alpha.len()));
    }
    for (picture_row, pixels) in image.pixels.chunks_exact(image.width).enumerate() {
        let grid_row = image.height - 1 - picture_row;
        let cells = &mut data[grid_row * image.width..(grid_row + 1) * image.width];
        for (column, (&pixel, cell)) in pixels.iter().zip(cells).enumerate() {
            let index = picture_row * image.width + column;
            let transparent = image.alpha.as_ref().is_some_and(|a| a[index] < 255);
            *cell = if transparent && metadata.mode != MapMode::Raw {
                UNKNOWN
            } else {
                decode_pixel(pixel, metadata.mode, metadata.negate, &thresholds).ok_or_else(|| {
                    Error::new(ErrorKind::Image {
                        file: file.to_path_buf(),
                        offset: None,
                        message: format!(
                            "raw pixel {pixel} at row {picture_row}, column {column} is neither 0..=100 nor 255"
                        ),
                    })
                })?
            };
        }
    }
    OccupancyGrid::from_data(geometry, data)
}

fn decode_pixel(pixel: u8, mode: MapMode, negate: bool, thresholds: &Thresholds) -> Option<i8> {
    if mode == MapMode::Raw {
        return match pixel {
            0..=100 => Some(pixel as i8),
            255 => Some(UNKNOWN),
            _ => None,
        };
    }
    let shade = f64::from(pixel) / 255.0;
    let occupancy = if negate { shade } else { 1.0 - shade };
    Some(match (thresholds.classify_probability(occupancy), mode) {
        (CellState::Occupied, _) => OCCUPIED,
        (CellState::Free, _) => FREE,
        (CellState::Unknown, MapMode::Scale) => {
            let span = thresholds.occupied() - thresholds.free();
            ((occupancy - thresholds.free()) / span * 100.0).round() as i8
        }
        (CellState::Unknown, _) => UNKNOWN,
    })
}

/// How to write a map.
#[derive(Clone, Debug, PartialEq)]
pub struct SaveOptions {
    /// The mode to write.
    pub mode: MapMode,
    /// The image format: PGM (map_saver's default) or PNG (needed for unknown cells in scale
    /// mode).
    pub format: ImageFormat,
    /// Whether to write white as occupied.
    pub negate: bool,
    /// The thresholds: in trinary mode they decide each cell and are written as map_saver writes
    /// them (0.65 / 0.196 whatever was asked, since those are what separate 0 / 205 / 254 on
    /// reading); in scale mode they are written as given.
    pub thresholds: Thresholds,
}

impl Default for SaveOptions {
    fn default() -> SaveOptions {
        SaveOptions {
            mode: MapMode::Trinary,
            format: ImageFormat::Pgm,
            negate: false,
            thresholds: Thresholds::default(),
        }
    }
}

/// The picture and metadata of a grid (the metadata names `image`).
///
/// In scale mode unknown cells become transparent pixels (grey 128, alpha 0, as map_saver writes
/// them); in the other modes the picture is opaque. Whether the picture fits a format is checked
/// when it is encoded ([`Picture::encode`]).
pub fn encode(grid: &OccupancyGrid, options: &SaveOptions, image: &Path) -> (Picture, MapMetadata) {
    let geometry = grid.geometry();
    let (width, height) = (geometry.width(), geometry.height());
    let written_thresholds = match options.mode {
        MapMode::Trinary => Thresholds::default(),
        _ => options.thresholds,
    };
    let transparent_unknown = options.mode == MapMode::Scale && grid.data().contains(&UNKNOWN);
    let mut pixels = vec![0; width * height];
    let mut alpha = transparent_unknown.then(|| vec![255; width * height]);
    for (grid_row, cells) in grid.data().chunks_exact(width).enumerate() {
        let picture_row = height - 1 - grid_row;
        let span = picture_row * width..(picture_row + 1) * width;
        for (x, (pixel, &value)) in pixels[span.clone()].iter_mut().zip(cells).enumerate() {
            *pixel = encode_value(value, options);
            if let (Some(alpha), UNKNOWN) = (alpha.as_mut(), value) {
                alpha[span.start + x] = 0;
            }
        }
    }
    let metadata = MapMetadata {
        image: image.to_path_buf(),
        mode: options.mode,
        resolution: geometry.resolution(),
        origin: geometry.origin(),
        negate: options.negate,
        thresholds: written_thresholds,
    };
    let picture = Picture {
        width,
        height,
        pixels,
        alpha,
    };
    (picture, metadata)
}

fn encode_value(value: i8, options: &SaveOptions) -> u8 {
    let shade = match options.mode {
        MapMode::Raw => return if value == UNKNOWN { 255 } else { value as u8 },
        MapMode::Trinary => match options.thresholds.classify(value) {
            CellState::Free => 254,
            CellState::Occupied => 0,
            CellState::Unknown => 205,
        },
        MapMode::Scale if value == UNKNOWN => 128,
        MapMode::Scale => {
            let span = options.thresholds.occupied() - options.thresholds.free();
            let occupancy = options.thresholds.free() + f64::from(value) / 100.0 * span;
            (255.0 * (1.0 - occupancy)).round() as u8
        }
    };
    if options.negate {
        255 - shade
    } else {
        shade
    }
}

/// Write a grid as a map: `<yaml_path>` and an image beside it named after it, with the
/// extension of the format (`.pgm` or `.png`).
///
/// Both files are encoded in memory first, then each is written to a temporary file in its
/// directory and renamed over its target: an error leaves any previous map as it was (the
/// image is renamed first, so a failure between the two renames leaves the new image with the
/// old YAML, whose image name is the same).
///
/// # Errors
/// [`ErrorKind::Unrepresentable`] (see [`Picture::encode`]), [`ErrorKind::Io`] naming the file.
pub fn save_map(
    grid: &OccupancyGrid,
    yaml_path: impl AsRef<Path>,
    options: &SaveOptions,
) -> Result<(), Error> {
    let yaml_path = yaml_path.as_ref();
    let image_path = yaml_path.with_extension(options.format.extension());
    let image_name = image_path
        .file_name()
        .map(PathBuf::from)
        .ok_or_else(|| Error::out_of_range("yaml_path", yaml_path.display(), "a file path"))?;
    let (image, metadata) = encode(grid, options, &image_name);
    let image_bytes = image.encode(options.format)?;
    let yaml_text = metadata.to_yaml();
    let image_temp = write_temporary(&image_path, &image_bytes)?;
    let yaml_temp = match write_temporary(yaml_path, yaml_text.as_bytes()) {
        Ok(temp) => temp,
        Err(e) => {
            let _ = fs::remove_file(&image_temp);
            return Err(e);
        }
    };
    for (temp, target) in [
        (&image_temp, &image_path),
        (&yaml_temp, &yaml_path.to_path_buf()),
    ] {
        if let Err(e) = fs::rename(temp, target) {
            let _ = fs::remove_file(&image_temp);
            let _ = fs::remove_file(&yaml_temp);
            return Err(Error::io(target, e));
        }
    }
    Ok(())
}

/// Write bytes to a file atomically: a temporary file beside it, then a rename.
///
/// # Errors
/// [`ErrorKind::Io`] naming the target.
pub fn write_atomically(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), Error> {
    let path = path.as_ref();
    let temp = write_temporary(path, bytes)?;
    fs::rename(&temp, path).map_err(|e| {
        let _ = fs::remove_file(&temp);
        Error::io(path, e)
    })
}

static TEMPORARY_SERIAL: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

fn write_temporary(target: &Path, bytes: &[u8]) -> Result<PathBuf, Error> {
    let name = target
        .file_name()
        .ok_or_else(|| Error::out_of_range("path", target.display(), "a file path"))?;
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(name);
    // The process id and a counter keep concurrent writers of one target apart.
    let serial = TEMPORARY_SERIAL.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    temp_name.push(format!(".tmp{}-{serial}", std::process::id()));
    let temp = target.with_file_name(temp_name);
    let result = fs::File::create(&temp).and_then(|mut file| {
        file.write_all(bytes)?;
        file.sync_all()
    });
    match result {
        Ok(()) => Ok(temp),
        Err(e) => {
            let _ = fs::remove_file(&temp);
            Err(Error::io(target, e))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose2;

    fn metadata(mode: MapMode, thresholds: Thresholds) -> MapMetadata {
        MapMetadata {
            image: "m.pgm".into(),
            mode,
            resolution: 0.05,
            origin: Pose2::default(),
            negate: false,
            thresholds,
        }
    }

    #[test]
    fn grey_205_is_unknown_and_would_be_free_at_0_25() {
        let image = Picture::opaque(3, 1, vec![0, 205, 254]);
        let file = Path::new("m.pgm");
        let grid = decode(
            &image,
            &metadata(MapMode::Trinary, Thresholds::default()),
            file,
        )
        .unwrap();
        assert_eq!(grid.data(), &[100, -1, 0]);
        let loose = Thresholds::new(0.65, 0.25).unwrap();
        let grid = decode(&image, &metadata(MapMode::Trinary, loose), file).unwrap();
        assert_eq!(
            grid.data(),
            &[100, 0, 0],
            "the defect of the report: unknown read as free"
        );
    }

    #[test]
    fn picture_rows_are_flipped() {
        let image = Picture::opaque(2, 2, vec![0, 254, 254, 254]);
        let grid = decode(
            &image,
            &metadata(MapMode::Trinary, Thresholds::default()),
            Path::new("m.pgm"),
        )
        .unwrap();
        // The top-left pixel is the cell at column 0 of the last row.
        assert_eq!(grid.data(), &[0, 0, 100, 0]);
    }

    #[test]
    fn raw_pixels_out_of_range_are_refused() {
        let image = Picture::opaque(2, 1, vec![100, 180]);
        let e = decode(
            &image,
            &metadata(MapMode::Raw, Thresholds::default()),
            Path::new("m.pgm"),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("raw pixel 180 at row 0, column 1"),
            "{e}"
        );
    }
}
