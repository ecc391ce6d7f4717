//! Regions as cell masks (boxes, polygons, corridors) and the reading of a region in a grid.

use std::fmt;
use std::ops::Range;

use fixedbitset::FixedBitSet;

use crate::error::Error;
use crate::geometry::{Cell, GridGeometry};
use crate::inflate::within_radius;
use crate::occupancy::{OccupancyGrid, Thresholds};

/// A set of cells of one grid geometry.
#[derive(Clone, PartialEq)]
pub struct Region {
    geometry: GridGeometry,
    mask: FixedBitSet,
}

impl Region {
    /// The region with no cell.
    pub fn empty(geometry: GridGeometry) -> Region {
        Region {
            geometry,
            mask: FixedBitSet::with_capacity(geometry.cell_count()),
        }
    }

    /// The region of every cell.
    pub fn full(geometry: GridGeometry) -> Region {
        let mut region = Region::empty(geometry);
        region.mask.insert_range(..);
        region
    }

    /// A region from a mask of one bit per cell, row-major.
    ///
    /// # Errors
    /// [`crate::ErrorKind::DataLength`] if the mask does not have one bit per cell.
    pub fn from_mask(geometry: GridGeometry, mask: FixedBitSet) -> Result<Region, Error> {
        if mask.len() != geometry.cell_count() {
            return Err(Error::data_length(
                "mask",
                geometry.cell_count(),
                mask.len(),
            ));
        }
        Ok(Region { geometry, mask })
    }

    /// A region from a list of cells.
    ///
    /// # Errors
    /// [`crate::ErrorKind::OutOfRange`] naming the first cell outside the grid.
    pub fn from_cells(
        geometry: GridGeometry,
        cells: impl IntoIterator<Item = Cell>,
    ) -> Result<Region, Error> {
        let mut region = Region::empty(geometry);
        for cell in cells {
            let index = geometry.index(cell).ok_or_else(|| {
                Error::out_of_range(
                    "cell",
                    format!("({}, {})", cell.x, cell.y),
                    "inside the grid",
                )
            })?;
            region.mask.insert(index);
        }
        Ok(region)
    }

    /// The cells with column in `columns` and row in `rows` (clipped to the grid).
    pub fn from_cell_box(
        geometry: GridGeometry,
        columns: Range<usize>,
        rows: Range<usize>,
    ) -> Region {
        let mut region = Region::empty(geometry);
        let columns = columns.start.min(geometry.width())..columns.end.min(geometry.width());
        for y in rows.start.min(geometry.height())..rows.end.min(geometry.height()) {
            if columns.start < columns.end {
                region.mask.insert_range(
                    y * geometry.width() + columns.start..y * geometry.width() + columns.end,
                );
            }
        }
        region
    }

    /// The cells whose centre lies in the world box `[min.0, max.0] × [min.1, max.1]`.
    ///
    /// # Errors
    /// [`crate::ErrorKind::OutOfRange`] for a non-finite corner or `min > max`.
    pub fn from_box(
        geometry: GridGeometry,
        min: (f64, f64),
        max: (f64, f64),
    ) -> Result<Region, Error> {
        for (field, value) in [
            ("min.x", min.0),
            ("min.y", min.1),
            ("max.x", max.0),
            ("max.y", max.1),
        ] {
            if !value.is_finite() {
                return Err(Error::out_of_range(field, value, "finite"));
            }
        }
        if min.0 > max.0 || min.1 > max.1 {
            return Err(Error::out_of_range(
                "max",
                format!("({}, {})", max.0, max.1),
                "at least min on both axes",
            ));
        }
        Ok(Region::select(geometry, |x, y| {
            x >= min.0 && x <= max.0 && y >= min.1 && y <= max.1
        }))
    }

    /// The cells whose centre lies inside a world polygon (even–odd rule; a centre exactly on an
    /// edge falls on one side or the other by rounding).
    ///
    /// # Errors
    /// [`crate::ErrorKind::OutOfRange`] for fewer than three vertices or a non-finite one.
    pub fn from_polygon(geometry: GridGeometry, vertices: &[(f64, f64)]) -> Result<Region, Error> {
        if vertices.len() < 3 {
            return Err(Error::out_of_range(
                "polygon",
                format!("{} vertices", vertices.len()),
                "at least 3 vertices",
            ));
        }
        if let Some(i) = vertices
            .iter()
            .position(|v| !(v.0.is_finite() && v.1.is_finite()))
        {
            return Err(Error::out_of_range(
                format!("polygon[{i}]"),
                format!("{:?}", vertices[i]),
                "finite",
            ));
        }
        Ok(Region::select(geometry, |x, y| {
            inside_polygon(vertices, x, y)
        }))
    }

    /// The cells whose world centre satisfies a predicate.
    fn select(geometry: GridGeometry, inside: impl Fn(f64, f64) -> bool) -> Region {
        let mut region = Region::empty(geometry);
        for index in 0..geometry.cell_count() {
            let cell = Cell::new(index % geometry.width(), index / geometry.width());
            let (x, y) = geometry.cell_center(cell);
            if inside(x, y) {
                region.mask.insert(index);
            }
        }
        region
    }

