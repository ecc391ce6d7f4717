//! The subcommands: each loads the task, does its one job, and prints its result.

use crate::exit::{Failure, Status};
use crate::load::{load, load_and_ground, load_source, load_source_by, read_input};
use crate::output::{noteln, outln, write_file};
use crate::progress::Reporter;
use crate::{Command, TaskFiles};
use del_core::{AtomFamily, Group, KnowledgeTable, TraceStep, Viewpoint};
use del_plan::ground_json::{self, JsonTask};
use del_plan::ground_task::GroundTask;
use del_plan::policy::Policy;
use del_plan::search::{
    relaxed_dead_end, strict_dead_end, Outcome, Planner, PlannerConfig, Semantics, Stats, Strategy,
};
use del_plan::validate::{
    validate_policy, validate_sequence, Step, VacuousStep, ValidateError, Validation,
};
use serde_json::{json, Value};
use std::path::Path;
use std::process::ExitCode;
use std::time::{Duration, Instant};

pub fn run(command: Command) -> Result<ExitCode, Failure> {
    match command {
        Command::Parse { files } => {
            let loaded = load(&files)?;
            let problem = loaded.task.task.problem.as_ref();
            outln!(
                "parsed domain {} and problem {}",
                loaded
                    .task
                    .task
                    .domain
                    .name
                    .as_ref()
                    .map_or("?", |n| n.text.as_str()),
                problem
                    .and_then(|p| p.name.as_ref())
                    .map_or("?", |n| n.text.as_str()),
            )?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Ground { files, json } => {
            let g = load_and_ground(&files)?;
            // Atoms are counted as plank counts them: every ground atom, facts included.
            let atoms: Vec<String> = g
                .vocab
                .atoms()
                .map(|p| plank_name(&g.vocab.atom_name(p).to_string()))
                .collect();
            let agents: Vec<&str> = g.vocab.agents().map(|a| g.vocab.agent_name(a)).collect();
            let actions: Vec<&str> = g.actions.iter().map(|a| a.name()).collect();
            if json {
                outln!(
                    "{}",
                    json!({
                        "domain": g.domain, "problem": g.problem,
                        "atoms": atoms.len(), "actions": actions.len(), "agents": agents.len(),
                        "facts": g.is_fact.iter().filter(|f| **f).count(),
                        "initial_worlds": g.initial.num_worlds(),
                        "atom_names": atoms, "action_names": actions, "agent_names": agents,
                    })
                )?;
            } else {
                outln!(
                    "{} / {}: {} atoms, {} actions, {} agents, {} initial worlds",
                    g.domain,
                    g.problem,
                    atoms.len(),
                    actions.len(),
                    agents.len(),
                    g.initial.num_worlds()
                )?;
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Export { files, output } => export(&files, &output),
        Command::Plan {
            source,
            strategy,
            lenient,
            json,
            dot,
            node_limit,
            time_limit,
            memory_limit,
            quiet,
            progress,
            progress_interval,
            threads,
            techniques,
        } => {
            // The time limit counts from here: loading, grounding and the initial
            // contraction are part of what it bounds.
            let start = Instant::now();
            let strategy =
                Strategy::from_name(&strategy).ok_or_else(|| Failure::usage("unknown strategy"))?;
            let mut config = techniques.apply(
                PlannerConfig::new()
                    .with_semantics(semantics(lenient))
                    .with_clock_start(start),
            );
            if let Some(n) = node_limit {
                config = config.with_node_limit(n);
            }
            if let Some(seconds) = time_limit {
                let limit = Duration::try_from_secs_f64(seconds)
                    .map_err(|e| Failure::usage(format!("--time-limit: {e}")))?;
                config = config.with_time_limit(limit);
            }
            if let Some(bytes) = memory_limit {
                config = config.with_memory_limit(bytes);
            }
            if let Some(threads) = threads {
                config = config.with_threads(threads as usize);
            }
            let deadline = config
                .time_limit()
                .and_then(|limit| start.checked_add(limit));
            let task = match load_source_by(&source, deadline) {
                Ok(task) => task,
                Err(failure) if failure.status == Status::Stopped => {
                    return stopped_while_grounding(strategy, config, json, &failure);
                }
                Err(failure) => return Err(failure),
            };
            let every = match progress_interval {
                Some(seconds) => Duration::try_from_secs_f64(seconds)
                    .map_err(|e| Failure::usage(format!("--progress-interval: {e}")))?,
                None => Duration::from_secs(1),
            };
            let reporter = Reporter::start(strategy.name(), quiet, progress, every);
            plan(&task, strategy, config, reporter, json, dot.as_deref())
        }
        Command::Validate {
            source,
            actions,
            policy,
            lenient,
            json,
        } => {
            let task = load_source(&source)?;
            let verdict = match policy {
                Some(path) => {
                    let text = read_input(&path)?;
                    let policy =
                        Policy::from_json(&text).map_err(|e| format!("{}: {e}", path.display()))?;
                    validate_policy(&task, &policy, semantics(lenient))
                }
                None => {
                    let steps: Vec<Step> = actions.iter().map(|a| Step::parse(a)).collect();
                    validate_sequence(&task, &steps, semantics(lenient))
                }
            }
            .map_err(|e| validate_error(&e))?;
            print_validation(&verdict, json)?;
            Ok(if verdict.valid {
                Status::Success
            } else {
                Status::Negative
            }
            .into())
        }
        Command::Audit {
            dirs,
            libraries,
            json,
            node_limit,
            time_limit,
        } => crate::audit::run(&crate::audit::AuditRequest {
            dirs,
            libraries,
            node_limit,
            time_limit,
            json,
        }),
        Command::Trace {
            files,
            actions,
            family,
            groups,
            json,
        } => {
            let task: GroundTask = load_and_ground(&files)?.into();
            trace(&task, &actions, &family, &groups, json)
        }
        Command::Generate {
            family:
                crate::Family::PassThrough {
                    bays,
                    scouts,
                    carriers,
                    private,
                    open,
                    output,
                },
        } => {
            let family =
                crate::generate::pass_through::Family::new(bays, scouts, carriers, private, open)
                    .map_err(|e| Failure::usage(e.to_string()))?;
            crate::generate::pass_through(&family, &output)
        }
    }
}

/// `delkit export`: grounds the task and writes it into `dir`, atomically.
fn export(files: &TaskFiles, dir: &Path) -> Result<ExitCode, Failure> {
    crate::output::require_directory(dir)?;
    let grounding = load_and_ground(files)?;
    let document = ground_json::export(&JsonTask::from(grounding)).map_err(|e| e.to_string())?;
    let mut text = serde_json::to_string_pretty(&document).map_err(|e| e.to_string())?;
    text.push('\n');
    let target = dir.join(export_file_name(files));
    // Written beside the target and renamed over it, so that the file appears whole or not
    // at all.
    let temporary = dir.join(format!(
        ".{}.{}.tmp",
        export_file_name(files),
        std::process::id()
    ));
    let written =
        std::fs::write(&temporary, text).and_then(|()| std::fs::rename(&temporary, &target));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&temporary);
        return Err(Failure::write(&target.display().to_string(), &e));
    }
    outln!("{}", target.display())?;
    Ok(ExitCode::SUCCESS)
}

/// plank's name for the export of a problem: `<domain directory>__<problem>.json`, with the
/// problem's path below `<domain directory>/instances/` joined by `_`, or its bare name when
/// the problem is elsewhere.
fn export_file_name(files: &TaskFiles) -> String {
    let stem = |p: &Path| {
        p.file_stem().map_or_else(
            || "problem".to_string(),
            |s| s.to_string_lossy().into_owned(),
        )
    };
    let domain_dir = files.domain.parent().filter(|d| !d.as_os_str().is_empty());
    let below_instances = domain_dir.and_then(|d| {
        let instances = std::path::absolute(d.join("instances")).ok()?;
        let problem = std::path::absolute(&files.problem).ok()?;
        let relative = problem.strip_prefix(instances).ok()?;
        let mut parts: Vec<String> = relative
            .parent()
            .into_iter()
            .flat_map(|p| p.iter())
            .map(|c| c.to_string_lossy().into_owned())
            .collect();
        parts.push(stem(relative));
        let name = std::path::absolute(d)
            .ok()?
            .file_name()?
            .to_string_lossy()
            .into_owned();
        Some(format!("{name}__{}.json", parts.join("_")))
    });
    below_instances.unwrap_or_else(|| format!("{}.json", stem(&files.problem)))
}

fn semantics(lenient: bool) -> Semantics {
    if lenient {
        Semantics::Lenient
    } else {
        Semantics::Strict
    }
}

/// plank writes ground atoms as `pred_arg1_arg2`.
fn plank_name(atom: &str) -> String {
    atom.replace(", ", "_").replace('(', "_").replace(')', "")
}

fn validate_error(e: &ValidateError) -> Failure {
    Failure::input(format!("the plan does not belong to the problem: {e}"))
}

fn stats_json(stats: &Stats, policy: Option<&Policy>) -> Value {
    let (nodes, depth, leaves) =
        policy.map_or((0, 0, 0), |p| (p.num_nodes(), p.depth(), p.num_leaves()));
    json!({
        "nodes": nodes, "depth": depth, "leaves": leaves,
        "expansions": stats.expansions, "generations": stats.generations,
        "states": stats.states, "millis": stats.millis,
    })
}

/// The states a lenient search may visit to tell a strict `unsolvable` what plain DEL would
/// have accepted: enough for the corpus's small tasks, cheap for every task.
const LENIENT_PROBE_STATES: usize = 50_000;

/// `delkit plan`: searches, prints the plan (or what was proved, or the limit that stopped
/// the search) and exits 0, 1 or 3.
fn plan(
    task: &GroundTask,
    strategy: Strategy,
    config: PlannerConfig,
    reporter: Reporter,
    as_json: bool,
    dot: Option<&Path>,
) -> Result<ExitCode, Failure> {
    let planner = Planner::new(task, config).with_progress(reporter.progress());
    let searched = planner.policy(strategy);
    // The reporter clears its line before anything else is printed.
    reporter.stop();
    let (outcome, stats) = searched.map_err(|e| Failure::input(e.to_string()))?;
    let (status, reason, policy) = match &outcome {
        Outcome::Solved(policy) => (Status::Success, None, Some(policy)),
        Outcome::Unsolvable => (
            Status::Negative,
            Some(unsolvable_reason(task, strategy, config)),
            None,
        ),
        Outcome::Stopped(reason) => (Status::Stopped, Some(format!("stopped: {reason}")), None),
    };
    // A strict proof of unsolvability is worth more with what plain DEL would accept.
    let lenient = if status == Status::Negative && config.semantics() == Semantics::Strict {
        Some(lenient_probe(task, strategy, config)?)
    } else {
        None
    };
    if let Some(path) = dot {
        match policy {
            Some(policy) => write_file(path, &policy.to_dot())?,
            None => noteln!("delkit: no plan, so {} was not written", path.display()),
        }
    }
    if as_json {
        let mut report = json!({
            "status": status_name(status), "reason": reason, "solved": policy.is_some(),
            "strategy": strategy.name(), "semantics": config.semantics(),
            "policy": policy.map(Policy::to_json),
            "stats": stats_json(&stats, policy),
        });
        if let (Some(policy), true) = (policy, strategy.is_sequential()) {
            report["sequence"] = json!(branch_names(policy).first());
        }
        if let Outcome::Stopped(reason) = &outcome {
            report["limit"] = json!(reason.limit());
        }
        if let Some(probe) = &lenient {
            report["lenient"] = probe.to_json();
        }
        outln!("{report}")?;
    } else {
        let mut text = match (policy, &reason) {
            (Some(policy), _) => branch_names(policy)
                .iter()
                .map(|branch| branch.join(" "))
                .collect::<Vec<_>>()
                .join("\n"),
            (None, reason) => reason.clone().unwrap_or_default(),
        };
        if let Some(probe) = &lenient {
            text.push('\n');
            text.push_str(&probe.describe());
        }
        outln!("{text}")?;
        let (nodes, depth, leaves) =
            policy.map_or((0, 0, 0), |p| (p.num_nodes(), p.depth(), p.num_leaves()));
        noteln!(
            "{}: {nodes} nodes, depth {depth}, {leaves} leaves; {} expansions, {} generations, {} states, {} ms",
            strategy.name(),
            stats.expansions,
            stats.generations,
            stats.states,
            stats.millis
        );
    }
    Ok(status.into())
}

/// What `plan` reports when the time limit passed before the task was ground.
fn stopped_while_grounding(
    strategy: Strategy,
    config: PlannerConfig,
    as_json: bool,
    failure: &Failure,
) -> Result<ExitCode, Failure> {
    let limit = config.time_limit().unwrap_or_default();
    let reason = format!(
        "stopped: time limit of {} ms reached while grounding",
        limit.as_millis()
    );
    if let Some(message) = &failure.message {
        noteln!("delkit: {message}");
    }
    if as_json {
        let report = json!({
            "status": "stopped", "reason": reason, "solved": false, "limit": "time",
            "strategy": strategy.name(), "semantics": config.semantics(), "policy": null,
            "stats": stats_json(&Stats::default(), None),
        });
        outln!("{report}")?;
    } else {
        outln!("{reason}")?;
    }
    Ok(Status::Stopped.into())
}

/// JSON's `status`.
fn status_name(status: Status) -> &'static str {
    match status {
        Status::Success => "solved",
        Status::Negative => "unsolvable",
        _ => "stopped",
    }
}

