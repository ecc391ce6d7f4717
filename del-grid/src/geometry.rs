//! Grid geometry: where a grid lies in the world, and the transforms between world and cell.

use std::fmt;

use crate::error::{Error, ErrorKind};

/// A pose in the plane: position in metres and heading (yaw) in radians.
///
/// For a grid this is the pose of the outer corner of cell (0, 0), as in a ROS `MapMetaData`
/// origin and the `origin: [x, y, yaw]` line of a map_server YAML file.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Pose2 {
    /// Position along the world x axis, metres.
    pub x: f64,
    /// Position along the world y axis, metres.
    pub y: f64,
    /// Heading, radians, counter-clockwise from the world x axis.
    pub yaw: f64,
}

impl Pose2 {
    /// The pose at (x, y) with heading `yaw`.
    pub const fn new(x: f64, y: f64, yaw: f64) -> Pose2 {
        Pose2 { x, y, yaw }
    }
}

/// A cell of a grid: column `x` (along the grid's x axis) and row `y`.
///
/// Row 0 is the row at the origin, as in ROS; rows grow along the grid's y axis (up, in a picture
/// of the map).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    /// Column, from 0 at the origin.
    pub x: usize,
    /// Row, from 0 at the origin.
    pub y: usize,
}

impl Cell {
    /// The cell at column `x`, row `y`.
    pub const fn new(x: usize, y: usize) -> Cell {
        Cell { x, y }
    }
}

/// Where a grid lies: its origin, resolution (metres per cell) and size in cells.
///
/// Cells are stored row-major from the origin: cell (x, y) has index `y * width + x`, so the
/// first row of the data is the row at the origin (the *bottom* of a picture of the map).
///
/// Two geometries are compared with [`GridGeometry::check_same`], which tolerates the rounding of
/// a resolution that went through a float32 (as in a ROS message): a geometry comparison at 1e-9
/// refuses every exchange. `==` is the same tolerant comparison ([`GridGeometry::is_same`]), so
/// that no caller compares geometries exactly by accident; like any comparison with a tolerance
/// it is not transitive at the edge of the tolerance.
#[derive(Clone, Copy, Debug)]
pub struct GridGeometry {
    origin: Pose2,
    resolution: f64,
    width: usize,
    height: usize,
    cos_yaw: f64,
    sin_yaw: f64,
}

/// Relative tolerance on resolutions: a few float32 ulps, so that a value rounded to f32 and back
/// compares equal to the original.
const RESOLUTION_RELATIVE_TOLERANCE: f64 = 4.0 * f32::EPSILON as f64;
/// Tolerance on the origin, as a fraction of a cell: far below anything that moves a cell centre
/// across a boundary.
const ORIGIN_CELL_TOLERANCE: f64 = 1e-3;
/// The longest side of a grid, in cells.
const MAX_SIDE: usize = 1 << 24;
/// Tolerance on the origin's yaw, radians.
const YAW_TOLERANCE: f64 = 1e-6;

