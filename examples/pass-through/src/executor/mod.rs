//! The executor: the mission driven by observations alone.
//!
//! A [`Mission`] holds the plan (the pass-through EPDDL problem planned by strict AO*), the
//! epistemic state (a del-core model advanced by product update), one robot per layout robot
//! (its SLAM and its knowledge node) and the activity under way. It holds no simulator: each
//! control period it is given every robot's [`Observation`] and returns every robot's
//! [`Command`] ([`Mission::step`]), so the same executor runs against the Rust simulator or a
//! MuJoCo scene driven from Python. Exchanges between robots happen inside it (a fusion of one
//! knowledge map into another) and are reported as events.
//!
//! It traverses the policy in order, one action at a time (the robots act sequentially, as in
//! the report), and before dispatching each action checks its precondition against the model.
//! Three groundings are checked at every step, each disagreement logged and failing the run:
//!
//! 1. *sensing*: the event a survey reports is the one the scout's own map decides, and it must
//!    be a possible outcome of the action in the model;
//! 2. *announcement*: after share-shut the receiver's knowledge map must read the corridor
//!    blocked, after share-open clear; undecided is admitted exactly when the sender's own map
//!    did not decide it either (it knew by elimination);
//! 3. *route* (Proposition 2): the carrier lies in W iff the model says K_carrier open(t) for
//!    some t or its knowledge map shows a corridor observed free.
//!
//! - `plan`: loading, planning and resolving the policy against the layout.
//! - `epistemic`: the model and its queries.
//! - `robot`: one robot's SLAM, knowledge node and navigation map.
//! - `survey`, `cross`: the two physical actions, as state machines stepped once a period.
//! - `route`: the μ fixed point over the carrier's knowledge map and the model.
//! - `log`: events, Table 4's rows and the run's [`Finish`].
//! - `record`: what is kept for the figures (maps at surveys and exchanges, every W).
//! - `timing`: the wall time of planning, SLAM, fusion, μ and navigation.

mod cross;
mod epistemic;
mod error;
mod log;
mod plan;
mod record;
mod robot;
mod route;
mod steps;
mod survey;
mod timing;

use serde_json::json;

pub use epistemic::{Applied, EpistemicState};
pub use error::{MissionError, MissionErrorKind};
pub use log::{Finish, MissionEvent, TableRow};
pub use plan::{MissionAction, MissionPlan, DOMAIN, PROBLEM};
pub use record::{ContradictionSnapshot, ExchangeSnapshot, Record, RouteSnapshot, SurveySnapshot};
pub use route::{evaluate_route, lifted_bays, RouteQuery};
pub use survey::AGREEING_UPDATES;
pub use timing::Timings;

use cross::{Cross, CrossStep};
use robot::RobotAgent;
use survey::{Survey, SurveyStep};

use crate::knowledge::KnowledgeNode;
use crate::layout::{BayId, Layout};
use crate::nav::NavMapConfig;
use crate::slam::SlamConfig;
use crate::world::{Command, Observation, RobotId, Twist};

/// The executor's parameters, by value with `with_*` setters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MissionConfig {
    time_limit: f64,
    slam: SlamConfig,
    carrier_slam: Option<SlamConfig>,
    nav: NavMapConfig,
}

impl Default for MissionConfig {
    /// Ten minutes of simulated time (the report's runs took 83 to 115 s), the default SLAM and
    /// navigation.
    fn default() -> MissionConfig {
        MissionConfig {
            time_limit: 600.0,
            slam: SlamConfig::default(),
            carrier_slam: None,
            nav: NavMapConfig::default(),
        }
    }
}

impl MissionConfig {
    /// The default configuration.
    pub fn new() -> MissionConfig {
        MissionConfig::default()
    }

    /// The longest the mission may take, seconds of simulated time; past it the run ends with
    /// `reached_goal: false` and the reason.
    pub fn with_time_limit(mut self, seconds: f64) -> MissionConfig {
        self.time_limit = seconds;
        self
    }

    /// The time limit, seconds of simulated time.
    pub fn time_limit(&self) -> f64 {
        self.time_limit
    }

    /// Every robot's SLAM parameters.
    pub fn with_slam(mut self, slam: SlamConfig) -> MissionConfig {
        self.slam = slam;
        self
    }