/// Each root-to-leaf branch of a policy as `action` or `action:event` steps.
fn branch_names(policy: &Policy) -> Vec<Vec<String>> {
    policy
        .leaves_paths()
        .iter()
        .map(|path| path.iter().map(ToString::to_string).collect())
        .collect()
}

/// What an `Unsolvable` proves: no plan of the kind the strategy searches for.
fn unsolvable_reason(task: &GroundTask, strategy: Strategy, config: PlannerConfig) -> String {
    if config.semantics() == Semantics::Strict {
        if let Some(dead_end) = strict_dead_end(task) {
            let agent = task.vocab.agent_name(dead_end.agent);
            return format!(
                "unsolvable: the goal needs {agent}'s knowledge at the designated worlds, \
                 where {agent} considers no world possible, and no action can change that \
                 (--lenient accepts vacuous knowledge)"
            );
        }
    }
    if config.relaxation() {
        let refuted = relaxed_dead_end(
            &task.initial,
            task.actions.iter().map(|a| &**a),
            &task.goal,
            config.semantics(),
            !strategy.is_sequential(),
        );
        if let Some(proof) = refuted {
            let name = |w| task.initial.world_name(w).into_owned();
            let others: Vec<String> = proof
                .companions
                .iter()
                .filter(|&&w| w != proof.blocked)
                .map(|&w| name(w))
                .collect();
            let proved = "proved by the relaxation before any search; --no-relaxation \
                          searches instead";
            let world = name(proof.blocked);
            if strategy.is_sequential() {
                return format!(
                    "unsolvable: no action sequence reaches the goal: it cannot hold at the \
                     descendants of the designated world {world}, which a sequence keeps in one \
                     state with every other designated world ({proved}). A conditional policy \
                     may still exist (--strategy aostar)"
                );
            }
            let why = if others.is_empty() {
                "no action that can apply there makes it hold".to_owned()
            } else {
                format!("no event tells it apart from {}", others.join(", "))
            };
            return format!(
                "unsolvable: the goal cannot hold at the descendants of the designated world \
                 {world} ({why}): {proved}"
            );
        }
    }
    if strategy.is_sequential() {
        "unsolvable: no action sequence reaches the goal (every reachable state was searched); \
         a conditional policy may still exist (--strategy aostar)"
            .to_owned()
    } else {
        "unsolvable: no policy reaches the goal (every reachable state was searched)".to_owned()
    }
}

