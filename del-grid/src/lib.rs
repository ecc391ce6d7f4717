//! Occupancy grids that keep where knowledge came from.
//!
//! This crate will hold grid geometry, ROS-compatible occupancy and map files, ray casting,
//! inflation, regions and provenance-keeping fusion. It knows nothing of logic. Nothing is
//! implemented yet; see the issues.
#![deny(missing_docs)]
