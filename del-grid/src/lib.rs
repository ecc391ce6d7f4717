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
//! - [`mapfile`]: nav2 map_server / map_saver files (YAML with a PGM or PNG image), read and
//!   written atomically.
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
//!
//! # Example
//!
//! A carrier hears from a scout about a bay, and its own observation disagrees:
//!
//! ```
//! use del_grid::{GridGeometry, KnowledgeMap, OccupancyGrid, Pose2, Region, Thresholds, Verdict};
//!
//! let geometry = GridGeometry::new(Pose2::new(-3.0, -3.0, 0.0), 0.05, 120, 120)?;
//! // The bay: 2.6 m between racks; its corridor keeps 0.35 m off each rack.
//! let interior = Region::from_box(geometry, (-1.3, -2.0), (1.3, 2.0))?;
//! let racks = Region::from_box(geometry, (-3.0, -2.0), (-1.3, 2.0))?
//!     .union(&Region::from_box(geometry, (1.3, -2.0), (3.0, 2.0))?)?;
//! let corridor = interior.corridor(&racks, 0.35)?;
//!
//! let mut knowledge = KnowledgeMap::new(geometry, Thresholds::default());
//! let own = knowledge.add_source("carrier");
//! let west = knowledge.add_source("west");
//! let t2 = knowledge.add_region("t2", corridor.clone())?;
//!
//! // The scout saw the whole corridor free.
//! let mut told = OccupancyGrid::unknown(geometry);
//! for index in corridor.indices() {
//!     told.set_index(index, 0)?;
//! }
//! let report = knowledge.merge(west, &told)?;
//! assert_eq!(report.newly_known_per_region[t2], corridor.len());
//! assert_eq!(corridor.read(knowledge.fused(), knowledge.thresholds())?.verdict, Verdict::Clear);
//!
//! // The carrier's drifted map draws a wall down the middle of the bay.
//! let mut seen = OccupancyGrid::unknown(geometry);
//! for y in 0..120 {
//!     seen.set(del_grid::Cell::new(60, y), 100)?;
//! }
//! let report = knowledge.merge(own, &seen)?;
//! assert_eq!(report.contradictions.per_region[t2], 80);
//! assert_eq!(knowledge.contradictions_between(own, west)?.count(), 80);
//! # Ok::<(), del_grid::Error>(())
//! ```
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
