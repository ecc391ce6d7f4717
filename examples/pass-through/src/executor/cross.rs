//! cross(carrier, t) as the carrier drives it: the witness route of the μ fixed point (from the
//! carrier's cell down the Kleene stages to the dock), followed through the bay to the dock's
//! centre. The navigation map is the safe set the formula used (the carrier's known map with
//! each lifted bay's unknown cells free), with the carrier's own fresh observations laid over it
//! as it drives. At every replanning the rest of the witness route is checked against that map:
//! a stretch of it no longer safe there (the route runs along W's edge, and the carrier's own
//! fresh sight of a rack's face moves the inflation by a cell; or a wall its drifted map draws)
//! is replaced by a local A* detour between the safe route points either side, counted and
//! reported; only if no detour exists does the drive fall back to A* to the dock.

use std::cell::Cell as Counter;

use del_grid::{Cell, GridGeometry, OccupancyGrid};

use super::robot::RobotAgent;
use super::survey::drive_config;
use crate::layout::Layout;
use crate::nav::{
    AStar, DriveOutcome, DriveStep, GlobalPlanner, Goal, NavMap, NavMapConfig, Navigator, Path,
    PlanOutcome,
};
use crate::world::Twist;

/// What one control step of a crossing asks of the executor.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum CrossStep {
    /// Command the carrier so and call again.
    Command(Twist),
    /// At the dock.
    Docked,
    /// It cannot go on; why.
    Failed(String),
}

/// The witness route as a global planner: each plan is the rest of the route from the route
/// point nearest the robot (searched forward from the last one, so the plan never runs back),
/// then the goal.
#[derive(Clone, Debug)]
pub(crate) struct WitnessPlanner {
    /// The route's cell centres, the carrier's cell first, a dock cell last.
    points: Vec<(f64, f64)>,
    geometry: GridGeometry,
    progress: Counter<usize>,
    repairs: Counter<usize>,
    fallbacks: Counter<usize>,
    fallback: AStar,
}

impl WitnessPlanner {
    pub(crate) fn new(geometry: GridGeometry, route: &[Cell]) -> WitnessPlanner {
        WitnessPlanner {
            points: route.iter().map(|&c| geometry.cell_center(c)).collect(),
            geometry,
            progress: Counter::new(0),
            repairs: Counter::new(0),
            fallbacks: Counter::new(0),
            fallback: AStar::new(),
        }
    }

    /// The route's length along its cells, metres.
    pub(crate) fn length(&self) -> f64 {
        path_length(&self.points)
    }

    /// How many stretches of the route were replaced by a local A* detour.
    pub(crate) fn repairs(&self) -> usize {
        self.repairs.get()
    }

    /// How many plans abandoned the route for A* to the goal.
    pub(crate) fn fallbacks(&self) -> usize {
        self.fallbacks.get()
    }
}

fn path_length(points: &[(f64, f64)]) -> f64 {
    points
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum()
}

impl GlobalPlanner for WitnessPlanner {
    /// The rest of the witness route from the point nearest `start`, with every stretch of it
    /// the map no longer finds safe replaced by an A* detour between the safe points either
    /// side (a local repair, counted); the whole drive falls back to A* only if a detour cannot
    /// be found.
    fn plan(&self, map: &NavMap, start: (f64, f64), goal: (f64, f64)) -> PlanOutcome {
        let n = self.points.len();
        let from = self.progress.get().min(n.saturating_sub(1));
        let distance = |p: &(f64, f64)| (p.0 - start.0).hypot(p.1 - start.1);
        let nearest = (from..n)
            .min_by(|&a, &b| distance(&self.points[a]).total_cmp(&distance(&self.points[b])))
            .unwrap_or(from);
        self.progress.set(nearest);
        let safe = |p: &(f64, f64)| {
            self.geometry
                .world_to_cell(p.0, p.1)
                .and_then(|c| self.geometry.index(c))
                .is_some_and(|i| map.is_safe(i))
        };
        let mut waypoints = vec![start];
        let mut i = nearest;
        while i < n {
            if safe(&self.points[i]) {
                waypoints.push(self.points[i]);
                i += 1;
                continue;
            }
            let next = (i..n).find(|&j| safe(&self.points[j]));
            let to = next.map_or(goal, |j| self.points[j]);
            let here = *waypoints.last().unwrap_or(&start);
            match self.fallback.plan(map, here, to) {
                PlanOutcome::Found(detour) => {
                    self.repairs.set(self.repairs.get() + 1);
                    waypoints.extend_from_slice(&detour.waypoints[1..]);
                }
                PlanOutcome::Unreachable(_) => {
                    self.fallbacks.set(self.fallbacks.get() + 1);
                    return self.fallback.plan(map, start, goal);
                }
            }
            i = next.map_or(n, |j| j + 1);
        }
        waypoints.push(goal);
        PlanOutcome::Found(Path {
            waypoints,
            escape: 0,
        })
    }
}