    /// The carrier's SLAM parameters, when they differ from the others' (the drift case:
    /// [`MissionConfig::with_carrier_drift`]).
    pub fn with_carrier_slam(mut self, slam: SlamConfig) -> MissionConfig {
        self.carrier_slam = Some(slam);
        self
    }

    /// The report's drifted carrier (Section 8): the carrier maps at its odometry's poses, as
    /// the report's robots did (its localisation was the simulator's odometry), so its own map
    /// slides with the odometry's drift while the scouts' maps stay anchored by their matchers.
    pub fn with_carrier_drift(self) -> MissionConfig {
        let slam = self.slam.with_matching(false);
        self.with_carrier_slam(slam)
    }
}

#[derive(Debug)]
enum Activity {
    Idle,
    Survey(RobotId, Box<Survey>),
    Cross(RobotId, Box<Cross>),
    Finished,
}

/// What the last route evaluations found, for the log's before/after of the last exchange.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RouteLog {
    /// (when, cells of W, iterations, carrier in W, lifted bays) per evaluation.
    pub evaluations: Vec<(String, usize, usize, bool, Vec<String>)>,
}

use serde::Serialize;

/// The mission: plan, model, robots and the activity under way.
#[derive(Debug)]
pub struct Mission {
    layout: Layout,
    config: MissionConfig,
    plan: MissionPlan,
    state: EpistemicState,
    robots: Vec<RobotAgent>,
    node: Option<usize>,
    activity: Activity,
    now: f64,
    /// Every event so far; `taken` of them have been handed out by `take_events`.
    events: Vec<MissionEvent>,
    taken: usize,
    record: Record,
    mu_time: std::time::Duration,
    exchange_time: std::time::Duration,
    table: Vec<TableRow>,
    routes: RouteLog,
    last_route: Option<RouteQuery>,
    disagreements: usize,
    finish: Option<Finish>,
    leaf_path: Vec<(String, Option<String>)>,
    scouts_read: Vec<String>,
    crossed: Option<(BayId, f64, f64, String)>,
    pending_event: Option<String>,
    seen_contradictions: Vec<usize>,
    witness_m: Option<f64>,
}

impl Mission {
    /// A mission on `layout`: the EPDDL planned (strict AO*) and the policy resolved.
    ///
    /// # Errors
    /// [`MissionError`] if the plan cannot be made or does not belong to the layout.
    pub fn new(layout: &Layout, config: MissionConfig) -> Result<Mission, MissionError> {
        let plan = MissionPlan::new(layout)?;
        Ok(Mission::with_plan(layout, config, plan))
    }

    /// A mission with an already resolved plan.
    pub fn with_plan(layout: &Layout, config: MissionConfig, plan: MissionPlan) -> Mission {
        let robots = (0..layout.robots().len() as u32)
            .map(|i| {
                let id = RobotId::new(i);
                let slam = match config.carrier_slam {
                    Some(slam) if id == layout.carrier() => slam,
                    _ => config.slam,
                };
                RobotAgent::new(layout, id, slam)
            })
            .collect();
        let state = EpistemicState::new(plan.task.clone());
        let mut mission = Mission {
            layout: layout.clone(),
            config,
            node: plan.policy.root,
            plan,
            state,
            robots,
            activity: Activity::Idle,
            now: 0.0,
            events: Vec::new(),
            taken: 0,
            record: Record::default(),
            mu_time: std::time::Duration::ZERO,
            exchange_time: std::time::Duration::ZERO,
            table: Vec::new(),
            routes: RouteLog::default(),
            last_route: None,
            disagreements: 0,
            finish: None,
            leaf_path: Vec::new(),
            scouts_read: Vec::new(),
            crossed: None,
            pending_event: None,
            seen_contradictions: vec![0; layout.bays().len()],
            witness_m: None,
        };
        let p = &mission.plan.policy;
        let reported = format!(
            "{} nodes, {} leaves, depth {}, {} expansions, {} ms",
            p.num_nodes(),
            p.num_leaves(),
            p.depth(),
            mission.plan.expansions,
            mission.plan.millis
        );
        let data = json!({
            "nodes": p.num_nodes(), "leaves": p.num_leaves(), "depth": p.depth(),
            "expansions": mission.plan.expansions, "millis": mission.plan.millis as u64,
        });
        mission.event(None, None, "plan", reported.clone(), data);
        let query = mission.check_route("plan", false);
        let reported = format!(
            "{reported}; carrier {} W",
            if query.is_some_and(|q| q.carrier_in_w) {
                "∈"
            } else {
                "∉"
            }
        );
        let sizes = mission.state.sizes();
        mission
            .table
            .push(TableRow::new("plan".into(), reported, sizes));
        mission
    }

