//! Occupancy grids with ROS semantics (−1 unknown, 0..=100), and the thresholds that read them.

use crate::error::Error;
use crate::geometry::{Cell, GridGeometry};

/// The value of an unknown cell, as in `nav_msgs/OccupancyGrid`.
pub const UNKNOWN: i8 = -1;
/// The value of a certainly free cell.
pub const FREE: i8 = 0;
/// The value of a certainly occupied cell.
pub const OCCUPIED: i8 = 100;

/// How a cell reads under a pair of [`Thresholds`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CellState {
    /// Unknown (−1), or a value between the free and occupied thresholds.
    Unknown,
    /// At or below the free threshold.
    Free,
    /// At or above the occupied threshold.
    Occupied,
}

/// The probabilities at which a cell reads occupied or free.
///
/// The defaults are those map_saver writes next to a trinary image: `occupied_thresh: 0.65`,
/// `free_thresh: 0.196`. A cell value `v` in 0..=100 reads, as map_saver writes it, *free* if
/// `v <= rint(100 * free)`, *occupied* if `v >= rint(100 * occupied)`, unknown otherwise.
///
/// Why 0.196 and not 0.25: the trinary image stores unknown as grey 205, an occupancy of
/// (255 − 205) / 255 = 0.19608. Against 0.196 that is above the free threshold, so it reads back
/// as unknown; against a free threshold of 0.25 it would read as free, and every unobserved cell
/// would arrive as free space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    occupied: f64,
    free: f64,
}

impl Default for Thresholds {
    fn default() -> Thresholds {
        Thresholds {
            occupied: 0.65,
            free: 0.196,
        }
    }
}

impl Thresholds {
    /// Thresholds with the given probabilities.
    ///
    /// # Errors
    /// Both must lie in `[0, 1]` and `free < occupied` (as map_server requires); the error names
    /// `free_thresh` or `occupied_thresh`.
    pub fn new(occupied: f64, free: f64) -> Result<Thresholds, Error> {
        if !(0.0..=1.0).contains(&occupied) {
            return Err(Error::out_of_range("occupied_thresh", occupied, "0..=1"));
        }
        if !(0.0..=1.0).contains(&free) {
            return Err(Error::out_of_range("free_thresh", free, "0..=1"));
        }
        if free >= occupied {
            return Err(Error::out_of_range(
                "free_thresh",
                free,
                "below occupied_thresh",
            ));
        }
        Ok(Thresholds { occupied, free })
    }

    /// The occupied probability threshold.
    pub fn occupied(&self) -> f64 {
        self.occupied
    }

    /// The free probability threshold.
    pub fn free(&self) -> f64 {
        self.free
    }

    /// The largest cell value that reads free: `rint(100 * free)`.
    pub fn free_value(&self) -> i8 {
        (self.free * 100.0).round() as i8
    }

    /// The smallest cell value that reads occupied: `rint(100 * occupied)`.
    pub fn occupied_value(&self) -> i8 {
        (self.occupied * 100.0).round() as i8
    }

    /// How a cell value reads.
    pub fn classify(&self, value: i8) -> CellState {
        if value < 0 {
            CellState::Unknown
        } else if value <= self.free_value() {
            CellState::Free
        } else if value >= self.occupied_value() {
            CellState::Occupied
        } else {
            CellState::Unknown
        }
    }

    /// How an occupancy probability (as map_server computes it from a pixel) reads.
    pub fn classify_probability(&self, probability: f64) -> CellState {
        if probability >= self.occupied {
            CellState::Occupied
        } else if probability <= self.free {
            CellState::Free
        } else {
            CellState::Unknown
        }
    }
}

/// An occupancy grid: one value per cell, −1 unknown or 0..=100, on a [`GridGeometry`].
///
/// The data are row-major with row 0 at the origin (see [`GridGeometry`]), the layout of a ROS
/// `nav_msgs/OccupancyGrid`; [`OccupancyGrid::data`] exposes them as a plain `&[i8]`.
///
/// # Example
/// ```
/// use del_grid::{GridGeometry, OccupancyGrid, Pose2, Cell};
/// let geometry = GridGeometry::new(Pose2::new(0.0, 0.0, 0.0), 0.05, 4, 3)?;
/// let mut grid = OccupancyGrid::unknown(geometry);
/// grid.set(Cell::new(1, 0), 100)?;
/// assert_eq!(grid.data()[1], 100);
/// assert_eq!(grid.get(Cell::new(0, 2)), Some(-1));
/// # Ok::<(), del_grid::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyGrid {
    geometry: GridGeometry,
    data: Vec<i8>,
}

impl OccupancyGrid {
    /// A grid of unknown cells.
    pub fn unknown(geometry: GridGeometry) -> OccupancyGrid {
        OccupancyGrid::filled(geometry, UNKNOWN)
    }

    /// A grid with every cell at `value` (which the caller vouches for; see [`Self::from_data`]).
    fn filled(geometry: GridGeometry, value: i8) -> OccupancyGrid {
        OccupancyGrid {
            geometry,
            data: vec![value; geometry.cell_count()],
        }
    }

    /// A grid of free cells.
    pub fn free(geometry: GridGeometry) -> OccupancyGrid {
        OccupancyGrid::filled(geometry, FREE)
    }

