//! The robot side of the integration tests: each robot's SLAM on the layout's floor plan, drives
//! by the navigator, and the scripted survey of Section 6 (standoff, read, move in, park).
//! Ground truth is read only to measure.
#![allow(dead_code)]

pub mod events;

use del_grid::{Pose2, RegionReading, Thresholds, Verdict};
use pass_through::layout::{BayId, Layout, Role};
use pass_through::nav::{
    drive, AStar, DriveConfig, DriveOutcome, DriveReport, FollowerConfig, GlobalPlanner, Goal,
    NavMap, NavMapConfig, Navigator, PlanOutcome,
};
use pass_through::sim::Simulator;
use pass_through::slam::{floor_surfaces, Slam, SlamConfig};
use pass_through::world::{Command, RobotId, Twist, World};

/// The floor plan's solids as exact surface points: every rack and the hall's walls, every
/// 2.5 cm (denser than the mission's, as these tests have always measured).
pub fn plan_surfaces(layout: &Layout) -> Vec<(f64, f64)> {
    floor_surfaces(layout, 0.025)
}

/// Robot `robot`'s SLAM: its own map on the plan's geometry, the floor plan's surfaces as the
/// matcher's prior, its start pose from the layout (common knowledge).
pub fn slam_for(layout: &Layout, robot: RobotId, config: SlamConfig) -> Slam {
    Slam::new(*layout.geometry(), layout.robot(robot).start, config)
        .unwrap()
        .with_prior_points(plan_surfaces(layout))
}

/// SLAMs for the listed robots only (the others' observations are not mapped).
pub fn fleet(layout: &Layout, mapped: &[RobotId]) -> Vec<Option<Slam>> {
    (0..layout.robots().len())
        .map(|i| {
            let id = RobotId::new(i as u32);
            mapped
                .contains(&id)
                .then(|| slam_for(layout, id, SlamConfig::default()))
        })
        .collect()
}

/// Feeds the simulator's first observation (a scan from the start) to the fleet.
pub fn first_look(sim: &mut Simulator, slams: &mut [Option<Slam>]) {
    for observation in sim.observe() {
        if let Some(Some(slam)) = slams.get_mut(observation.robot.index()) {
            slam.update(&observation);
        }
    }
}

/// The drive limits for a robot of the layout: its footprint and top speed.
pub fn drive_config(layout: &Layout, robot: RobotId) -> DriveConfig {
    let spec = layout.robot(robot);
    DriveConfig::default().with_follower(
        FollowerConfig::for_radius(spec.radius)
            .with_max_linear(spec.max_linear.min(0.5))
            .with_max_angular(spec.max_angular.min(1.2)),
    )
}

pub fn nav_config(layout: &Layout) -> NavMapConfig {
    NavMapConfig::default().with_inflation(layout.inflation())
}

/// Drives `robot` to `goal` on its own map.
pub fn drive_to(
    sim: &mut Simulator,
    layout: &Layout,
    slams: &mut [Option<Slam>],
    robot: RobotId,
    goal: Goal,
) -> DriveReport {
    let mut navigator = Navigator::new(goal, drive_config(layout, robot));
    drive(
        sim,
        robot,
        slams,
        layout.floor_plan(),
        &nav_config(layout),
        &mut navigator,
    )
    .unwrap()
}

/// Stands still and reads `bay`'s corridor in the robot's own map after every map update,
/// until three consecutive readings agree (at most `max_updates`). Returns the last reading and
/// the updates it took.
pub fn read_corridor(
    sim: &mut Simulator,
    layout: &Layout,
    slams: &mut [Option<Slam>],
    robot: RobotId,
    bay: BayId,
    max_updates: usize,
) -> (RegionReading, usize) {
    let corridor = layout.plan().corridor(bay);
    let thresholds = Thresholds::default();
    let mut last: Vec<Verdict> = Vec::new();
    let mut reading = RegionReading::default();
    let mut updates = 0;
    while updates < max_updates {
        let observations = sim
            .step(&[Command {
                robot,
                twist: Twist::STOP,
            }])
            .unwrap();
        let mut updated = false;
        for observation in &observations {
            if let Some(Some(slam)) = slams.get_mut(observation.robot.index()) {
                slam.update(observation);
                updated |= observation.robot == robot && observation.scan.is_some();
            }
        }
        if !updated {
            continue;
        }
        updates += 1;
        let own = slams[robot.index()].as_ref().unwrap().occupancy();
        reading = corridor.read(&own, &thresholds).unwrap();
        last.push(reading.verdict);
        if last.len() >= 3 && last[last.len() - 3..].iter().all(|&v| v == reading.verdict) {
            break;
        }
    }
    (reading, updates)
}