    /// The latest observation time seen, seconds.
    pub fn now(&self) -> f64 {
        self.now
    }

    /// The plan.
    pub fn plan(&self) -> &MissionPlan {
        &self.plan
    }

    /// The epistemic state.
    pub fn state(&self) -> &EpistemicState {
        &self.state
    }

    /// A robot's knowledge node.
    ///
    /// # Panics
    /// If `robot` is not a robot of the layout.
    pub fn knowledge(&self, robot: RobotId) -> &KnowledgeNode {
        &self.robots[robot.index()].node
    }

    /// A robot's SLAM track (its estimate at every scan).
    ///
    /// # Panics
    /// If `robot` is not a robot of the layout.
    pub fn track(&self, robot: RobotId) -> &[crate::slam::TrackPoint] {
        self.robots[robot.index()].slam.track()
    }

    /// A robot's pose estimate.
    ///
    /// # Panics
    /// If `robot` is not a robot of the layout.
    pub fn pose(&self, robot: RobotId) -> del_grid::Pose2 {
        self.robots[robot.index()].pose()
    }

    /// The events logged since the last call (the mission keeps them all: [`Mission::events`]).
    pub fn take_events(&mut self) -> Vec<MissionEvent> {
        let new = self.events[self.taken..].to_vec();
        self.taken = self.events.len();
        new
    }

    /// Every event logged so far, in order (the lines of `run.jsonl`).
    pub fn events(&self) -> &[MissionEvent] {
        &self.events
    }

    /// What the mission kept of its course for the figures.
    pub fn record(&self) -> &Record {
        &self.record
    }

    /// Wall time spent so far in planning, SLAM, fusion, μ and navigation.
    pub fn timings(&self) -> Timings {
        let mut slam = std::time::Duration::ZERO;
        let mut fusion = self.exchange_time;
        let mut navigation = std::time::Duration::ZERO;
        for r in &self.robots {
            slam += r.time.slam;
            fusion += r.time.fusion;
            navigation += r.time.navigation;
        }
        Timings {
            planning_s: self.plan.seconds,
            slam_s: slam.as_secs_f64(),
            fusion_s: fusion.as_secs_f64(),
            mu_s: self.mu_time.as_secs_f64(),
            navigation_s: navigation.as_secs_f64(),
        }
    }

    /// Ends the mission now, with `reached_goal: false` and `reason` (for a caller whose world
    /// failed or whose user interrupted the run); nothing if it has already ended. Every later
    /// step tells every robot to stand still.
    pub fn stop(&mut self, reason: impl Into<String>) {
        if self.finish.is_none() {
            self.end(false, Some(reason.into()));
        }
    }

    /// Table 4 as the run reported it so far.
    pub fn table(&self) -> &[TableRow] {
        &self.table
    }

    /// Every route evaluation so far.
    pub fn routes(&self) -> &RouteLog {
        &self.routes
    }

    /// The last route evaluation.
    pub fn last_route(&self) -> Option<&RouteQuery> {
        self.last_route.as_ref()
    }

    /// How the mission ended, once it has.
    pub fn finish(&self) -> Option<&Finish> {
        self.finish.as_ref()
    }

    /// The steps taken along the policy, with the event of each sensing step.
    pub fn path(&self) -> &[(String, Option<String>)] {
        &self.leaf_path
    }

    fn event(
        &mut self,
        robot: Option<RobotId>,
        action: Option<&str>,
        kind: &'static str,
        message: String,
        data: serde_json::Value,
    ) {
        let (worlds, designated) = self.state.sizes();
        self.events.push(MissionEvent {
            time: self.now,
            robot: robot.map(|r| self.robots[r.index()].name.clone()),
            action: action.map(str::to_owned),
            kind,
            message,
            worlds,
            designated,
            data,
        });
    }