/// What a bounded lenient search found after a strict search proved there is no plan.
struct LenientProbe {
    outcome: Outcome<Policy>,
    /// The strict verdict on the lenient plan.
    verdict: Option<Validation>,
    states: usize,
}

/// Searches leniently with the same strategy, within [`LENIENT_PROBE_STATES`] states (and the
/// caller's limits), and validates a plan it finds strictly, to say which knowledge it needs.
fn lenient_probe(
    task: &GroundTask,
    strategy: Strategy,
    config: PlannerConfig,
) -> Result<LenientProbe, Failure> {
    let states = config
        .node_limit()
        .map_or(LENIENT_PROBE_STATES, |n| n.min(LENIENT_PROBE_STATES));
    let probe = config
        .with_semantics(Semantics::Lenient)
        .with_node_limit(states);
    let (outcome, _) = Planner::new(task, probe)
        .policy(strategy)
        .map_err(|e| Failure::input(e.to_string()))?;
    let verdict = match &outcome {
        Outcome::Solved(policy) => {
            Some(validate_policy(task, policy, Semantics::Strict).map_err(|e| validate_error(&e))?)
        }
        _ => None,
    };
    Ok(LenientProbe {
        outcome,
        verdict,
        states,
    })
}

impl LenientProbe {
    fn describe(&self) -> String {
        match (&self.outcome, &self.verdict) {
            (Outcome::Solved(policy), Some(verdict)) => {
                let plan = branch_names(policy)
                    .iter()
                    .map(|b| b.join(" "))
                    .collect::<Vec<_>>()
                    .join(" | ");
                let mut lines = vec![format!(
                    "a lenient plan exists (--lenient): {plan}; strictly, {}",
                    verdict.reason
                )];
                lines.extend(needs(verdict).iter().map(|n| format!("  needs {n}")));
                lines.join("\n")
            }
            (Outcome::Unsolvable, _) => "no lenient plan exists either".to_owned(),
            _ => format!(
                "a lenient search of up to {} states found no plan (--lenient searches further)",
                self.states
            ),
        }
    }

