//! One robot as the executor holds it: its SLAM, its knowledge node, its latest sensor readings,
//! and the navigation map built from what it knows. Nothing here reads a simulator.

use del_grid::scan::LaserScan;
use del_grid::{Cell, OccupancyGrid, Pose2};

use std::time::{Duration, Instant};

use super::timing::timed;
use crate::knowledge::KnowledgeNode;
use crate::layout::Layout;
use crate::nav::{known_map, DriveStep, GlobalPlanner, NavMap, NavMapConfig, Navigator};
use crate::slam::{Slam, SlamConfig};
use crate::world::{Observation, RobotId};

/// A robot standing still maps nothing new after its first scans there: like slam_toolbox's
/// minimum travel, an idle robot's scan is integrated only once it has moved this far (metres)
/// or turned this much (radians) since the last integrated one.
const MIN_TRAVEL: f64 = 0.05;
const MIN_TURN: f64 = 0.05;

/// One robot of the mission.
#[derive(Debug)]
pub(crate) struct RobotAgent {
    pub(crate) id: RobotId,
    pub(crate) name: String,
    pub(crate) slam: Slam,
    pub(crate) node: KnowledgeNode,
    pub(crate) scan: Option<LaserScan>,
    pub(crate) bumper: bool,
    /// Scans integrated into the own map since the start.
    pub(crate) map_updates: usize,
    /// Whether the knowledge node has the own map as it is now.
    synced: bool,
    last_integrated: Option<Pose2>,
    /// Distance driven by the estimate, metres.
    pub(crate) driven: f64,
    last_pose: Pose2,
    /// Wall time in this robot's SLAM, its fusion of its own map, and its navigation.
    pub(crate) time: RobotTime,
}

/// Wall time one robot's parts took.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct RobotTime {
    pub(crate) slam: Duration,
    pub(crate) fusion: Duration,
    pub(crate) navigation: Duration,
}

impl RobotAgent {
    pub(crate) fn new(layout: &Layout, id: RobotId, slam: SlamConfig) -> RobotAgent {
        let spec = layout.robot(id);
        // The matcher's prior is the floor plan every robot holds (common knowledge): its
        // rasterised cells and the exact faces of the hall and the racks.
        let slam = Slam::for_robot(layout, id, slam)
            .unwrap_or_else(|e| unreachable!("the default SLAM on the plan's own grid: {e}"));
        RobotAgent {
            id,
            name: spec.name.clone(),
            slam,
            node: KnowledgeNode::new(layout, id),
            scan: None,
            bumper: false,
            map_updates: 0,
            synced: true,
            last_integrated: None,
            driven: 0.0,
            last_pose: spec.start,
            time: RobotTime::default(),
        }
    }

    /// Takes one observation; returns whether the own map changed. An idle robot that has not
    /// moved since its last integrated scan integrates none (see [`MIN_TRAVEL`]).
    pub(crate) fn observe(&mut self, observation: &Observation, active: bool) -> bool {
        self.bumper = observation.bumper;
        let still = self.last_integrated.is_some_and(|p| {
            (p.x - observation.odometry.x).hypot(p.y - observation.odometry.y) < MIN_TRAVEL
                && crate::slam::wrap_angle(p.yaw - observation.odometry.yaw).abs() < MIN_TURN
        });
        let slam = &mut self.slam;
        let update = timed(&mut self.time.slam, || {
            if observation.scan.is_some() && !active && still {
                let mut odometry_only = observation.clone();
                odometry_only.scan = None;
                slam.update(&odometry_only)
            } else {
                slam.update(observation)
            }
        });
        let pose = self.slam.pose();
        self.driven += (pose.x - self.last_pose.x).hypot(pose.y - self.last_pose.y);
        self.last_pose = pose;
        if observation.scan.is_some() {
            self.scan.clone_from(&observation.scan);
        }
        if update.mapped.is_some() {
            self.last_integrated = Some(observation.odometry);
            self.map_updates += 1;
            self.synced = false;
            true
        } else {
            false
        }
    }

    /// Brings the knowledge node's own layer up to date with the SLAM map.
    pub(crate) fn sync(&mut self) {
        if !self.synced {
            let (node, slam) = (&mut self.node, &self.slam);
            timed(&mut self.time.fusion, || node.update_own(&slam.occupancy()));
            self.synced = true;
        }
    }

    /// The pose estimate.
    pub(crate) fn pose(&self) -> Pose2 {
        self.slam.pose()
    }

    /// The cell of the pose estimate on the plan's grid.
    pub(crate) fn cell(&self, layout: &Layout) -> Option<Cell> {
        let p = self.pose();
        layout.geometry().world_to_cell(p.x, p.y)
    }

    /// The navigation map on what the robot knows: `base` (the floor plan, or a plan with
    /// bays the carrier may cross made free) with its knowledge map laid over it.
    pub(crate) fn navmap(&mut self, base: &OccupancyGrid, config: &NavMapConfig) -> NavMap {
        self.sync();
        let thresholds = *self.slam.config().thresholds();
        let known = known_map(base, self.node.knowledge().fused(), &thresholds)
            .unwrap_or_else(|e| unreachable!("the knowledge map lies on the plan's grid: {e}"));
        NavMap::new(&known, config)
            .unwrap_or_else(|e| unreachable!("the default navigation parameters: {e}"))
    }

    /// One control step of a drive on the robot's own knowledge.
    pub(crate) fn drive<P: GlobalPlanner>(
        &mut self,
        now: f64,
        navigator: &mut Navigator<P>,
        base: &OccupancyGrid,
        config: &NavMapConfig,
    ) -> DriveStep {
        let started = Instant::now();
        let fusion_before = self.time.fusion;
        let pose = self.pose();
        let scan = self.scan.clone();
        let bumper = self.bumper;
        let mut map = || self.navmap(base, config);
        let step = navigator.step(now, pose, scan.as_ref(), bumper, &mut map);
        // The fusion a navigation map triggers is counted as fusion, not twice.
        let fused = self.time.fusion - fusion_before;
        self.time.navigation += started.elapsed().saturating_sub(fused);
        step
    }
}