impl GridGeometry {
    /// A geometry with the given origin, resolution (metres per cell) and size in cells.
    ///
    /// # Errors
    /// The resolution must be finite and positive, the origin finite, each side between 1 and
    /// 2^24 cells, and `width * height` at most 2^32 − 1 cells; otherwise the error names the
    /// field. (The side limit keeps every squared distance in cells exact in integer and
    /// floating-point arithmetic; at 5 cm it is 838 km.)
    pub fn new(
        origin: Pose2,
        resolution: f64,
        width: usize,
        height: usize,
    ) -> Result<GridGeometry, Error> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(Error::out_of_range(
                "resolution",
                resolution,
                "finite and > 0",
            ));
        }
        for (field, value) in [
            ("origin.x", origin.x),
            ("origin.y", origin.y),
            ("origin.yaw", origin.yaw),
        ] {
            if !value.is_finite() {
                return Err(Error::out_of_range(field, value, "finite"));
            }
        }
        if !(1..=MAX_SIDE).contains(&width) {
            return Err(Error::out_of_range("width", width, "1..=2^24"));
        }
        if !(1..=MAX_SIDE).contains(&height) {
            return Err(Error::out_of_range("height", height, "1..=2^24"));
        }
        if width
            .checked_mul(height)
            .is_none_or(|n| n > u32::MAX as usize)
        {
            return Err(Error::out_of_range(
                "width * height",
                format!("{width} * {height}"),
                "<= 2^32 - 1 cells",
            ));
        }
        Ok(GridGeometry {
            origin,
            resolution,
            width,
            height,
            cos_yaw: origin.yaw.cos(),
            sin_yaw: origin.yaw.sin(),
        })
    }

    /// The pose of the outer corner of cell (0, 0).
    pub fn origin(&self) -> Pose2 {
        self.origin
    }

    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// Cells per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The number of cells, `width * height`.
    pub fn cell_count(&self) -> usize {
        self.width * self.height
    }

    /// The row-major index of a cell, or `None` outside the grid.
    pub fn index(&self, cell: Cell) -> Option<usize> {
        (cell.x < self.width && cell.y < self.height).then(|| cell.y * self.width + cell.x)
    }

    /// The cell at a row-major index, or `None` past the last cell.
    pub fn cell(&self, index: usize) -> Option<Cell> {
        (index < self.cell_count()).then(|| Cell::new(index % self.width, index / self.width))
    }

    /// A world point in continuous grid coordinates: cell units from the origin along the grid's
    /// axes, so that cell (x, y) covers `[x, x + 1) × [y, y + 1)`.
    pub fn world_to_grid(&self, x: f64, y: f64) -> (f64, f64) {
        let dx = x - self.origin.x;
        let dy = y - self.origin.y;
        let gx = self.cos_yaw * dx + self.sin_yaw * dy;
        let gy = -self.sin_yaw * dx + self.cos_yaw * dy;
        (gx / self.resolution, gy / self.resolution)
    }

    /// Continuous grid coordinates back to a world point.
    pub fn grid_to_world(&self, gx: f64, gy: f64) -> (f64, f64) {
        let lx = gx * self.resolution;
        let ly = gy * self.resolution;
        (
            self.origin.x + self.cos_yaw * lx - self.sin_yaw * ly,
            self.origin.y + self.sin_yaw * lx + self.cos_yaw * ly,
        )
    }

    /// The cell containing a world point, or `None` outside the grid (or for a non-finite point).
    pub fn world_to_cell(&self, x: f64, y: f64) -> Option<Cell> {
        let (gx, gy) = self.world_to_grid(x, y);
        let (cx, cy) = (gx.floor(), gy.floor());
        let inside = cx >= 0.0 && cy >= 0.0 && cx < self.width as f64 && cy < self.height as f64;
        inside.then(|| Cell::new(cx as usize, cy as usize))
    }

    /// The world point at the centre of a cell.
    pub fn cell_center(&self, cell: Cell) -> (f64, f64) {
        self.grid_to_world(cell.x as f64 + 0.5, cell.y as f64 + 0.5)
    }

    /// Whether two geometries describe the same grid, allowing for float32 rounding.
    ///
    /// Sizes must be equal; resolutions may differ by a few float32 ulps (relative), the origin
    /// by a thousandth of a cell (plus the float32 rounding of its coordinates), the yaw by 1e-6
    /// rad.
    ///
    /// # Errors
    /// [`ErrorKind::GeometryMismatch`] naming both geometries and the first field that differs.
    pub fn check_same(&self, other: &GridGeometry) -> Result<(), Error> {
        match self.first_difference(other) {
            None => Ok(()),
            Some(field) => Err(Error::new(ErrorKind::GeometryMismatch {
                expected: *self,
                found: *other,
                field,
            })),
        }
    }

    /// Whether [`GridGeometry::check_same`] accepts `other`.
    pub fn is_same(&self, other: &GridGeometry) -> bool {
        self.first_difference(other).is_none()
    }

    fn first_difference(&self, other: &GridGeometry) -> Option<&'static str> {
        if self.width != other.width {
            return Some("width");
        }
        if self.height != other.height {
            return Some("height");
        }
        let scale = self.resolution.abs().max(other.resolution.abs());
        if (self.resolution - other.resolution).abs() > RESOLUTION_RELATIVE_TOLERANCE * scale {
            return Some("resolution");
        }
        let coordinate_tolerance = |a: f64, b: f64| {
            ORIGIN_CELL_TOLERANCE * self.resolution
                + RESOLUTION_RELATIVE_TOLERANCE * a.abs().max(b.abs())
        };
        if (self.origin.x - other.origin.x).abs()
            > coordinate_tolerance(self.origin.x, other.origin.x)
        {
            return Some("origin.x");
        }
        if (self.origin.y - other.origin.y).abs()
            > coordinate_tolerance(self.origin.y, other.origin.y)
        {
            return Some("origin.y");
        }
        let yaw_difference = (self.origin.yaw - other.origin.yaw).sin_cos();
        if yaw_difference.0.abs() > YAW_TOLERANCE || yaw_difference.1 < 0.0 {
            return Some("origin.yaw");
        }
        None
    }
}

impl PartialEq for GridGeometry {
    fn eq(&self, other: &GridGeometry) -> bool {
        self.is_same(other)
    }
}

impl fmt::Display for GridGeometry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}x{} cells at {} m, origin ({}, {}, {})",
            self.width, self.height, self.resolution, self.origin.x, self.origin.y, self.origin.yaw
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn floor(resolution: f64) -> GridGeometry {
        GridGeometry::new(Pose2::new(-15.5, -25.5, 0.0), resolution, 310, 510).unwrap()
    }

    #[test]
    fn cell_centre_maps_back_to_its_cell() {
        let g = GridGeometry::new(Pose2::new(1.0, -2.0, 0.7), 0.05, 40, 30).unwrap();
        for index in [0, 17, 40 * 30 - 1] {
            let cell = g.cell(index).unwrap();
            let (x, y) = g.cell_center(cell);
            assert_eq!(g.world_to_cell(x, y), Some(cell));
        }
        assert_eq!(g.world_to_cell(0.0, -3.0), None);
    }

    #[test]
    fn float32_resolution_is_the_same_geometry() {
        let sent = floor(0.05);
        let received = floor(0.05_f32 as f64);
        assert_ne!(sent.resolution(), received.resolution());
        assert!(sent.check_same(&received).is_ok());
        assert_eq!(sent, received, "== is the tolerant comparison");
        assert!(floor(0.1).check_same(&sent).is_err());
    }

    #[test]
    fn invalid_fields_are_named() {
        let e = GridGeometry::new(Pose2::default(), 0.0, 3, 3).unwrap_err();
        assert!(e.to_string().contains("resolution"), "{e}");
        let e = GridGeometry::new(Pose2::new(f64::NAN, 0.0, 0.0), 1.0, 3, 3).unwrap_err();
        assert!(e.to_string().contains("origin.x"), "{e}");
        let e = GridGeometry::new(Pose2::default(), 1.0, 0, 3).unwrap_err();
        assert!(e.to_string().contains("width"), "{e}");
    }
}
