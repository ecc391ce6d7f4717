//! A drive to a goal: plan, shortcut, follow; back off and plan again when pinned; end with a
//! typed outcome, always within a time limit.
//!
//! A robot is *pinned* when its laser or its bumper has held it for `pinned_after` seconds, or
//! when it has commanded forward motion for that long without moving (a collision a bumper
//! did not report): the fix of Section 11
//! of the report, where a scout whose shortcut cut a row's corner stood 0.3 m from the rack and
//! never moved again. It then backs off (or, with something behind it too, turns in place) and
//! plans again on its updated map.

use del_grid::scan::LaserScan;
use del_grid::Pose2;

use super::costmap::NavMap;
use super::follow::{blocked_behind, Follower, FollowerConfig};
use super::planner::{AStar, GlobalPlanner, PlanOutcome, Unreachable};
use super::smooth::shortcut;
use crate::slam::wrap_angle;
use crate::world::Twist;

/// Where a drive goes: a position and, optionally, the heading to end facing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Goal {
    /// Position, world coordinates.
    pub position: (f64, f64),
    /// Heading to face at the end, radians, if any.
    pub heading: Option<f64>,
}

impl Goal {
    /// A position, any heading.
    pub fn at(x: f64, y: f64) -> Goal {
        Goal {
            position: (x, y),
            heading: None,
        }
    }

    /// A position and a heading to end facing.
    pub fn facing(x: f64, y: f64, heading: f64) -> Goal {
        Goal {
            position: (x, y),
            heading: Some(heading),
        }
    }
}

/// The drive's limits, by value with `with_*` setters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveConfig {
    time_limit: f64,
    pinned_after: Option<f64>,
    progress_distance: f64,
    backoff_distance: f64,
    backoff_speed: f64,
    max_backoffs: usize,
    replan_period: f64,
    heading_tolerance: f64,
    follower: FollowerConfig,
}

impl Default for DriveConfig {
    /// Two minutes; pinned after 2 s (the report's fix), backing off 0.3 m at 0.15 m/s, at most
    /// ten times; a fresh plan every 3 s on the grown map; the final heading within 0.05 rad.
    fn default() -> DriveConfig {
        DriveConfig {
            time_limit: 120.0,
            pinned_after: Some(2.0),
            progress_distance: 0.05,
            backoff_distance: 0.3,
            backoff_speed: 0.15,
            max_backoffs: 10,
            replan_period: 3.0,
            heading_tolerance: 0.05,
            follower: FollowerConfig::default(),
        }
    }
}

impl DriveConfig {
    /// The default configuration.
    pub fn new() -> DriveConfig {
        DriveConfig::default()
    }

    /// The longest a drive may take, seconds of simulated time.
    pub fn with_time_limit(mut self, seconds: f64) -> DriveConfig {
        self.time_limit = seconds;
        self
    }

    /// How long held or without progress counts as pinned; `None` never backs off (the
    /// behaviour before the report's fix).
    pub fn with_pinned_after(mut self, seconds: Option<f64>) -> DriveConfig {
        self.pinned_after = seconds;
        self
    }

    /// How far to back off when pinned, metres.
    pub fn with_backoff_distance(mut self, metres: f64) -> DriveConfig {
        self.backoff_distance = metres;
        self
    }

    /// How many back-offs before the drive gives up.
    pub fn with_max_backoffs(mut self, backoffs: usize) -> DriveConfig {
        self.max_backoffs = backoffs;
        self
    }

    /// Plan again this often while following, seconds.
    pub fn with_replan_period(mut self, seconds: f64) -> DriveConfig {
        self.replan_period = seconds;
        self
    }

    /// The follower's limits.
    pub fn with_follower(mut self, follower: FollowerConfig) -> DriveConfig {
        self.follower = follower;
        self
    }

    /// The follower's limits.
    pub fn follower(&self) -> &FollowerConfig {
        &self.follower
    }
}

/// Why a drive stopped before its goal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StopReason {
    /// The time limit passed.
    TimeLimit {
        /// Seconds driven.
        elapsed: f64,
    },
    /// Pinned again and again.
    TooManyBackoffs {
        /// Back-offs made.
        backoffs: usize,
    },
}

/// How a drive ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DriveOutcome {
    /// At the goal (and facing its heading, if it had one).
    Arrived,
    /// No path to the goal on the robot's map; why.
    Unreachable(Unreachable),
    /// Stopped short; why.
    Stopped(StopReason),
}

/// One control step of a drive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DriveStep {
    /// Command this velocity and call again.
    Command(Twist),
    /// The drive is over (the robot has been told to stop).
    Done(DriveOutcome),
}

/// Counts over a drive.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DriveStats {
    /// Plans made.
    pub plans: usize,
    /// Back-offs made.
    pub backoffs: usize,
    /// Control steps the laser or the bumper held the robot.
    pub held_steps: usize,
    /// Length of the last path planned (after shortcuts), metres.
    pub last_path_length: f64,
}

#[derive(Clone, Debug)]
enum Mode {
    Plan,
    Follow {
        follower: Follower,
        planned_at: f64,
        held_since: Option<f64>,
        window: (f64, Pose2),
    },
    Turn,
    BackOff {
        from: Pose2,
        started: f64,
        turning: bool,
    },
}

/// One robot's drive to one goal: a state machine advanced once per control period.
#[derive(Clone, Debug)]
pub struct Navigator<P = AStar> {
    config: DriveConfig,
    planner: P,
    goal: Goal,
    started: Option<f64>,
    last_time: Option<f64>,
    last_twist: Twist,
    mode: Mode,
    stats: DriveStats,
}