    fn to_json(&self) -> Value {
        let (status, policy) = match &self.outcome {
            Outcome::Solved(policy) => ("solved", Some(policy.to_json())),
            Outcome::Unsolvable => ("unsolvable", None),
            Outcome::Stopped(_) => ("stopped", None),
        };
        json!({
            "status": status, "policy": policy, "max_states": self.states,
            "strict": self.verdict,
        })
    }
}

/// The unfounded knowledge a plan needs, one line per (agent, step).
fn needs(verdict: &Validation) -> Vec<String> {
    // The validator numbers the goal as the step after the last action.
    let at = |v: &VacuousStep| {
        if v.action == "goal" {
            format!("the goal, after step {}", v.step - 1)
        } else {
            format!("step {} ({})", v.step, v.action)
        }
    };
    let vacuous = verdict.vacuous.iter().map(|v| {
        format!(
            "{}'s knowledge at {}, where {} considers no world possible (vacuous)",
            v.agent,
            at(v),
            v.agent
        )
    });
    let false_beliefs = verdict
        .false_beliefs
        .iter()
        .map(|v| format!("{}'s knowledge at {}, which is false there", v.agent, at(v)));
    vacuous.chain(false_beliefs).collect()
}

fn print_validation(verdict: &Validation, as_json: bool) -> Result<(), Failure> {
    if as_json {
        outln!("{}", serde_json::to_value(verdict).unwrap_or(Value::Null))?;
    } else {
        outln!("{}", verdict.valid)?;
        outln!("{}", verdict.reason)?;
        for v in &verdict.vacuous {
            outln!(
                "vacuous: step {} ({}): {} considers no world possible at {}",
                v.step,
                v.action,
                v.agent,
                v.worlds.join(", ")
            )?;
        }
        for v in &verdict.false_beliefs {
            outln!(
                "false belief: step {} ({}): {} knows something false at {}",
                v.step,
                v.action,
                v.agent,
                v.worlds.join(", ")
            )?;
        }
    }
    Ok(())
}

