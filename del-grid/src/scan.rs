//! Laser scan integration: each beam clears the cells it crosses and marks the cell it ends in.

use fixedbitset::FixedBitSet;

use crate::error::Error;
use crate::geometry::Pose2;
use crate::logodds::LogOddsGrid;
use crate::ray::GridRay;

/// A planar laser scan, as in `sensor_msgs/LaserScan`: beam `i` points at
/// `angle_min + i * angle_increment` in the sensor frame and measured `ranges[i]` metres.
#[derive(Clone, Debug, PartialEq)]
pub struct LaserScan {
    angle_min: f64,
    angle_increment: f64,
    range_min: f64,
    range_max: f64,
    ranges: Vec<f32>,
}

impl LaserScan {
    /// A scan.
    ///
    /// # Errors
    /// Angles must be finite, `0 <= range_min < range_max` with `range_max` finite; the error
    /// names the field. Individual ranges may be anything: NaN or below `range_min` is an invalid
    /// beam (skipped), `range_max` or beyond (including +∞) is a beam that hit nothing.
    pub fn new(
        angle_min: f64,
        angle_increment: f64,
        range_min: f64,
        range_max: f64,
        ranges: Vec<f32>,
    ) -> Result<LaserScan, Error> {
        for (field, value) in [
            ("angle_min", angle_min),
            ("angle_increment", angle_increment),
        ] {
            if !value.is_finite() {
                return Err(Error::out_of_range(field, value, "finite"));
            }
        }
        if !(range_min.is_finite() && range_min >= 0.0) {
            return Err(Error::out_of_range(
                "range_min",
                range_min,
                "finite and >= 0",
            ));
        }
        if !(range_max.is_finite() && range_max > range_min) {
            return Err(Error::out_of_range(
                "range_max",
                range_max,
                "finite and > range_min",
            ));
        }
        Ok(LaserScan {
            angle_min,
            angle_increment,
            range_min,
            range_max,
            ranges,
        })
    }

    /// The measured ranges, one per beam.
    pub fn ranges(&self) -> &[f32] {
        &self.ranges
    }

    /// The longest range the sensor reports.
    pub fn range_max(&self) -> f64 {
        self.range_max
    }

    /// The shortest valid range; shorter returns are invalid beams.
    pub fn range_min(&self) -> f64 {
        self.range_min
    }

    /// The direction of the first beam in the sensor frame, radians.
    pub fn angle_min(&self) -> f64 {
        self.angle_min
    }

    /// The angle between consecutive beams, radians.
    pub fn angle_increment(&self) -> f64 {
        self.angle_increment
    }

    /// The direction of beam `i` in the sensor frame, radians.
    pub fn angle(&self, beam: usize) -> f64 {
        self.angle_min + beam as f64 * self.angle_increment
    }
}

/// What one scan changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ScanUpdate {
    /// Beams that ended on an obstacle inside the grid.
    pub hit_beams: usize,
    /// Beams that reached `range_max` without a return (they only clear).
    pub max_range_beams: usize,
    /// Beams skipped: NaN, or shorter than `range_min`.
    pub invalid_beams: usize,
    /// Distinct cells that received a hit.
    pub occupied_cells: usize,
    /// Distinct cells that received a miss.
    pub free_cells: usize,
}

/// Scratch space for [`integrate_scan_with`]: the cells one scan hit and missed. Reusing it
/// across scans saves clearing and allocating two grid-sized bit sets per scan; after each scan
/// only the cells it touched are cleared.
#[derive(Clone, Debug, Default)]
pub struct ScanCache {
    hit: FixedBitSet,
    missed: FixedBitSet,
    hits: Vec<usize>,
    misses: Vec<usize>,
}

impl ScanCache {
    /// An empty cache; it grows to the grid on first use.
    pub fn new() -> ScanCache {
        ScanCache::default()
    }

