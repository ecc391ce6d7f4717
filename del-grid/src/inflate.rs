//! Inflation by an exact Euclidean distance transform (Felzenszwalb–Huttenlocher), and nav2 costs.
//!
//! Felzenszwalb and Huttenlocher, "Distance Transforms of Sampled Functions" (2012): the squared
//! Euclidean distance transform is separable. Along each column the distance to the nearest
//! obstacle is a running count (two sweeps); along each row the squared distance is the lower
//! envelope of the parabolas `(x − q)² + g(q)²`, built left to right in one pass. Both passes
//! are linear, so the transform costs a small constant number of passes over the grid, and the
//! result is *exact*: the squared distance, in cells, from each cell centre to the nearest
//! obstacle cell centre. [`inflate`] runs the transform bounded at the radius, which keeps its
//! exactness within the radius and skips the work beyond it.

use fixedbitset::FixedBitSet;

use crate::distance::{column_steps, LowerEnvelope, SquareRoots, StepCount};
use crate::error::Error;
use crate::geometry::GridGeometry;
use crate::occupancy::{OccupancyGrid, Thresholds, UNKNOWN};
use crate::region::Region;

/// Squared Euclidean distances, in cells, from each cell centre to the nearest obstacle centre.
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceField {
    geometry: GridGeometry,
    squared_cells: Vec<f64>,
}

impl DistanceField {
    /// The distance field of the obstacles of a mask (a region's cells).
    ///
    /// # Complexity
    /// O(width × height) time, O(width × height) memory.
    ///
    /// # Example
    /// ```
    /// use del_grid::{GridGeometry, Pose2, Region, Cell};
    /// use del_grid::inflate::DistanceField;
    /// let geometry = GridGeometry::new(Pose2::default(), 0.5, 5, 5)?;
    /// let obstacle = Region::from_cells(geometry, [Cell::new(0, 0)])?;
    /// let field = DistanceField::of_region(&obstacle);
    /// assert_eq!(field.squared_cells()[geometry.index(Cell::new(3, 4)).unwrap()], 25.0);
    /// assert_eq!(field.distance(geometry.index(Cell::new(3, 4)).unwrap()), Some(2.5));
    /// # Ok::<(), del_grid::Error>(())
    /// ```
    pub fn of_region(obstacles: &Region) -> DistanceField {
        DistanceField::of_mask(*obstacles.geometry(), |i| obstacles.mask().contains(i))
    }

    /// The distance field of the occupied cells of a grid.
    ///
    /// # Complexity
    /// O(width × height).
    pub fn of_occupied(grid: &OccupancyGrid, thresholds: &Thresholds) -> DistanceField {
        let occupied = thresholds.occupied_value();
        let data = grid.data();
        DistanceField::of_mask(*grid.geometry(), |i| data[i] >= occupied)
    }

    fn of_mask(geometry: GridGeometry, is_obstacle: impl Fn(usize) -> bool) -> DistanceField {
        let width = geometry.width();
        let steps = column_steps(width, geometry.height(), u32::MAX - 1, is_obstacle);
        let mut squared_cells = vec![f64::INFINITY; geometry.cell_count()];
        let mut envelope = LowerEnvelope::default();
        for (row, out) in steps
            .chunks_exact(width)
            .zip(squared_cells.chunks_exact_mut(width))
        {
            if envelope.build(row) {
                envelope.evaluate(width, |x, d| out[x] = d as f64);
            }
        }
        DistanceField {
            geometry,
            squared_cells,
        }
    }

    /// The geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// Squared distances in cells, row-major; +∞ where there is no obstacle at all.
    pub fn squared_cells(&self) -> &[f64] {
        &self.squared_cells
    }

    /// The distance in metres from the centre of the cell at `index` to the nearest obstacle
    /// (+∞ with no obstacle), or `None` past the last cell.
    pub fn distance(&self, index: usize) -> Option<f64> {
        self.squared_cells
            .get(index)
            .map(|d| d.sqrt() * self.geometry.resolution())
    }

    /// The cells whose centre lies within `radius` metres of an obstacle centre (obstacles
    /// included).
    ///
    /// # Errors
    /// [`crate::ErrorKind::OutOfRange`] for a radius that is negative or not finite.
    pub fn within(&self, radius: f64) -> Result<Region, Error> {
        let limit = squared_radius_cells(radius, self.geometry.resolution())?;
        let mut mask = FixedBitSet::with_capacity(self.squared_cells.len());
        for (i, &d) in self.squared_cells.iter().enumerate() {
            if d <= limit {
                mask.insert(i);
            }
        }
        Region::from_mask(self.geometry, mask)
    }
}