    fn disagree(&mut self, robot: Option<RobotId>, action: Option<&str>, message: String) {
        self.disagreements += 1;
        self.event(
            robot,
            action,
            "disagreement",
            message,
            serde_json::Value::Null,
        );
    }

    fn stop_all(&self) -> Vec<Command> {
        self.robots
            .iter()
            .map(|r| Command {
                robot: r.id,
                twist: Twist::STOP,
            })
            .collect()
    }

    fn end(&mut self, reached: bool, reason: Option<String>) {
        let carrier = self.layout.carrier();
        let contradictions =
            self.contradictions(carrier) + self.seen_contradictions.iter().sum::<usize>();
        let (crossed_bay, route_m, cross_s, safe_by) = match &self.crossed {
            Some((bay, metres, seconds, safe)) => (
                Some(self.layout.bay(*bay).name.clone()),
                *metres,
                *seconds,
                Some(safe.clone()),
            ),
            None => (None, 0.0, 0.0, None),
        };
        // 1-based, as Table 5 prints it.
        let leaf = self
            .plan
            .policy
            .leaves_paths()
            .iter()
            .position(|path| {
                path.len() == self.leaf_path.len()
                    && path
                        .iter()
                        .zip(&self.leaf_path)
                        .all(|(s, (a, e))| &s.action == a && &s.event == e)
            })
            .map(|i| i + 1);
        let reached = reached && self.disagreements == 0;
        let reason = match (reached, reason) {
            (true, _) => None,
            (false, Some(r)) => Some(r),
            (false, None) => Some(format!(
                "{} disagreement(s) between groundings and model",
                self.disagreements
            )),
        };
        let finish = Finish {
            reached_goal: reached,
            crossed_bay,
            route_m,
            sim_s: self.now,
            disagreements: self.disagreements,
            contradictions,
            reason: reason.clone(),
            leaf,
            safe_by,
            scouts_read: self.scouts_read.join("; "),
            cross_s,
            witness_m: self.witness_m,
        };
        let message = match &reason {
            None => format!("goal reached at {:.1} s", self.now),
            Some(r) => format!("goal not reached: {r}"),
        };
        let data = serde_json::to_value(&finish).unwrap_or_default();
        self.event(None, None, "finish", message, data);
        self.finish = Some(finish);
        self.activity = Activity::Finished;
    }

    /// Cells of the bays' corridors where the carrier's own map contradicts a map it was sent.
    fn contradictions(&mut self, carrier: RobotId) -> usize {
        let robot = &mut self.robots[carrier.index()];
        robot.sync();
        let senders = robot.node.senders();
        senders
            .iter()
            .filter_map(|s| robot.node.seen_versus_told(s))
            .map(|c| c.per_region.iter().sum::<usize>())
            .sum()
    }