/// What a survey did.
#[derive(Clone, Debug)]
pub struct Survey {
    /// The reading the verdict rests on.
    pub reading: RegionReading,
    /// The reading from the standoff, before any move in.
    pub from_standoff: RegionReading,
    /// How many times the scout moved in along the bay's axis.
    pub moves_in: usize,
    /// Every drive's report, in order.
    pub drives: Vec<DriveReport>,
    /// Where the scout really stands at the end, and where it should park.
    pub parked: (Pose2, Pose2),
    /// The scout's SLAM pose error at the end.
    pub pose_error: f64,
}

/// Section 6's survey by scout `scout` of the bay it covers: drive to the standoff facing in,
/// read the corridor in its own map; while undecided, move in along the bay's axis over floor
/// its own map shows free and read again; back out to the standoff; park.
pub fn survey(
    sim: &mut Simulator,
    layout: &Layout,
    slams: &mut [Option<Slam>],
    scout: RobotId,
) -> Survey {
    let Role::Scout { covers, park } = layout.robot(scout).role else {
        panic!("not a scout");
    };
    let bay = layout.bay(covers).clone();
    let standoff = bay.standoff;
    let mut drives = vec![drive_to(
        sim,
        layout,
        slams,
        scout,
        Goal::facing(standoff.x, standoff.y, standoff.yaw),
    )];
    let (from_standoff, _) = read_corridor(sim, layout, slams, scout, covers, 30);
    let mut reading = from_standoff;
    let mut moves_in = 0;
    let mut reached = standoff.y;
    while reading.verdict == Verdict::Undecided && moves_in < 4 {
        // The farthest point along the axis that the scout's own known map lets it reach.
        let slam = slams[scout.index()].as_ref().unwrap();
        let known = pass_through::nav::known_map(
            layout.floor_plan(),
            &slam.occupancy(),
            &Thresholds::default(),
        )
        .unwrap();
        let map = NavMap::new(&known, &nav_config(layout)).unwrap();
        let here = slam.pose();
        let target = (0..40)
            .map(|k| bay.interior.max_y - 0.3 - 0.25 * k as f64)
            .take_while(|&y| y > reached + 0.25)
            .find(|&y| {
                matches!(
                    AStar::new().plan(&map, (here.x, here.y), (bay.x, y)),
                    PlanOutcome::Found(_)
                )
            });
        let Some(y) = target else {
            break;
        };
        moves_in += 1;
        reached = y;
        drives.push(drive_to(
            sim,
            layout,
            slams,
            scout,
            Goal::facing(bay.x, y, standoff.yaw),
        ));
        reading = read_corridor(sim, layout, slams, scout, covers, 30).0;
    }
    if moves_in > 0 {
        drives.push(drive_to(
            sim,
            layout,
            slams,
            scout,
            Goal::at(standoff.x, standoff.y),
        ));
    }
    drives.push(drive_to(
        sim,
        layout,
        slams,
        scout,
        Goal::at(park.x, park.y),
    ));
    let slam = slams[scout.index()].as_ref().unwrap();
    let truth = sim.true_pose(scout);
    Survey {
        reading,
        from_standoff,
        moves_in,
        drives,
        parked: (truth, park),
        pose_error: (slam.pose().x - truth.x).hypot(slam.pose().y - truth.y),
    }
}

/// Whether every drive arrived.
pub fn all_arrived(survey: &Survey) -> bool {
    survey
        .drives
        .iter()
        .all(|d| d.outcome == DriveOutcome::Arrived)
}

/// Plans with the default planner (for callers that need a plan's length).
pub fn plan(map: &NavMap, from: (f64, f64), to: (f64, f64)) -> PlanOutcome {
    AStar::new().plan(map, from, to)
}