impl Navigator<AStar> {
    /// A drive to `goal` with the default A* planner.
    pub fn new(goal: Goal, config: DriveConfig) -> Navigator<AStar> {
        Navigator::with_planner(goal, config, AStar::default())
    }
}

impl<P: GlobalPlanner> Navigator<P> {
    /// A drive to `goal` with another planner.
    pub fn with_planner(goal: Goal, config: DriveConfig, planner: P) -> Navigator<P> {
        Navigator {
            config,
            planner,
            goal,
            started: None,
            last_time: None,
            last_twist: Twist::STOP,
            mode: Mode::Plan,
            stats: DriveStats::default(),
        }
    }

    /// Counts so far.
    pub fn stats(&self) -> DriveStats {
        self.stats
    }

    /// The planner.
    pub fn planner(&self) -> &P {
        &self.planner
    }

    /// The goal.
    pub fn goal(&self) -> Goal {
        self.goal
    }

    /// Advances the drive at time `now` (seconds), with the robot's pose estimate, its latest
    /// scan, its bumper (held by contact during the last period), and `map`, called whenever a
    /// plan is needed to build the robot's current navigation map.
    pub fn step(
        &mut self,
        now: f64,
        pose: Pose2,
        scan: Option<&LaserScan>,
        bumper: bool,
        map: &mut dyn FnMut() -> NavMap,
    ) -> DriveStep {
        let started = *self.started.get_or_insert(now);
        let dt = self.last_time.map_or(0.05, |t| (now - t).max(0.0));
        self.last_time = Some(now);
        if now - started > self.config.time_limit {
            return self.finish(DriveOutcome::Stopped(StopReason::TimeLimit {
                elapsed: now - started,
            }));
        }
        loop {
            match &mut self.mode {
                Mode::Plan => {
                    let navmap = map();
                    self.stats.plans += 1;
                    match self
                        .planner
                        .plan(&navmap, (pose.x, pose.y), self.goal.position)
                    {
                        PlanOutcome::Found(path) => {
                            let path = shortcut(&navmap, &path);
                            self.stats.last_path_length = path.length();
                            self.mode = Mode::Follow {
                                follower: Follower::new(
                                    self.config.follower,
                                    path,
                                    self.last_twist,
                                ),
                                planned_at: now,
                                held_since: None,
                                window: (now, pose),
                            };
                        }
                        PlanOutcome::Unreachable(why) => {
                            return self.finish(DriveOutcome::Unreachable(why));
                        }
                    }
                }
                Mode::Follow {
                    follower,
                    planned_at,
                    held_since,
                    window,
                } => {
                    let step = follower.step(pose, scan, dt);
                    if step.arrived {
                        self.mode = Mode::Turn;
                        continue;
                    }
                    let pinned_after = self.config.pinned_after.unwrap_or(f64::INFINITY);
                    if step.held || (bumper && step.twist.linear.abs() > 0.0) {
                        self.stats.held_steps += 1;
                        held_since.get_or_insert(now);
                    } else {
                        *held_since = None;
                    }
                    let moved = (pose.x - window.1.x).hypot(pose.y - window.1.y);
                    if step.twist.linear.abs() < 0.05 || moved >= self.config.progress_distance {
                        *window = (now, pose);
                    }
                    let held_too_long = held_since.is_some_and(|t| now - t >= pinned_after);
                    let stuck = now - window.0 >= pinned_after;
                    if held_too_long || stuck {
                        self.stats.backoffs += 1;
                        if self.stats.backoffs > self.config.max_backoffs {
                            return self.finish(DriveOutcome::Stopped(
                                StopReason::TooManyBackoffs {
                                    backoffs: self.stats.backoffs - 1,
                                },
                            ));
                        }
                        let half_width = self.config.follower.half_width();
                        let turning = scan.is_some_and(|s| {
                            blocked_behind(s, self.config.backoff_distance + half_width, half_width)
                        });
                        self.mode = Mode::BackOff {
                            from: pose,
                            started: now,
                            turning,
                        };
                        continue;
                    }
                    if now - *planned_at >= self.config.replan_period {
                        self.mode = Mode::Plan;
                        continue;
                    }
                    return self.command(step.twist);
                }
                Mode::Turn => {
                    let Some(heading) = self.goal.heading else {
                        return self.finish(DriveOutcome::Arrived);
                    };
                    let error = wrap_angle(heading - pose.yaw);
                    if error.abs() <= self.config.heading_tolerance {
                        return self.finish(DriveOutcome::Arrived);
                    }
                    let limit = self.config.follower.max_angular_limit();
                    return self.command(Twist::new(0.0, (2.0 * error).clamp(-limit, limit)));
                }
                Mode::BackOff {
                    from,
                    started,
                    turning,
                } => {
                    let moved = (pose.x - from.x).hypot(pose.y - from.y);
                    let elapsed = now - *started;
                    let done = if *turning {
                        elapsed >= 1.5
                    } else {
                        moved >= self.config.backoff_distance
                            || elapsed
                                >= 2.0 * self.config.backoff_distance / self.config.backoff_speed
                    };
                    if done {
                        self.mode = Mode::Plan;
                        self.last_twist = Twist::STOP;
                        continue;
                    }
                    let twist = if *turning {
                        Twist::new(0.0, 0.8)
                    } else {
                        Twist::new(-self.config.backoff_speed, 0.0)
                    };
                    return self.command(twist);
                }
            }
        }
    }

    fn command(&mut self, twist: Twist) -> DriveStep {
        self.last_twist = twist;
        DriveStep::Command(twist)
    }

    fn finish(&mut self, outcome: DriveOutcome) -> DriveStep {
        self.last_twist = Twist::STOP;
        self.mode = Mode::Plan;
        DriveStep::Done(outcome)
    }
}