/// `(radius / resolution)²` with a relative slack of 1e-6, so that a radius that is a whole
/// number of cells up to rounding (0.35 m at 0.05 m, or at a float32 0.05) includes that ring.
/// Squared distances are integers, so the slack never admits a cell a hair further out.
pub(crate) fn squared_radius_cells(radius: f64, resolution: f64) -> Result<f64, Error> {
    if !(radius.is_finite() && radius >= 0.0) {
        return Err(Error::out_of_range("radius", radius, "finite and >= 0"));
    }
    let cells = radius / resolution;
    Ok(cells * cells * (1.0 + 1e-6))
}

/// The cells within `radius` metres of an obstacle, by the transform bounded at that radius:
/// only parabolas whose apex lies within the radius are built, and on the span where a parabola
/// is lowest the cells within the radius form one run, which is set in the mask a word at a time.
pub(crate) fn within_radius(
    geometry: GridGeometry,
    radius: f64,
    is_obstacle: impl Fn(usize) -> bool,
) -> Result<Region, Error> {
    let limit = squared_radius_cells(radius, geometry.resolution())?;
    // Squared distances are integers: the largest admitted is floor(limit).
    let limit = limit.floor().min(u64::MAX as f64) as u64;
    let bound = ((limit as f64).sqrt().floor() as u64).min(u64::from(u32::MAX - 1)) as u32;
    let mask = match u8::try_from(bound) {
        Ok(small) if small < u8::MAX => mask_within(geometry, small, limit, is_obstacle),
        _ => mask_within(geometry, bound, limit, is_obstacle),
    };
    Region::from_mask(geometry, mask)
}

/// The mask of [`within_radius`], counting column steps in `S`.
fn mask_within<S: StepCount>(
    geometry: GridGeometry,
    bound: S,
    limit: u64,
    is_obstacle: impl Fn(usize) -> bool,
) -> FixedBitSet {
    let width = geometry.width();
    let steps = column_steps(width, geometry.height(), bound, is_obstacle);
    let mut mask = FixedBitSet::with_capacity(geometry.cell_count());
    let mut envelope = LowerEnvelope::default();
    let roots = SquareRoots::new(limit);
    for (y, row) in steps.chunks_exact(width).enumerate() {
        if envelope.build(row) {
            let start = y * width;
            envelope.runs_within(width, &roots, |run| {
                mask.insert_range(start + run.start..start + run.end);
            });
        }
    }
    mask
}

/// The occupied cells of a grid grown by `radius` metres: every cell whose centre lies within
/// `radius` of an occupied cell's centre. Unknown cells are not obstacles.
///
/// # Errors
/// As [`DistanceField::within`].
///
/// # Complexity
/// O(width × height): two sweeps over the columns and one over the rows.
///
/// # Example
/// ```
/// use del_grid::{Cell, GridGeometry, OccupancyGrid, Pose2, Thresholds};
/// use del_grid::inflate::inflate;
/// let geometry = GridGeometry::new(Pose2::default(), 0.05, 20, 20)?;
/// let mut grid = OccupancyGrid::free(geometry);
/// grid.set(Cell::new(10, 10), 100)?;
/// // 0.35 m is seven cells: the disc of cells whose centres lie within seven cells.
/// let inflated = inflate(&grid, &Thresholds::default(), 0.35)?;
/// assert_eq!(inflated.len(), 149);
/// assert!(inflated.contains(Cell::new(17, 10)) && !inflated.contains(Cell::new(16, 16)));
/// # Ok::<(), del_grid::Error>(())
/// ```
pub fn inflate(
    grid: &OccupancyGrid,
    thresholds: &Thresholds,
    radius: f64,
) -> Result<Region, Error> {
    let occupied = thresholds.occupied_value();
    let data = grid.data();
    within_radius(*grid.geometry(), radius, |i| data[i] >= occupied)
}

/// nav2's cost of a lethal obstacle.
pub const LETHAL: u8 = 254;
/// nav2's cost within the robot's inscribed radius of an obstacle.
pub const INSCRIBED: u8 = 253;
/// nav2's cost of a cell with no information.
pub const NO_INFORMATION: u8 = 255;
/// nav2's cost of free space.
pub const FREE_SPACE: u8 = 0;

/// The parameters of nav2's inflation layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostConfig {
    /// Within this distance (metres) of an obstacle a cell costs [`INSCRIBED`].
    pub inscribed_radius: f64,
    /// Up to this distance costs decay from 252; beyond it a known cell is free. Set it equal to
    /// `inscribed_radius` for the plain 0 / 253 / 254 / 255 costs.
    pub inflation_radius: f64,
    /// The rate of the exponential decay, per metre.
    pub cost_scaling_factor: f64,
}

impl CostConfig {
    /// Costs without a decay band: 0, 253, 254 and 255 only.
    pub fn inscribed(radius: f64) -> CostConfig {
        CostConfig {
            inscribed_radius: radius,
            inflation_radius: radius,
            cost_scaling_factor: 0.0,
        }
    }
}