/// One crossing in progress.
#[derive(Debug)]
pub(crate) struct Cross {
    navigator: Navigator<WitnessPlanner>,
    safe: OccupancyGrid,
    pub(crate) started_driven: f64,
    pub(crate) started_at: f64,
}

impl Cross {
    /// A crossing along `route` (the witness route, the carrier's cell first) on `safe`.
    pub(crate) fn new(
        layout: &Layout,
        carrier: &RobotAgent,
        safe: OccupancyGrid,
        route: &[Cell],
        now: f64,
    ) -> Cross {
        let dock = layout.dock();
        let goal = Goal::at(
            0.5 * (dock.min_x + dock.max_x),
            0.5 * (dock.min_y + dock.max_y),
        );
        let config = drive_config(layout, carrier).with_time_limit(400.0);
        let planner = WitnessPlanner::new(*layout.geometry(), route);
        Cross {
            navigator: Navigator::with_planner(goal, config, planner),
            safe,
            started_driven: carrier.driven,
            started_at: now,
        }
    }

    /// The witness route being followed.
    pub(crate) fn witness(&self) -> &WitnessPlanner {
        self.navigator.planner()
    }

    /// How many plans the drive made (each on the carrier's map as it then stood).
    pub(crate) fn plans(&self) -> usize {
        self.navigator.stats().plans
    }

    pub(crate) fn step(
        &mut self,
        now: f64,
        layout: &Layout,
        carrier: &mut RobotAgent,
        nav: &NavMapConfig,
    ) -> CrossStep {
        match carrier.drive(now, &mut self.navigator, &self.safe, nav) {
            DriveStep::Command(t) => CrossStep::Command(t),
            DriveStep::Done(DriveOutcome::Arrived) => {
                let in_dock = carrier
                    .cell(layout)
                    .is_some_and(|c| layout.plan().dock().contains(c));
                if in_dock {
                    CrossStep::Docked
                } else {
                    CrossStep::Failed(format!(
                        "{} stopped outside the dock at {:?}",
                        carrier.name,
                        carrier.pose()
                    ))
                }
            }
            DriveStep::Done(other) => CrossStep::Failed(format!(
                "{} could not reach the dock: {other:?}",
                carrier.name
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::NavMap;
    use crate::slam::synthetic::Boxes;
    use del_grid::Pose2;

    fn geometry() -> GridGeometry {
        GridGeometry::new(Pose2::new(-0.5, -0.5, 0.0), 0.1, 110, 70).unwrap()
    }

    /// A straight route along y = 3 from x = 1 to x = 9, one cell at a time.
    fn route(g: &GridGeometry) -> Vec<Cell> {
        (0..=80)
            .map(|i| g.world_to_cell(1.0 + 0.1 * f64::from(i), 3.0).unwrap())
            .collect()
    }

    #[test]
    fn the_route_is_followed_as_it_is_and_a_blocked_stretch_is_detoured_locally() {
        let g = geometry();
        let cells = route(&g);
        let planner = WitnessPlanner::new(g, &cells);
        assert!((planner.length() - 8.0).abs() < 1e-9);
        let open = NavMap::new(&Boxes::room(10.0, 6.0, &[]).plan(g), &Default::default()).unwrap();
        let PlanOutcome::Found(path) = planner.plan(&open, (1.0, 3.0), (9.5, 3.0)) else {
            panic!("no plan");
        };
        // Every route point, in order, then the goal.
        assert_eq!(path.waypoints.len(), cells.len() + 2);
        assert_eq!(planner.repairs(), 0);
        // A box across the route at x = 5: the stretch near it is replaced by a detour and the
        // rest of the route kept; the robot now at x = 3 is past the route's first 20 points.
        let walled = Boxes::room(10.0, 6.0, &[(4.8, 2.5, 5.2, 3.5)]).plan(g);
        let map = NavMap::new(&walled, &Default::default()).unwrap();
        let PlanOutcome::Found(path) = planner.plan(&map, (3.0, 3.05), (9.5, 3.0)) else {
            panic!("no detour");
        };
        assert_eq!(planner.repairs(), 1);
        assert_eq!(planner.fallbacks(), 0);
        assert!(
            path.waypoints.iter().any(|p| (p.1 - 3.0).abs() > 0.4),
            "{path:?}"
        );
        let kept = cells[30..]
            .iter()
            .map(|&c| g.cell_center(c))
            .filter(|p| path.waypoints.contains(p))
            .count();
        assert!(kept > 30, "{kept}");
        // Replanning never runs back: the points behind the robot stay behind.
        let first = g.cell_center(cells[0]);
        assert!(!path.waypoints.contains(&first));
        // A goal no detour can reach: the whole plan falls back to A*, which says why.
        let sealed = Boxes::room(10.0, 6.0, &[(8.0, 0.0, 8.4, 6.0)]).plan(g);
        let map = NavMap::new(&sealed, &Default::default()).unwrap();
        assert!(matches!(
            planner.plan(&map, (3.0, 3.0), (9.5, 3.0)),
            PlanOutcome::Unreachable(_)
        ));
        assert_eq!(planner.fallbacks(), 1);
    }
}