    /// The geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// One bit per cell, row-major.
    pub fn mask(&self) -> &FixedBitSet {
        &self.mask
    }

    /// The number of cells.
    pub fn len(&self) -> usize {
        self.mask.count_ones(..)
    }

    /// Whether the region has no cell.
    pub fn is_empty(&self) -> bool {
        self.mask.is_clear()
    }

    /// Whether a cell belongs to the region.
    pub fn contains(&self, cell: Cell) -> bool {
        self.geometry
            .index(cell)
            .is_some_and(|i| self.mask.contains(i))
    }

    /// The row-major indices of the cells, ascending.
    pub fn indices(&self) -> impl Iterator<Item = usize> + '_ {
        self.mask.ones()
    }

    /// The cells, row by row from the origin.
    pub fn cells(&self) -> impl Iterator<Item = Cell> + '_ {
        let width = self.geometry.width();
        self.mask
            .ones()
            .map(move |i| Cell::new(i % width, i / width))
    }

    /// The cells of both regions.
    ///
    /// # Errors
    /// [`crate::ErrorKind::GeometryMismatch`] if the regions lie on different grids.
    pub fn union(&self, other: &Region) -> Result<Region, Error> {
        self.combine(other, |a, b| a.union_with(b))
    }

    /// The cells common to both regions.
    ///
    /// # Errors
    /// As [`Region::union`].
    pub fn intersection(&self, other: &Region) -> Result<Region, Error> {
        self.combine(other, |a, b| a.intersect_with(b))
    }

    /// The cells of `self` not in `other`.
    ///
    /// # Errors
    /// As [`Region::union`].
    pub fn difference(&self, other: &Region) -> Result<Region, Error> {
        self.combine(other, |a, b| a.difference_with(b))
    }

    fn combine(
        &self,
        other: &Region,
        operation: impl Fn(&mut FixedBitSet, &FixedBitSet),
    ) -> Result<Region, Error> {
        self.geometry.check_same(&other.geometry)?;
        let mut mask = self.mask.clone();
        operation(&mut mask, &other.mask);
        Ok(Region {
            geometry: self.geometry,
            mask,
        })
    }

    /// The cells whose centre lies within `radius` metres of a cell of the region (exact
    /// Euclidean distance between centres, see [`crate::inflate::DistanceField`]).
    ///
    /// # Errors
    /// [`crate::ErrorKind::OutOfRange`] for a negative or non-finite radius.
    pub fn dilate(&self, radius: f64) -> Result<Region, Error> {
        within_radius(self.geometry, radius, |i| self.mask.contains(i))
    }

    /// A bay's corridor: this region (the bay's interior) less every cell within `inflation`
    /// metres of a wall cell, the band navigation's inflation keeps routes out of.
    ///
    /// # Errors
    /// [`crate::ErrorKind::GeometryMismatch`] if `walls` lies on another grid, or as
    /// [`Region::dilate`].
    pub fn corridor(&self, walls: &Region, inflation: f64) -> Result<Region, Error> {
        self.geometry.check_same(&walls.geometry)?;
        self.difference(&walls.dilate(inflation)?)
    }

    /// How this region reads in a grid (Definition 3 of the report): *blocked* if some cell is
    /// occupied, *clear* if every cell is observed free, *undecided* otherwise. A cell is
    /// *observed* when it reads free or occupied under the thresholds (a value between them is
    /// what map_saver writes as unknown). An empty region is clear, vacuously.
    ///
    /// # Errors
    /// [`crate::ErrorKind::GeometryMismatch`] if the grid lies on another geometry.
    ///
    /// # Complexity
    /// O(cells of the region), plus a scan of the mask's words.
    ///
    /// # Example
    /// ```
    /// use del_grid::{GridGeometry, OccupancyGrid, Pose2, Region, Thresholds, Verdict};
    /// let geometry = GridGeometry::new(Pose2::default(), 0.1, 10, 10)?;
    /// let mut grid = OccupancyGrid::free(geometry);
    /// let region = Region::from_cell_box(geometry, 2..5, 2..5);
    /// assert_eq!(region.read(&grid, &Thresholds::default())?.verdict, Verdict::Clear);
    /// grid.set(del_grid::Cell::new(3, 3), 100)?;
    /// let reading = region.read(&grid, &Thresholds::default())?;
    /// assert_eq!(reading.to_string(), "blocked: 9 of 9 cells observed, 1 occupied");
    /// # Ok::<(), del_grid::Error>(())
    /// ```
    pub fn read(
        &self,
        grid: &OccupancyGrid,
        thresholds: &Thresholds,
    ) -> Result<RegionReading, Error> {
        self.geometry.check_same(grid.geometry())?;
        let (free, occupied) = (thresholds.free_value(), thresholds.occupied_value());
        let data = grid.data();
        let mut reading = RegionReading::default();
        for i in self.mask.ones() {
            let value = data[i];
            reading.cells += 1;
            let is_free = (0..=free).contains(&value);
            let is_occupied = value >= occupied;
            reading.observed += usize::from(is_free || is_occupied);
            reading.occupied += usize::from(is_occupied);
        }
        reading.verdict = if reading.occupied > 0 {
            Verdict::Blocked
        } else if reading.observed == reading.cells {
            Verdict::Clear
        } else {
            Verdict::Undecided
        };
        Ok(reading)
    }
}

