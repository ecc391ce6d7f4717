//! A log-odds occupancy grid for mapping: hits and misses add evidence, clamped at both ends.

use fixedbitset::FixedBitSet;

use crate::error::Error;
use crate::geometry::GridGeometry;
use crate::occupancy::{OccupancyGrid, UNKNOWN};

/// The sensor model of a [`LogOddsGrid`], as probabilities.
///
/// The defaults are those of OctoMap: a hit raises a cell's occupancy with probability 0.7, a miss
/// lowers it with 0.4, and the belief is clamped to [0.12, 0.97] so that the map can change its
/// mind after a bounded number of contrary observations. With the default [`Thresholds`]
/// one hit makes a fresh cell occupied (0.70 ≥ 0.65) and four misses make it free
/// (0.165 ≤ 0.196).
///
/// [`Thresholds`]: crate::Thresholds
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogOddsConfig {
    hit: f64,
    miss: f64,
    clamp_min: f64,
    clamp_max: f64,
}

impl Default for LogOddsConfig {
    fn default() -> LogOddsConfig {
        LogOddsConfig {
            hit: 0.7,
            miss: 0.4,
            clamp_min: 0.12,
            clamp_max: 0.97,
        }
    }
}

impl LogOddsConfig {
    /// A sensor model with the given hit and miss probabilities and clamps.
    ///
    /// # Errors
    /// Each must lie strictly between 0 and 1, with `miss < 0.5 < hit` and
    /// `clamp_min < 0.5 < clamp_max`; the error names the field.
    pub fn new(
        hit: f64,
        miss: f64,
        clamp_min: f64,
        clamp_max: f64,
    ) -> Result<LogOddsConfig, Error> {
        let open_unit = |field: &'static str, value: f64, low: f64, high: f64, allowed| {
            if value > low && value < high {
                Ok(())
            } else {
                Err(Error::out_of_range(field, value, allowed))
            }
        };
        open_unit("hit", hit, 0.5, 1.0, "0.5 < hit < 1")?;
        open_unit("miss", miss, 0.0, 0.5, "0 < miss < 0.5")?;
        open_unit("clamp_min", clamp_min, 0.0, 0.5, "0 < clamp_min < 0.5")?;
        open_unit("clamp_max", clamp_max, 0.5, 1.0, "0.5 < clamp_max < 1")?;
        Ok(LogOddsConfig {
            hit,
            miss,
            clamp_min,
            clamp_max,
        })
    }

    /// The probability a hit stands for.
    pub fn hit(&self) -> f64 {
        self.hit
    }

    /// The probability a miss stands for.
    pub fn miss(&self) -> f64 {
        self.miss
    }

    /// The lowest belief a cell can hold.
    pub fn clamp_min(&self) -> f64 {
        self.clamp_min
    }

    /// The highest belief a cell can hold.
    pub fn clamp_max(&self) -> f64 {
        self.clamp_max
    }
}

/// Log-odds of a probability.
pub fn log_odds(probability: f64) -> f64 {
    (probability / (1.0 - probability)).ln()
}

/// The probability of a log-odds value.
pub fn probability(log_odds: f64) -> f64 {
    1.0 - 1.0 / (1.0 + log_odds.exp())
}

/// A log-odds occupancy grid: per cell, the log-odds of occupancy and whether it was observed.
///
/// A cell no observation touched stays unknown (it converts to −1), whatever its log-odds.
#[derive(Clone, Debug)]
pub struct LogOddsGrid {
    geometry: GridGeometry,
    config: LogOddsConfig,
    hit: f32,
    miss: f32,
    min: f32,
    max: f32,
    log_odds: Vec<f32>,
    observed: FixedBitSet,
}

impl LogOddsGrid {
    /// A grid with no observation.
    pub fn new(geometry: GridGeometry, config: LogOddsConfig) -> LogOddsGrid {
        let cells = geometry.cell_count();
        LogOddsGrid {
            geometry,
            config,
            hit: log_odds(config.hit) as f32,
            miss: log_odds(config.miss) as f32,
            min: log_odds(config.clamp_min) as f32,
            max: log_odds(config.clamp_max) as f32,
            log_odds: vec![0.0; cells],
            observed: FixedBitSet::with_capacity(cells),
        }
    }

    /// The geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The sensor model.
    pub fn config(&self) -> &LogOddsConfig {
        &self.config
    }

    /// The log-odds of each cell, row-major, row 0 at the origin.
    pub fn log_odds(&self) -> &[f32] {
        &self.log_odds
    }

    /// Whether the cell at a row-major index was ever observed.
    pub fn is_observed(&self, index: usize) -> bool {
        self.observed.contains(index)
    }

    /// Record a hit (the beam ended in this cell). Indices past the grid are ignored.
    pub fn hit(&mut self, index: usize) {
        self.add(index, self.hit);
    }

    /// Record a miss (the beam passed through this cell). Indices past the grid are ignored.
    pub fn miss(&mut self, index: usize) {
        self.add(index, self.miss);
    }

    fn add(&mut self, index: usize, evidence: f32) {
        if let Some(value) = self.log_odds.get_mut(index) {
            *value = (*value + evidence).clamp(self.min, self.max);
            self.observed.insert(index);
        }
    }

    /// The probability of occupancy of a cell, `None` if never observed or past the grid.
    pub fn probability(&self, index: usize) -> Option<f64> {
        (index < self.log_odds.len() && self.is_observed(index))
            .then(|| probability(self.log_odds[index] as f64))
    }

    /// The ROS occupancy grid: `rint(100 p)` for observed cells, −1 for the others.
    pub fn to_occupancy(&self) -> OccupancyGrid {
        let data = (0..self.log_odds.len())
            .map(|i| match self.probability(i) {
                Some(p) => (p * 100.0).round() as i8,
                None => UNKNOWN,
            })
            .collect();
        // Probabilities lie in 0..=1, so the values lie in 0..=100.
        OccupancyGrid::from_valid_data(self.geometry, data)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose2;
    use crate::occupancy::{CellState, Thresholds};

    #[test]
    fn evidence_accumulates_and_clamps() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 3, 1).unwrap();
        let mut grid = LogOddsGrid::new(g, LogOddsConfig::default());
        grid.hit(0);
        for _ in 0..4 {
            grid.miss(1);
        }
        for _ in 0..100 {
            grid.hit(0);
            grid.miss(1);
        }
        grid.miss(99);
        let occupancy = grid.to_occupancy();
        assert_eq!(occupancy.data(), &[97, 12, -1]);
        let t = Thresholds::default();
        let mut once = LogOddsGrid::new(g, LogOddsConfig::default());
        once.hit(0);
        (0..3).for_each(|_| once.miss(1));
        let o = once.to_occupancy();
        assert_eq!(t.classify(o.data()[0]), CellState::Occupied);
        assert_eq!(t.classify(o.data()[1]), CellState::Unknown);
        once.miss(1);
        assert_eq!(t.classify(once.to_occupancy().data()[1]), CellState::Free);
    }

    #[test]
    fn config_fields_are_checked() {
        assert!(LogOddsConfig::new(0.4, 0.3, 0.1, 0.9)
            .unwrap_err()
            .to_string()
            .contains("hit"));
        assert!(LogOddsConfig::new(0.7, 0.4, 0.12, 0.97).is_ok());
    }
}