/// nav2-style costs, row-major: [`LETHAL`] on occupied cells, [`INSCRIBED`] within the
/// inscribed radius, `round(252 · exp(−k (d − inscribed)))` out to the inflation radius, and
/// beyond it [`FREE_SPACE`] for known cells and [`NO_INFORMATION`] for unknown ones. As in
/// nav2's inflation layer (without `inflate_unknown`), an unknown cell takes only the inscribed
/// cost, never a decayed one.
///
/// # Errors
/// [`crate::ErrorKind::OutOfRange`] naming the field for a negative or non-finite radius, an
/// inflation radius below the inscribed one, or a negative scaling factor.
pub fn costmap(
    grid: &OccupancyGrid,
    thresholds: &Thresholds,
    config: &CostConfig,
) -> Result<Vec<u8>, Error> {
    let resolution = grid.geometry().resolution();
    let inscribed = squared_radius_cells(config.inscribed_radius, resolution).map_err(|_| {
        Error::out_of_range(
            "inscribed_radius",
            config.inscribed_radius,
            "finite and >= 0",
        )
    })?;
    let inflation = squared_radius_cells(config.inflation_radius, resolution).map_err(|_| {
        Error::out_of_range(
            "inflation_radius",
            config.inflation_radius,
            "finite and >= 0",
        )
    })?;
    if config.inflation_radius < config.inscribed_radius {
        return Err(Error::out_of_range(
            "inflation_radius",
            config.inflation_radius,
            ">= inscribed_radius",
        ));
    }
    if !(config.cost_scaling_factor.is_finite() && config.cost_scaling_factor >= 0.0) {
        return Err(Error::out_of_range(
            "cost_scaling_factor",
            config.cost_scaling_factor,
            "finite and >= 0",
        ));
    }
    let field = DistanceField::of_occupied(grid, thresholds);
    let costs = field
        .squared_cells()
        .iter()
        .zip(grid.data())
        .map(|(&d, &value)| {
            if d == 0.0 {
                LETHAL
            } else if d <= inscribed {
                INSCRIBED
            } else if value == UNKNOWN {
                NO_INFORMATION
            } else if d <= inflation {
                let beyond = (d.sqrt() * resolution - config.inscribed_radius).max(0.0);
                (f64::from(INSCRIBED - 1) * (-config.cost_scaling_factor * beyond).exp()).round()
                    as u8
            } else {
                FREE_SPACE
            }
        })
        .collect();
    Ok(costs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Cell, Pose2};

    #[test]
    fn a_whole_number_of_cells_includes_its_ring() {
        let g = GridGeometry::new(Pose2::default(), 0.05_f32 as f64, 15, 1).unwrap();
        let mut grid = OccupancyGrid::free(g);
        grid.set(Cell::new(0, 0), 100).unwrap();
        let inflated = inflate(&grid, &Thresholds::default(), 0.35).unwrap();
        assert_eq!(inflated.len(), 8, "cells 0..=7: 0.35 m is seven cells");
    }

    #[test]
    fn costs_follow_nav2() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 6, 1).unwrap();
        let grid = OccupancyGrid::from_data(g, vec![100, 0, 0, -1, 0, -1]).unwrap();
        let costs = costmap(&grid, &Thresholds::default(), &CostConfig::inscribed(1.0)).unwrap();
        assert_eq!(costs, vec![254, 253, 0, 255, 0, 255]);
        let decaying = CostConfig {
            inscribed_radius: 1.0,
            inflation_radius: 4.0,
            cost_scaling_factor: 1.0,
        };
        let costs = costmap(&grid, &Thresholds::default(), &decaying).unwrap();
        assert_eq!(costs, vec![254, 253, 93, 255, 13, 255]);
        assert!(costmap(
            &grid,
            &Thresholds::default(),
            &CostConfig {
                inflation_radius: 0.5,
                ..decaying
            }
        )
        .unwrap_err()
        .to_string()
        .contains("inflation_radius"));
    }

    #[test]
    fn wide_radii_count_steps_in_u32_and_agree_with_the_full_field() {
        // 3 m at 0.01 m is 300 cells: past what a byte can count.
        let g = GridGeometry::new(Pose2::default(), 0.01, 400, 5).unwrap();
        let mut grid = OccupancyGrid::free(g);
        grid.set(Cell::new(17, 2), 100).unwrap();
        grid.set(Cell::new(390, 0), 100).unwrap();
        let t = Thresholds::default();
        for radius in [0.5, 2.54, 2.55, 3.0] {
            let full = DistanceField::of_occupied(&grid, &t)
                .within(radius)
                .unwrap();
            assert_eq!(inflate(&grid, &t, radius).unwrap(), full, "radius {radius}");
        }
        assert_eq!(inflate(&grid, &t, 3.0).unwrap().len(), 400 * 5);
    }

    #[test]
    fn no_obstacle_means_no_inflation() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 4, 3).unwrap();
        let field = DistanceField::of_occupied(&OccupancyGrid::unknown(g), &Thresholds::default());
        assert!(field.squared_cells().iter().all(|d| d.is_infinite()));
        assert!(field.within(100.0).unwrap().is_empty());
    }
}