    /// One control period: takes every robot's observation and returns every robot's command.
    /// Once the mission has finished every robot is told to stand still.
    pub fn step(&mut self, observations: &[Observation]) -> Vec<Command> {
        let active = match &self.activity {
            Activity::Survey(r, _) | Activity::Cross(r, _) => Some(*r),
            _ => None,
        };
        let mut updated = vec![false; self.robots.len()];
        for o in observations {
            if let Some(robot) = self.robots.get_mut(o.robot.index()) {
                updated[o.robot.index()] = robot.observe(o, active == Some(o.robot));
                self.now = self.now.max(o.time);
            }
        }
        if self.finish.is_none() && self.now > self.config.time_limit {
            self.end(
                false,
                Some(format!(
                    "time limit of {:.0} s passed",
                    self.config.time_limit
                )),
            );
        }
        let mut commands = self.stop_all();
        let mut guard = 0;
        loop {
            guard += 1;
            if guard > 64 {
                // Every pass through the loop either returns or completes an action; a policy
                // has few actions, so this is never reached by a well-formed one.
                return commands;
            }
            match &mut self.activity {
                Activity::Finished => return self.stop_all(),
                Activity::Idle => self.dispatch(),
                Activity::Survey(scout, survey) => {
                    let scout = *scout;
                    let robot = &mut self.robots[scout.index()];
                    let step = survey.step(
                        self.now,
                        &self.layout,
                        robot,
                        updated[scout.index()],
                        &self.config.nav,
                    );
                    match step {
                        SurveyStep::Command(t) => {
                            commands[scout.index()].twist = t;
                            return commands;
                        }
                        SurveyStep::Decided(reading) => {
                            self.sensed(scout, reading);
                            if self.finish.is_some() {
                                return self.stop_all();
                            }
                        }
                        SurveyStep::Done => {
                            self.event(
                                Some(scout),
                                None,
                                "parked",
                                format!("{} parked", self.robots[scout.index()].name),
                                serde_json::Value::Null,
                            );
                            self.advance_after_survey();
                        }
                        SurveyStep::Failed(why) => {
                            self.end(false, Some(why));
                            return self.stop_all();
                        }
                    }
                }
                Activity::Cross(carrier, _) => {
                    let carrier = *carrier;
                    // Every tenth map update: the own layer is synced and read against the model.
                    if updated[carrier.index()]
                        && self.robots[carrier.index()].map_updates % 10 == 0
                    {
                        self.seen_versus_known(carrier);
                    }
                    let Activity::Cross(_, cross) = &mut self.activity else {
                        unreachable!("matched just above")
                    };
                    let robot = &mut self.robots[carrier.index()];
                    match cross.step(self.now, &self.layout, robot, &self.config.nav) {
                        CrossStep::Command(t) => {
                            commands[carrier.index()].twist = t;
                            return commands;
                        }
                        CrossStep::Docked => {
                            self.docked(carrier);
                            return self.stop_all();
                        }
                        CrossStep::Failed(why) => {
                            self.end(false, Some(why));
                            return self.stop_all();
                        }
                    }
                }
            }
        }
    }

    fn action_name(&self, node: usize) -> String {
        self.plan.policy.nodes[node].action.clone()
    }

    /// Starts the action of the current node, after checking its precondition.
    fn dispatch(&mut self) {
        let Some(node) = self.node else {
            let goal = self.state.task().goal.clone();
            let reached = self.state.model().satisfies(&goal).unwrap_or(false);
            self.end(
                reached,
                (!reached).then(|| "the policy ended without the goal".to_owned()),
            );
            return;
        };
        let name = self.action_name(node);
        if !self.state.strictly_applicable(&name) {
            self.disagree(
                None,
                Some(&name),
                format!("precondition of {name} does not hold in the model; not dispatched"),
            );
            self.end(false, Some(format!("precondition of {name} failed")));
            return;
        }
        self.event(
            None,
            Some(&name),
            "dispatch",
            format!("dispatch {name}"),
            serde_json::Value::Null,
        );
        match self.plan.actions[node] {
            MissionAction::Survey { scout, bay } => {
                let survey = Survey::new(&self.layout, &self.robots[scout.index()], bay);
                self.activity = Activity::Survey(scout, Box::new(survey));
            }
            MissionAction::Share {
                from,
                to,
                bay,
                open,
            } => {
                self.share(&name, from, to, bay, open);
                if self.finish.is_none() {
                    self.advance(None);
                }
            }
            MissionAction::Cross { carrier, bay } => self.start_cross(&name, carrier, bay),
        }
    }

    /// Moves along the policy past the current node by the branch of `event`.
    fn advance(&mut self, event: Option<&str>) {
        let Some(node) = self.node else { return };
        let name = self.action_name(node);
        let branches = &self.plan.policy.nodes[node].branches;
        let branch = match event {
            None => branches.first(),
            Some(e) => branches.iter().find(|b| b.event.as_deref() == Some(e)),
        };
        self.leaf_path
            .push((name.clone(), event.map(str::to_owned)));
        match branch {
            Some(b) => {
                self.node = b.next;
                self.activity = Activity::Idle;
            }
            None => {
                self.disagree(
                    None,
                    Some(&name),
                    format!("the policy has no branch for event {event:?} of {name}"),
                );
                self.end(false, Some(format!("no branch of {name} for {event:?}")));
            }
        }
    }

    fn advance_after_survey(&mut self) {
        let pending = self.pending_event.take();
        self.advance(pending.as_deref());
    }
}