    fn prepare(&mut self, cells: usize) {
        if self.hit.len() == cells {
            for &i in &self.hits {
                self.hit.remove(i);
            }
            for &i in &self.misses {
                self.missed.remove(i);
            }
        } else {
            // A cache last used on another grid starts afresh.
            self.hit = FixedBitSet::with_capacity(cells);
            self.missed = FixedBitSet::with_capacity(cells);
        }
        self.hits.clear();
        self.misses.clear();
    }
}

/// Integrate a scan taken by a sensor at `pose` (world frame) into a log-odds grid.
///
/// Each valid beam is traversed with [`GridRay`] from the sensor to its end point: the cells
/// before the end are *missed*, the end cell is *hit* when the range is below `range_max` and the
/// end lies in the grid. A beam at `range_max` or beyond clears up to `range_max` and marks
/// nothing. As in OctoMap, a scan updates each cell at most once, and a cell that some beam hit
/// is not also cleared by another beam of the same scan: an obstacle seen at grazing incidence
/// is not erased by the neighbouring beam.
///
/// This allocates its scratch space; to integrate many scans, keep a [`ScanCache`] and call
/// [`integrate_scan_with`].
///
/// # Complexity
/// O(total beam length in cells + cells of the grid) (the latter to allocate the scratch space).
///
/// # Example
/// ```
/// use del_grid::{GridGeometry, LogOddsConfig, LogOddsGrid, Pose2, Cell};
/// use del_grid::scan::{integrate_scan, LaserScan};
/// let geometry = GridGeometry::new(Pose2::new(0.0, 0.0, 0.0), 0.1, 20, 20)?;
/// let mut grid = LogOddsGrid::new(geometry, LogOddsConfig::default());
/// let scan = LaserScan::new(0.0, 0.1, 0.05, 3.5, vec![0.5])?;
/// let update = integrate_scan(&mut grid, Pose2::new(0.05, 0.05, 0.0), &scan);
/// assert_eq!((update.occupied_cells, update.free_cells), (1, 5));
/// let hit = geometry.index(Cell::new(5, 0)).unwrap();
/// assert!(grid.probability(hit).unwrap() > 0.5);
/// # Ok::<(), del_grid::Error>(())
/// ```
pub fn integrate_scan(grid: &mut LogOddsGrid, pose: Pose2, scan: &LaserScan) -> ScanUpdate {
    integrate_scan_with(&mut ScanCache::new(), grid, pose, scan)
}