fn trace(
    task: &GroundTask,
    actions: &[String],
    family: &str,
    groups: &[String],
    as_json: bool,
) -> Result<ExitCode, Failure> {
    let vocab = &task.vocab;
    let family_atoms = if family.contains('(') {
        AtomFamily::parse(family).map_err(|e| format!("--family {family}: {e}"))?
    } else {
        let arity = vocab
            .atoms()
            .map(|p| vocab.atom_name(p))
            .find(|a| a.predicate() == family)
            .map(|a| a.args().len())
            .ok_or_else(|| format!("--family {family}: no atom has that predicate"))?;
        AtomFamily::parse(&format!("{family}({})", vec!["?"; arity].join(", ")))
            .map_err(|e| format!("--family {family}: {e}"))?
    };
    if family_atoms.members(vocab).is_empty() {
        return Err(Failure::input(format!(
            "--family {family}: {}",
            empty_family(vocab, family)
        )));
    }
    let mut columns: Vec<(String, Viewpoint)> = vocab
        .agents()
        .map(|a| (vocab.agent_name(a).to_owned(), Viewpoint::Agent(a)))
        .collect();
    let num_agents = columns.len();
    for group in groups {
        let mut members = Vec::new();
        for name in group.split(',').map(str::trim) {
            members.push(
                vocab
                    .agent(name)
                    .ok_or_else(|| format!("--group {group}: unknown agent `{name}`"))?,
            );
        }
        columns.push((
            members
                .iter()
                .map(|&a| vocab.agent_name(a))
                .collect::<Vec<_>>()
                .join("+"),
            Viewpoint::Distributed(Group::of(members)),
        ));
    }
    let mut steps = Vec::with_capacity(actions.len());
    for (k, text) in actions.iter().enumerate() {
        let step = Step::parse(text);
        let index = task
            .action_index(&step.action)
            .ok_or_else(|| format!("step {}: unknown action `{}`", k + 1, step.action))?;
        let action = task.actions[index].as_ref();
        let outcome = match &step.event {
            None => None,
            Some(e) => Some(action.event_by_name(e).ok_or_else(|| {
                format!(
                    "step {}: `{e}` is not an event of action `{}`",
                    k + 1,
                    step.action
                )
            })?),
        };
        steps.push(TraceStep { action, outcome });
    }
    let table = KnowledgeTable::with_headers(family_atoms, columns);
    let (table, _) = del_core::trace(&task.initial, &steps, table).map_err(|e| e.to_string())?;
    if as_json {
        let rows: Vec<Value> = table
            .rows()
            .iter()
            .map(|row| {
                let (agents, groups) = row.values.split_at(num_agents);
                let named = |headers: &[String],
                             values: &[Vec<String>]|
                 -> serde_json::Map<String, Value> {
                    headers
                        .iter()
                        .cloned()
                        .zip(values.iter().map(|v| json!(v)))
                        .collect()
                };
                json!({
                    "after": row.after, "worlds": row.worlds, "designated": row.designated,
                    "agents": named(&table.headers()[..num_agents], agents),
                    "groups": named(&table.headers()[num_agents..], groups),
                })
            })
            .collect();
        outln!("{}", json!({ "rows": rows }))?;
    } else {
        crate::output::out(&table.to_string())?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Why a family pattern (already parsed) matches no atom of the task: the predicate, the
/// number of arguments, or the first argument no atom has in its place.
fn empty_family(vocab: &del_core::Vocabulary, pattern: &str) -> String {
    let (predicate, args) = match pattern.split_once('(') {
        Some((predicate, rest)) => (
            predicate.trim(),
            rest.trim_end()
                .trim_end_matches(')')
                .split(',')
                .map(str::trim)
                .filter(|a| !a.is_empty())
                .collect::<Vec<_>>(),
        ),
        None => (pattern.trim(), Vec::new()),
    };
    let atoms: Vec<&del_core::AtomName> = vocab
        .atoms()
        .map(|p| vocab.atom_name(p))
        .filter(|a| a.predicate() == predicate)
        .collect();
    let Some(first) = atoms.first() else {
        return format!("no atom has the predicate `{predicate}`");
    };
    if first.args().len() != args.len() {
        return format!(
            "`{predicate}` takes {} argument(s), the pattern gives {}",
            first.args().len(),
            args.len()
        );
    }
    for (k, arg) in args.iter().enumerate() {
        if *arg != "?" && !atoms.iter().any(|a| a.args()[k] == *arg) {
            return format!(
                "no `{predicate}` atom has `{arg}` as argument {} (`{arg}` is not an object \
                 of that type in this task)",
                k + 1
            );
        }
    }
    "no atom matches the pattern as a whole".to_owned()
}
