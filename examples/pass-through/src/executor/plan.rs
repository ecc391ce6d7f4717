//! The mission's plan: the pass-through EPDDL problem loaded with del-plan, planned by strict
//! AO*, and every action of the policy resolved against the layout (its robots and bays), so
//! that a policy naming a robot or bay the layout does not have is refused before anything
//! moves.

use del_plan::ground_task::GroundTask;
use del_plan::policy::Policy;
use del_plan::search::{Outcome, Planner, PlannerConfig, Semantics};
use del_plan::Source;

use super::error::MissionError;
use crate::layout::{BayId, Layout, Role};
use crate::world::RobotId;

/// The domain's EPDDL text (semi-private exchanges), embedded.
pub const DOMAIN: &str = include_str!("../../epddl/domain.epddl");
/// The problem's EPDDL text (three worlds, which bay is open unknown to everybody), embedded.
pub const PROBLEM: &str = include_str!("../../epddl/problem.epddl");

/// One action of the policy, with its robots and bay resolved against the layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MissionAction {
    /// survey(scout, bay): a sensing action decided by the scout's own map.
    Survey {
        /// The scout.
        scout: RobotId,
        /// The bay it reads.
        bay: BayId,
    },
    /// share-open / share-shut(from, to, bay): a map exchange announced as `K_from (¬)open(bay)`.
    Share {
        /// The sender.
        from: RobotId,
        /// The receiver.
        to: RobotId,
        /// The bay the announcement names.
        bay: BayId,
        /// `true` for share-open, `false` for share-shut.
        open: bool,
    },
    /// cross(carrier, bay): the ontic action whose route is the μ fixed point.
    Cross {
        /// The carrier.
        carrier: RobotId,
        /// The bay named by the action.
        bay: BayId,
    },
}

impl MissionAction {
    /// Resolves a ground action name (`survey_east_t3`, `share-shut_west_carrier_t1`,
    /// `cross_carrier_t2`) against `layout`.
    ///
    /// # Errors
    /// [`MissionError`] naming the action and the name the layout lacks, or a survey by a
    /// robot that does not cover the bay in the layout.
    pub fn resolve(name: &str, layout: &Layout) -> Result<MissionAction, MissionError> {
        let parts: Vec<&str> = name.split('_').collect();
        let robot = |n: &str| {
            layout
                .robot_named(n)
                .ok_or_else(|| MissionError::policy(name, format!("no robot `{n}` in the layout")))
        };
        let bay = |n: &str| {
            layout
                .bay_named(n)
                .ok_or_else(|| MissionError::policy(name, format!("no bay `{n}` in the layout")))
        };
        match parts.as_slice() {
            ["survey", i, t] => {
                let (scout, bay) = (robot(i)?, bay(t)?);
                match layout.robot(scout).role {
                    Role::Scout { covers, .. } if covers == bay => {
                        Ok(MissionAction::Survey { scout, bay })
                    }
                    _ => Err(MissionError::policy(
                        name,
                        format!("`{i}` does not cover `{t}` in the layout"),
                    )),
                }
            }
            [kind @ ("share-open" | "share-shut"), i, j, t] => Ok(MissionAction::Share {
                from: robot(i)?,
                to: robot(j)?,
                bay: bay(t)?,
                open: *kind == "share-open",
            }),
            ["cross", i, t] => {
                let carrier = robot(i)?;
                if layout.robot(carrier).role != Role::Carrier {
                    return Err(MissionError::policy(
                        name,
                        format!("`{i}` is not the carrier"),
                    ));
                }
                Ok(MissionAction::Cross {
                    carrier,
                    bay: bay(t)?,
                })
            }
            _ => Err(MissionError::policy(
                name,
                "not an action of the pass-through domain",
            )),
        }
    }
}

/// The grounded task, the policy, and every node's action resolved.
#[derive(Clone, Debug)]
pub struct MissionPlan {
    /// The ground task the policy was planned for.
    pub task: GroundTask,
    /// The policy (Figure 1).
    pub policy: Policy,
    /// `actions[n]` is the resolved action of policy node `n`.
    pub actions: Vec<MissionAction>,
    /// Milliseconds the planner took.
    pub millis: u128,
    /// Seconds the planner took, to the microsecond (0 for a policy taken as given).
    pub seconds: f64,
    /// AO*'s expansions.
    pub expansions: usize,
}

impl MissionPlan {
    /// Loads the embedded EPDDL, plans with strict AO* and resolves the policy against
    /// `layout`.
    ///
    /// # Errors
    /// [`MissionError`] if the EPDDL does not load, the planner finds no policy, or the policy
    /// does not belong to the layout.
    pub fn new(layout: &Layout) -> Result<MissionPlan, MissionError> {
        MissionPlan::from_texts(layout, DOMAIN, PROBLEM)
    }

    /// As [`MissionPlan::new`], from given EPDDL texts.
    ///
    /// # Errors
    /// As [`MissionPlan::new`].
    pub fn from_texts(
        layout: &Layout,
        domain: &str,
        problem: &str,
    ) -> Result<MissionPlan, MissionError> {
        let task = del_plan::load(
            Source::text("domain.epddl", domain),
            Source::text("problem.epddl", problem),
            &[],
        )
        .map_err(|e| MissionError::plan(e.to_string()))?;
        let started = std::time::Instant::now();
        let (outcome, stats) = Planner::new(
            &task,
            PlannerConfig::new().with_semantics(Semantics::Strict),
        )
        .aostar()
        .map_err(|e| MissionError::plan(e.to_string()))?;
        let elapsed = started.elapsed();
        let millis = elapsed.as_millis();
        let Outcome::Solved(policy) = outcome else {
            return Err(MissionError::plan(format!(
                "strict AO* found no policy for {} / {}",
                task.domain, task.problem
            )));
        };
        let mut plan = MissionPlan::with_policy(layout, task, policy, millis, stats.expansions)?;
        plan.seconds = elapsed.as_secs_f64();
        Ok(plan)
    }