/// [`integrate_scan`] with reusable scratch space.
///
/// # Complexity
/// O(total beam length in cells), once the cache has grown to the grid.
pub fn integrate_scan_with(
    cache: &mut ScanCache,
    grid: &mut LogOddsGrid,
    pose: Pose2,
    scan: &LaserScan,
) -> ScanUpdate {
    let geometry = *grid.geometry();
    cache.prepare(geometry.cell_count());
    let mut update = ScanUpdate::default();
    for (beam, &range) in scan.ranges.iter().enumerate() {
        let range = f64::from(range);
        if range.is_nan() || range < scan.range_min {
            update.invalid_beams += 1;
            continue;
        }
        let returned = range < scan.range_max;
        let length = if returned { range } else { scan.range_max };
        let heading = pose.yaw + scan.angle(beam);
        let end = (
            pose.x + length * heading.cos(),
            pose.y + length * heading.sin(),
        );
        let ray = GridRay::world(&geometry, (pose.x, pose.y), end);
        let marks_end = returned && ray.ends_inside();
        let count = ray.len();
        for (step, cell) in ray.enumerate() {
            let index = cell.y * geometry.width() + cell.x;
            if marks_end && step + 1 == count {
                if !cache.hit.put(index) {
                    cache.hits.push(index);
                }
            } else if !cache.missed.put(index) {
                cache.misses.push(index);
            }
        }
        if marks_end {
            update.hit_beams += 1;
        } else if !returned {
            update.max_range_beams += 1;
        }
    }
    for &index in &cache.hits {
        grid.hit(index);
    }
    for &index in &cache.misses {
        if !cache.hit.contains(index) {
            grid.miss(index);
            update.free_cells += 1;
        }
    }
    update.occupied_cells = cache.hits.len();
    update
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Cell, GridGeometry};
    use crate::logodds::LogOddsConfig;

    #[test]
    fn max_range_beams_only_clear_and_invalid_beams_are_skipped() {
        let g = GridGeometry::new(Pose2::default(), 0.1, 30, 30).unwrap();
        let mut grid = LogOddsGrid::new(g, LogOddsConfig::default());
        let scan = LaserScan::new(
            0.0,
            std::f64::consts::FRAC_PI_2,
            0.1,
            1.0,
            vec![f32::INFINITY, f32::NAN, 0.01],
        )
        .unwrap();
        let update = integrate_scan(&mut grid, Pose2::new(1.05, 1.05, 0.0), &scan);
        assert_eq!(update.max_range_beams, 1);
        assert_eq!(update.invalid_beams, 2);
        assert_eq!(update.occupied_cells, 0);
        assert_eq!(update.free_cells, 11);
        let occupancy = grid.to_occupancy();
        assert!(occupancy.data().iter().all(|&v| v == -1 || v == 40));
        assert_eq!(occupancy.get(Cell::new(20, 10)), Some(40));
        assert_eq!(occupancy.get(Cell::new(21, 10)), Some(-1));
    }

    #[test]
    fn a_hit_is_not_cleared_by_another_beam_of_the_same_scan() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 10, 1).unwrap();
        let mut grid = LogOddsGrid::new(g, LogOddsConfig::default());
        // Two beams along the row: one ends in cell 3, the other crosses it to cell 6.
        let scan = LaserScan::new(0.0, 0.0, 0.0, 9.0, vec![3.0, 6.0]).unwrap();
        let update = integrate_scan(&mut grid, Pose2::new(0.5, 0.5, 0.0), &scan);
        assert_eq!(update.occupied_cells, 2);
        let occupancy = grid.to_occupancy();
        assert_eq!(occupancy.data(), &[40, 40, 40, 70, 40, 40, 70, -1, -1, -1]);
    }

    #[test]
    fn a_reused_cache_gives_the_same_result() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 10, 1).unwrap();
        let scans = [
            LaserScan::new(0.0, 0.0, 0.0, 9.0, vec![3.0, 6.0]).unwrap(),
            LaserScan::new(0.0, 0.0, 0.0, 9.0, vec![8.0]).unwrap(),
        ];
        let mut fresh = LogOddsGrid::new(g, LogOddsConfig::default());
        let mut cached = fresh.clone();
        let mut cache = ScanCache::new();
        for scan in &scans {
            let a = integrate_scan(&mut fresh, Pose2::new(0.5, 0.5, 0.0), scan);
            let b = integrate_scan_with(&mut cache, &mut cached, Pose2::new(0.5, 0.5, 0.0), scan);
            assert_eq!(a, b);
        }
        assert_eq!(fresh.to_occupancy(), cached.to_occupancy());
        // The same cache on a smaller grid.
        let small = GridGeometry::new(Pose2::default(), 1.0, 3, 1).unwrap();
        let mut other = LogOddsGrid::new(small, LogOddsConfig::default());
        let update =
            integrate_scan_with(&mut cache, &mut other, Pose2::new(0.5, 0.5, 0.0), &scans[0]);
        assert_eq!(update.free_cells, 3);
        // The second scan's beam crosses cells 3 and 6, which the first scan hit: a hit then a
        // miss is log-odds ln(0.7/0.3) + ln(0.4/0.6) = 0.442, a probability of 0.61.
        assert_eq!(cached.to_occupancy().data()[3], 61);
    }

    #[test]
    fn scan_fields_are_checked() {
        assert!(LaserScan::new(0.0, 0.1, 1.0, 0.5, vec![])
            .unwrap_err()
            .to_string()
            .contains("range_max"));
        assert!(LaserScan::new(f64::NAN, 0.1, 0.0, 0.5, vec![])
            .unwrap_err()
            .to_string()
            .contains("angle_min"));
    }
}
