//! The SLAM a robot of a layout runs: its start pose from the layout, and the floor plan every
//! robot holds as the matcher's prior, both as rasterised cells and as the exact faces of the
//! hall and the racks (never the loads, which are in no robot's plan).
//!
//! [`Slam::new`] stays a bare mapper with no prior, as slam_toolbox starts without a map: the
//! prior is a property of the mission (a robot that holds its building's plan), not of SLAM, so
//! it is given here, once, for the executor, the tests and the benchmarks alike.

use super::error::Error;
use super::mapper::{Slam, SlamConfig};
use super::matcher::surface_points;
use crate::layout::Layout;
use crate::world::RobotId;

/// Metres between the surface points of [`floor_surfaces`] the mission uses: half a cell, so
/// every wall cell's face holds two.
pub const PRIOR_SPACING: f64 = 0.05;

/// The exact faces of the floor plan's solids, every `spacing` metres: each rack's outline and
/// the hall's walls (the hall's box seen from inside).
pub fn floor_surfaces(layout: &Layout, spacing: f64) -> Vec<(f64, f64)> {
    let hall = layout.hall();
    let solids = std::iter::once((hall.min_x, hall.min_y, hall.max_x, hall.max_y)).chain(
        layout
            .racks()
            .iter()
            .map(|r| (r.rect.min_x, r.rect.min_y, r.rect.max_x, r.rect.max_y)),
    );
    surface_points(solids, spacing)
}

impl Slam {
    /// Robot `robot`'s SLAM on `layout`, as the mission runs it: on the plan's grid, from the
    /// robot's start pose (common knowledge), with the floor plan's occupied cells
    /// ([`Slam::with_prior`]) and its exact faces every [`PRIOR_SPACING`] m
    /// ([`Slam::with_prior_points`]) as the matcher's prior. Neither enters the robot's own map.
    ///
    /// # Errors
    /// A matcher parameter of `config` out of range, named.
    ///
    /// # Panics
    /// If `robot` is not a robot of `layout` (ids come from the layout's own accessors).
    pub fn for_robot(layout: &Layout, robot: RobotId, config: SlamConfig) -> Result<Slam, Error> {
        Ok(
            Slam::new(*layout.geometry(), layout.robot(robot).start, config)?
                .with_prior(layout.floor_plan())?
                .with_prior_points(floor_surfaces(layout, PRIOR_SPACING)),
        )
    }
}
