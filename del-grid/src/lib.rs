//! Occupancy grids that keep where knowledge came from.
//!
//! del-grid is the map layer of delkit: the grids robots build and exchange, read the way the
//! ROS navigation stack reads them, and fused without forgetting which robot saw what. It knows
//! nothing of logic.
//!
//! - [`GridGeometry`]: origin, resolution and size, world ↔ cell transforms, and a geometry
//!   comparison tolerant to float32 resolutions.
//! - [`OccupancyGrid`] (ROS values: −1 unknown, 0..=100) read through [`Thresholds`]
//!   (map_saver's 0.65 / 0.196), and [`LogOddsGrid`] for mapping.
//! - [`mapfile`]: nav2 map_server / map_saver PGM + YAML files, read and written.
//! - [`ray`] and [`scan`]: grid traversal and laser scan integration.
//! - [`inflate`]: exact Euclidean distance transform, inflation and nav2-style costs.
//! - [`resample`]: one grid onto another geometry.
//! - [`Region`]: boxes, polygons and corridors as cell masks, and their [`RegionReading`].
//! - [`KnowledgeMap`]: one layer per source, a fused view, newly known cells and contradictions.
//! - [`render`]: PNG pictures of grids, provenance and stage heat maps.
//!
//! Data layout, everywhere: row-major, one value per cell, **row 0 at the origin** (the bottom
//! of a picture of the map, as in ROS). A PGM's first row is the top of the map; [`mapfile`]
//! flips rows on the way in and out.
#![deny(missing_docs)]

mod distance;
mod error;
pub mod fusion;
mod geometry;
pub mod inflate;
mod logodds;
pub mod mapfile;
mod occupancy;
pub mod ray;
pub mod region;
pub mod render;
pub mod resample;
pub mod scan;

pub use error::{Error, ErrorKind};
pub use fusion::{FusionReport, KnowledgeMap, SourceId};
pub use geometry::{Cell, GridGeometry, Pose2};
pub use logodds::{log_odds, probability, LogOddsConfig, LogOddsGrid};
pub use occupancy::{CellState, OccupancyGrid, Thresholds, FREE, OCCUPIED, UNKNOWN};
pub use region::{Region, RegionReading, Verdict};