impl fmt::Debug for Region {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let preview: Vec<Cell> = self.cells().take(8).collect();
        f.debug_struct("Region")
            .field("geometry", &format_args!("{}", self.geometry))
            .field("cells", &self.len())
            .field("first", &preview)
            .finish()
    }
}

fn inside_polygon(vertices: &[(f64, f64)], x: f64, y: f64) -> bool {
    let mut inside = false;
    let mut previous = vertices[vertices.len() - 1];
    for &current in vertices {
        let (a, b) = (previous, current);
        if (a.1 > y) != (b.1 > y) {
            let crossing = a.0 + (y - a.1) * (b.0 - a.0) / (b.1 - a.1);
            if x < crossing {
                inside = !inside;
            }
        }
        previous = current;
    }
    inside
}

/// The verdict of a region in a grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Verdict {
    /// Some cell is occupied.
    Blocked,
    /// Every cell is observed free.
    Clear,
    /// Neither: no cell occupied, some cell not observed.
    #[default]
    Undecided,
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Verdict::Blocked => "blocked",
            Verdict::Clear => "clear",
            Verdict::Undecided => "undecided",
        })
    }
}

/// The reading of a region: the verdict and the counts it rests on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct RegionReading {
    /// Blocked, clear or undecided.
    pub verdict: Verdict,
    /// Cells in the region.
    pub cells: usize,
    /// Cells that read free or occupied.
    pub observed: usize,
    /// Cells that read occupied.
    pub occupied: usize,
}

impl RegionReading {
    /// The counts in words, naming the region: `describe("corridor")` gives
    /// "168 of 578 corridor cells observed, 37 occupied".
    pub fn describe(&self, noun: &str) -> String {
        format!(
            "{} of {} {noun} cells observed, {} occupied",
            self.observed, self.cells, self.occupied
        )
    }
}

impl fmt::Display for RegionReading {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {} of {} cells observed, {} occupied",
            self.verdict, self.observed, self.cells, self.occupied
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose2;

    #[test]
    fn polygon_and_box_agree_on_a_rectangle() {
        let g = GridGeometry::new(Pose2::new(-1.0, -1.0, 0.0), 0.1, 20, 20).unwrap();
        // Edges between cell centres, so that neither rule meets a centre on an edge.
        let boxed = Region::from_box(g, (-0.5, -0.3), (0.5, 0.3)).unwrap();
        let polygon =
            Region::from_polygon(g, &[(-0.5, -0.3), (0.5, -0.3), (0.5, 0.3), (-0.5, 0.3)]).unwrap();
        assert_eq!(boxed, polygon);
        assert_eq!(boxed.len(), 60);
        assert_eq!(boxed, Region::from_cell_box(g, 5..15, 7..13));
    }

    #[test]
    fn corridor_is_the_interior_less_the_wall_inflation() {
        // A bay 2.6 m wide between racks, at 0.05 m: the interior is 52 cells wide, and 0.35 m
        // (7 cells) from each wall leaves 52 - 14 = 38.
        let g = GridGeometry::new(Pose2::new(-2.0, 0.0, 0.0), 0.05, 80, 20).unwrap();
        let interior = Region::from_box(g, (-1.3, 0.0), (1.3, 1.0)).unwrap();
        let west = Region::from_box(g, (-2.0, 0.0), (-1.3, 1.0)).unwrap();
        let east = Region::from_box(g, (1.3, 0.0), (2.0, 1.0)).unwrap();
        let corridor = interior
            .corridor(&west.union(&east).unwrap(), 0.35)
            .unwrap();
        assert_eq!(interior.len(), 52 * 20);
        assert_eq!(corridor.len(), 38 * 20);
    }

    #[test]
    fn undecided_counts_unobserved_and_intermediate_cells() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 4, 1).unwrap();
        let grid = OccupancyGrid::from_data(g, vec![0, -1, 40, 0]).unwrap();
        let reading = Region::full(g).read(&grid, &Thresholds::default()).unwrap();
        assert_eq!(
            reading.to_string(),
            "undecided: 2 of 4 cells observed, 0 occupied"
        );
        let other = GridGeometry::new(Pose2::default(), 2.0, 4, 1).unwrap();
        assert!(Region::full(other)
            .read(&grid, &Thresholds::default())
            .is_err());
    }
}
