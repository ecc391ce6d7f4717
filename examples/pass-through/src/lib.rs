//! The warehouse pass-through mission of the reference report.
//!
//! Its domain is built with the `del-core` API (see [`domain`]); the simulator, lidar, SLAM and
//! executor come in later issues.
#![deny(missing_docs)]