    /// Takes a policy from JSON (`delkit plan --json`'s output, or a policy's own JSON) for the
    /// embedded pass-through problem: it must solve the problem in strict semantics (every
    /// branch applicable, a branch for every outcome, the goal at every leaf, checked by
    /// del-plan's validator) and resolve against `layout`. `name` names the policy's source in
    /// errors.
    ///
    /// # Errors
    /// [`MissionError`] of kind `Policy` naming `name` and why: not JSON, not a policy, an
    /// action or event the problem does not have, a policy that does not reach the goal, or an
    /// action the layout does not have.
    pub fn from_policy_json(
        layout: &Layout,
        name: &str,
        text: &str,
    ) -> Result<MissionPlan, MissionError> {
        let refused = |why: String| {
            MissionError::new(
                super::MissionErrorKind::Policy,
                format!("{name}: not a policy of the pass-through problem: {why}"),
            )
        };
        let task = del_plan::load(
            Source::text("domain.epddl", DOMAIN),
            Source::text("problem.epddl", PROBLEM),
            &[],
        )
        .map_err(|e| MissionError::plan(e.to_string()))?;
        let policy = Policy::from_json(text).map_err(|e| refused(e.to_string()))?;
        let validation = del_plan::validate::validate_policy(&task, &policy, Semantics::Strict)
            .map_err(|e| refused(e.to_string()))?;
        if !validation.valid {
            return Err(refused(validation.reason));
        }
        MissionPlan::with_policy(layout, task, policy, 0, 0).map_err(|e| refused(e.to_string()))
    }

    /// Takes an already planned policy for `task`, resolving it against `layout`.
    ///
    /// # Errors
    /// [`MissionError`] naming the first node whose action is not the task's or not the
    /// layout's.
    pub fn with_policy(
        layout: &Layout,
        task: GroundTask,
        policy: Policy,
        millis: u128,
        expansions: usize,
    ) -> Result<MissionPlan, MissionError> {
        let mut actions = Vec::with_capacity(policy.nodes.len());
        for node in &policy.nodes {
            if task.action_index(&node.action).is_none() {
                return Err(MissionError::policy(
                    &node.action,
                    "not an action of the task",
                ));
            }
            actions.push(MissionAction::resolve(&node.action, layout)?);
        }
        Ok(MissionPlan {
            task,
            policy,
            actions,
            millis,
            seconds: millis as f64 / 1000.0,
            expansions,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_policy_resolves_against_the_report_layout() {
        let layout = Layout::report();
        let plan = MissionPlan::new(&layout).unwrap();
        assert_eq!(
            (
                plan.policy.num_nodes(),
                plan.policy.depth(),
                plan.policy.num_leaves()
            ),
            (9, 5, 3)
        );
        let root = plan.policy.root.unwrap();
        assert_eq!(
            plan.actions[root],
            MissionAction::Survey {
                scout: layout.robot_named("east").unwrap(),
                bay: layout.bay_named("t3").unwrap()
            }
        );
    }

    #[test]
    fn a_policy_from_json_must_solve_the_problem() {
        let layout = Layout::report();
        let planned = MissionPlan::new(&layout).unwrap();
        let text = planned.policy.to_json().to_string();
        let taken = MissionPlan::from_policy_json(&layout, "p.json", &text).unwrap();
        assert_eq!(taken.policy, planned.policy);
        // Crossing t2 at once: applicable in no designated world where nobody knows anything.
        let rash = Policy::chain(["cross_carrier_t2"]).to_json().to_string();
        let e = MissionPlan::from_policy_json(&layout, "rash.json", &rash).unwrap_err();
        assert_eq!(e.kind(), super::super::MissionErrorKind::Policy);
        assert!(
            e.to_string()
                .starts_with("rash.json: not a policy of the pass-through problem"),
            "{e}"
        );
        let alien = Policy::chain(["fly_carrier_t2"]).to_json().to_string();
        let e = MissionPlan::from_policy_json(&layout, "alien.json", &alien).unwrap_err();
        assert!(e.to_string().contains("fly_carrier_t2"), "{e}");
        let e = MissionPlan::from_policy_json(&layout, "x.json", "{").unwrap_err();
        assert!(e.to_string().contains("not JSON"), "{e}");
    }

    #[test]
    fn an_action_the_layout_does_not_have_is_refused_by_name() {
        let layout = Layout::report();
        let e = MissionAction::resolve("survey_north_t1", &layout).unwrap_err();
        assert!(
            e.to_string().contains("survey_north_t1") && e.to_string().contains("north"),
            "{e}"
        );
        let e = MissionAction::resolve("survey_west_t3", &layout).unwrap_err();
        assert!(e.to_string().contains("does not cover"), "{e}");
        let e = MissionAction::resolve("cross_west_t2", &layout).unwrap_err();
        assert!(e.to_string().contains("not the carrier"), "{e}");
        let e = MissionAction::resolve("fly_carrier", &layout).unwrap_err();
        assert!(e.to_string().contains("not an action"), "{e}");
    }
}