    /// A grid from row-major data, row 0 at the origin.
    ///
    /// # Errors
    /// [`crate::ErrorKind::DataLength`] if there is not one value per cell,
    /// [`crate::ErrorKind::OutOfRange`] naming `data[index]` for a value outside −1..=100.
    pub fn from_data(geometry: GridGeometry, data: Vec<i8>) -> Result<OccupancyGrid, Error> {
        if data.len() != geometry.cell_count() {
            return Err(Error::data_length(
                "data",
                geometry.cell_count(),
                data.len(),
            ));
        }
        if let Some(index) = data.iter().position(|&v| !is_valid(v)) {
            return Err(Error::out_of_range(
                format!("data[{index}]"),
                data[index],
                "-1..=100",
            ));
        }
        Ok(OccupancyGrid { geometry, data })
    }

    /// A grid from data the crate has produced from valid grids (checked in debug builds only).
    pub(crate) fn from_valid_data(geometry: GridGeometry, data: Vec<i8>) -> OccupancyGrid {
        debug_assert_eq!(data.len(), geometry.cell_count());
        debug_assert!(data.iter().all(|&v| is_valid(v)));
        OccupancyGrid { geometry, data }
    }

    /// A grid from row-major data given as a slice (copied); see [`Self::from_data`].
    ///
    /// # Errors
    /// As [`Self::from_data`].
    pub fn from_slice(geometry: GridGeometry, data: &[i8]) -> Result<OccupancyGrid, Error> {
        OccupancyGrid::from_data(geometry, data.to_vec())
    }

    /// The geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The row-major values, row 0 at the origin.
    pub fn data(&self) -> &[i8] {
        &self.data
    }

    /// The values, consuming the grid.
    pub fn into_data(self) -> Vec<i8> {
        self.data
    }

    /// The value of a cell, or `None` outside the grid.
    pub fn get(&self, cell: Cell) -> Option<i8> {
        self.geometry.index(cell).map(|i| self.data[i])
    }

    /// Set the value of a cell.
    ///
    /// # Errors
    /// [`crate::ErrorKind::OutOfRange`] for a cell outside the grid or a value outside −1..=100.
    pub fn set(&mut self, cell: Cell, value: i8) -> Result<(), Error> {
        let index = self.geometry.index(cell).ok_or_else(|| {
            Error::out_of_range(
                "cell",
                format!("({}, {})", cell.x, cell.y),
                "inside the grid",
            )
        })?;
        self.set_index(index, value)
    }

    /// Set the value at a row-major index.
    ///
    /// # Errors
    /// As [`Self::set`].
    pub fn set_index(&mut self, index: usize, value: i8) -> Result<(), Error> {
        if !is_valid(value) {
            return Err(Error::out_of_range("value", value, "-1..=100"));
        }
        let slot = self
            .data
            .get_mut(index)
            .ok_or_else(|| Error::out_of_range("index", index, "below the number of cells"))?;
        *slot = value;
        Ok(())
    }

    /// How every cell reads, row-major.
    pub fn states<'a>(
        &'a self,
        thresholds: &'a Thresholds,
    ) -> impl Iterator<Item = CellState> + 'a {
        self.data.iter().map(|&v| thresholds.classify(v))
    }

    /// The number of cells that are not −1.
    pub fn known_count(&self) -> usize {
        self.data.iter().filter(|&&v| v >= 0).count()
    }

    /// The number of cells that read occupied.
    pub fn occupied_count(&self, thresholds: &Thresholds) -> usize {
        let occupied = thresholds.occupied_value();
        self.data.iter().filter(|&&v| v >= occupied).count()
    }
}

fn is_valid(value: i8) -> bool {
    (UNKNOWN..=OCCUPIED).contains(&value)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose2;

    #[test]
    fn default_thresholds_read_as_map_saver_writes() {
        let t = Thresholds::default();
        assert_eq!(t.classify(-1), CellState::Unknown);
        assert_eq!(t.classify(20), CellState::Free);
        assert_eq!(t.classify(21), CellState::Unknown);
        assert_eq!(t.classify(64), CellState::Unknown);
        assert_eq!(t.classify(65), CellState::Occupied);
        // The occupancy of grey 205 is just above 0.196.
        assert_eq!(t.classify_probability(50.0 / 255.0), CellState::Unknown);
        let loose = Thresholds::new(0.65, 0.25).unwrap();
        assert_eq!(loose.classify_probability(50.0 / 255.0), CellState::Free);
    }

    #[test]
    fn bad_values_are_refused_with_their_index() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 2, 2).unwrap();
        let e = OccupancyGrid::from_data(g, vec![0, 0, 101, 0]).unwrap_err();
        assert!(e.to_string().contains("data[2]"), "{e}");
        let e = OccupancyGrid::from_data(g, vec![0; 3]).unwrap_err();
        assert!(e.to_string().contains("4 cells"), "{e}");
        let mut grid = OccupancyGrid::unknown(g);
        assert!(grid.set(Cell::new(2, 0), 0).is_err());
        assert!(grid.set(Cell::new(1, 1), -2).is_err());
        assert_eq!(grid.data(), &[-1, -1, -1, -1]);
        assert!(Thresholds::new(0.2, 0.3).is_err());
    }
}
