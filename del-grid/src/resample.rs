//! Resampling a grid onto another geometry, by the nearest source cell.

use crate::geometry::{Cell, GridGeometry};
use crate::occupancy::{OccupancyGrid, UNKNOWN};

/// The grid `source` seen on `target`: each target cell takes the value of the source cell that
/// contains its centre, or −1 where the centre falls outside the source grid.
///
/// Nearest-cell resampling never invents a value: every value of the result is a value of the
/// source or unknown. On the same geometry it is the identity (each centre lies inside its own
/// cell); across a rotation or a change of resolution it is what map_server users expect of a
/// map drawn on another grid, not an interpolation.
///
/// # Complexity
/// O(target cells).
///
/// # Example
/// ```
/// use del_grid::{GridGeometry, OccupancyGrid, Pose2};
/// use del_grid::resample::resample;
/// let fine = GridGeometry::new(Pose2::default(), 0.05, 4, 2)?;
/// let coarse = GridGeometry::new(Pose2::default(), 0.1, 2, 1)?;
/// let grid = OccupancyGrid::from_data(fine, vec![0, 0, 100, 100, 0, 0, 100, 100])?;
/// assert_eq!(resample(&grid, coarse).data(), &[0, 100]);
/// # Ok::<(), del_grid::Error>(())
/// ```
pub fn resample(source: &OccupancyGrid, target: GridGeometry) -> OccupancyGrid {
    let from = source.geometry();
    let data = source.data();
    let values = (0..target.cell_count())
        .map(|index| {
            let cell = Cell::new(index % target.width(), index / target.width());
            let (x, y) = target.cell_center(cell);
            from.world_to_cell(x, y)
                .and_then(|c| from.index(c))
                .map_or(UNKNOWN, |i| data[i])
        })
        .collect();
    OccupancyGrid::from_data(target, values)
        .expect("values are copied from a valid grid or unknown")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose2;

    #[test]
    fn shifted_target_sees_unknown_beyond_the_source() {
        let source_geometry = GridGeometry::new(Pose2::default(), 1.0, 3, 1).unwrap();
        let target = GridGeometry::new(Pose2::new(1.0, 0.0, 0.0), 1.0, 3, 1).unwrap();
        let grid = OccupancyGrid::from_data(source_geometry, vec![0, 50, 100]).unwrap();
        assert_eq!(resample(&grid, target).data(), &[50, 100, -1]);
    }

    #[test]
    fn a_quarter_turn_maps_rows_to_columns() {
        let source_geometry = GridGeometry::new(Pose2::default(), 1.0, 2, 1).unwrap();
        // The target's x axis points along the world's y axis from (1, -1): its first cell lies
        // below the source, its second covers source cell (0, 0).
        let target = GridGeometry::new(
            Pose2::new(1.0, -1.0, std::f64::consts::FRAC_PI_2),
            1.0,
            2,
            1,
        )
        .unwrap();
        let grid = OccupancyGrid::from_data(source_geometry, vec![0, 100]).unwrap();
        assert_eq!(resample(&grid, target).data(), &[-1, 0]);
    }
}
