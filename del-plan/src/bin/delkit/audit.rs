//! `delkit audit`: what strict semantics finds in a whole corpus. For every domain and problem
//! under the folders given (the corpus layout: a folder per domain with its domain file and an
//! `instances/` folder of problems), ground, plan with lenient BFS under a per-problem limit,
//! validate that plan strictly, name the agents whose empty relations or false knowledge it
//! uses and at which step, search for a strict plan under the same limit, and report the
//! initial state's warnings and where plank's event-parameter scoping grounds the task
//! differently. Bad input (a folder with no domain, a domain with no instances, a problem that
//! does not load) is one row that says so; the audit goes on.

use del_core::KripkeModel;
use del_plan::epddl::ground::{ground_with, GroundConfig, Grounding, Scoping};
use del_plan::epddl::{load_task, DiagnosticKind, Severity, SourceMap};
use del_plan::ground_task::GroundTask;
use del_plan::search::{Outcome, Planner, PlannerConfig, Semantics, Sequence, Stats};
use del_plan::validate::{validate_sequence, Step, Validation};
use serde::Serialize;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

/// What `delkit audit` was asked.
pub struct AuditRequest {
    /// The folders to audit: corpus roots (a folder of domain folders) or domain folders.
    pub dirs: Vec<PathBuf>,
    /// Action-type library files for every problem; when none is given, the `.epddl` files of
    /// a `libraries/` folder beside a corpus root are used, as the corpus is laid out.
    pub libraries: Vec<PathBuf>,
    /// The limits of each search.
    pub node_limit: usize,
    /// Likewise, in seconds.
    pub time_limit: f64,
    /// Print one JSON object instead of a table.
    pub json: bool,
}

/// One search's result, as the table and the JSON show it.
#[derive(Serialize, Clone, Debug)]
struct SearchResult {
    /// `solved`, `unsolvable` or `stopped`.
    result: &'static str,
    /// The plan, when solved.
    #[serde(skip_serializing_if = "Option::is_none")]
    plan: Option<Vec<String>>,
    /// Why a search stopped.
    #[serde(skip_serializing_if = "Option::is_none")]
    stopped: Option<String>,
    /// Distinct states met (0 when no search was needed).
    states: usize,
    /// Whether the result was inferred rather than searched (a strict plan exists when the
    /// lenient plan validates strictly, and is then as short).
    inferred: bool,
}

impl SearchResult {
    fn of(outcome: Outcome<Sequence>, stats: Stats) -> Self {
        let (result, plan, stopped) = match outcome {
            Outcome::Solved(seq) => ("solved", Some(seq.names), None),
            Outcome::Unsolvable => ("unsolvable", None, None),
            Outcome::Stopped(reason) => ("stopped", None, Some(reason.to_string())),
        };
        Self {
            result,
            plan,
            stopped,
            states: stats.states,
            inferred: false,
        }
    }

    fn cell(&self) -> String {
        match (&self.plan, self.result) {
            (Some(plan), _) if self.inferred => format!("{} (the lenient plan)", plan.len()),
            (Some(plan), _) => plan.len().to_string(),
            (None, "unsolvable") => format!("none ({} states)", self.states),
            _ => format!("stopped ({} states)", self.states),
        }
    }
}

/// Knowledge the lenient plan rests on that strict semantics refuses.
#[derive(Serialize, Clone, Debug)]
struct Unfounded {
    /// `vacuous` (the agent considers no world possible) or `false` (its knowledge is false).
    kind: &'static str,
    agent: String,
    /// The 1-based step; the goal is the step after the last action.
    step: usize,
    /// The action, or `goal`.
    at: String,
}

/// How plank's scoping of event parameters changes the task.
#[derive(Serialize, Clone, Debug)]
struct ScopingDifference {
    /// The ground actions whose event models differ between the two readings.
    actions: Vec<String>,
    /// Whether the lenient plan (found under delkit's reading) is valid, leniently, under
    /// plank's.
    plan_valid_under_plank_scoping: Option<bool>,
}

/// One row of the audit.
#[derive(Serialize, Clone, Debug)]
struct Row {
    /// The domain folder.
    domain: String,
    /// The problem file, relative to the domain folder (empty for a row about the folder).
    problem: String,
    /// Why the row could not be audited (bad input).
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    lenient: Option<SearchResult>,
    /// Whether the lenient plan is valid in strict semantics, and why not.
    #[serde(skip_serializing_if = "Option::is_none")]
    strict_valid: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    strict_reason: Option<String>,
    unfounded: Vec<Unfounded>,
    #[serde(skip_serializing_if = "Option::is_none")]
    strict: Option<SearchResult>,
    /// The initial state's warnings: agents with an empty relation there, and suspicious
    /// `:relations`.
    initial_warnings: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    plank_scoping: Option<ScopingDifference>,
}

impl Row {
    fn bad(domain: &str, problem: &str, error: impl Into<String>) -> Self {
        Row {
            error: Some(error.into()),
            ..Row::new(domain, problem)
        }
    }

    fn new(domain: &str, problem: &str) -> Self {
        Row {
            domain: domain.to_owned(),
            problem: problem.to_owned(),
            error: None,
            lenient: None,
            strict_valid: None,
            strict_reason: None,
            unfounded: Vec::new(),
            strict: None,
            initial_warnings: Vec::new(),
            plank_scoping: None,
        }
    }
}

pub fn run(request: &AuditRequest) -> Result<ExitCode, crate::exit::Failure> {
    let limits = Limits {
        node_limit: request.node_limit,
        time_limit: Duration::try_from_secs_f64(request.time_limit)
            .map_err(|e| crate::exit::Failure::usage(format!("--time-limit: {e}")))?,
    };
    let mut rows = Vec::new();
    for dir in &request.dirs {
        if !dir.is_dir() {
            rows.push(Row::bad(&dir.display().to_string(), "", "not a folder"));
            continue;
        }
        let libraries = if request.libraries.is_empty() {
            libraries_beside(dir)
        } else {
            request.libraries.clone()
        };
        for domain_dir in domain_folders(dir) {
            audit_domain(&domain_dir, &libraries, limits, &mut rows);
        }
    }
    // Through `output`, so that a closed pipe or a full disk ends as every subcommand's does.
    if request.json {
        crate::output::outln!("{}", json!({ "rows": rows }))?;
    } else {
        crate::output::out(&table(&rows))?;
    }
    Ok(ExitCode::SUCCESS)
}

#[derive(Copy, Clone)]
struct Limits {
    node_limit: usize,
    time_limit: Duration,
}

/// The `.epddl` files of a `libraries/` folder beside `dir` (the corpus keeps `domains/` and
/// `libraries/` side by side), sorted.
fn libraries_beside(dir: &Path) -> Vec<PathBuf> {
    let Some(parent) = dir.parent() else {
        return Vec::new();
    };
    epddl_files(&parent.join("libraries"))
}

/// The `.epddl` files directly in `dir`, sorted.
fn epddl_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "epddl"))
        .collect();
    files.sort();
    files
}

/// `dir` itself when it is a domain folder (it has `instances/` or `.epddl` files), else its
/// subfolders, sorted.
fn domain_folders(dir: &Path) -> Vec<PathBuf> {
    if dir.join("instances").is_dir() || !epddl_files(dir).is_empty() {
        return vec![dir.to_path_buf()];
    }
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    dirs
}

/// Every problem file below `instances/`, sorted by path.
fn problems(instances: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack = vec![instances.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "epddl") {
                found.push(path);
            }
        }
    }
    found.sort();
    found
}

fn audit_domain(dir: &Path, libraries: &[PathBuf], limits: Limits, rows: &mut Vec<Row>) {
    let name = dir.file_name().map_or_else(
        || dir.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    // The domain file is the one `.epddl` file beside `instances/` that defines a domain.
    let domains: Vec<PathBuf> = epddl_files(dir)
        .into_iter()
        .filter(|p| {
            std::fs::read_to_string(p).is_ok_and(|text| {
                text.split_whitespace()
                    .collect::<String>()
                    .contains("(define(domain")
            })
        })
        .collect();
    let domain = match domains.as_slice() {
        [] => {
            return rows.push(Row::bad(
                &name,
                "",
                "no domain file (a .epddl file that defines a domain)",
            ))
        }
        [one] => one.clone(),
        many => {
            let names: Vec<String> = many
                .iter()
                .map(|p| {
                    p.file_name()
                        .unwrap_or_default()
                        .to_string_lossy()
                        .into_owned()
                })
                .collect();
            return rows.push(Row::bad(
                &name,
                "",
                format!("more than one domain file: {}", names.join(", ")),
            ));
        }
    };
    let instances = dir.join("instances");
    let problems = problems(&instances);
    if problems.is_empty() {
        return rows.push(Row::bad(
            &name,
            "",
            "no instances (no .epddl file below instances/)",
        ));
    }
    for problem in problems {
        let relative = problem
            .strip_prefix(&instances)
            .unwrap_or(&problem)
            .display()
            .to_string();
        rows.push(audit_problem(
            &name, &relative, &domain, &problem, libraries, limits,
        ));
    }
}

/// A grounded task and the warnings its loading gave about the initial state.
struct Loaded {
    grounding: Grounding,
    plank_scoping: Option<Grounding>,
    warnings: Vec<String>,
}

fn load(domain: &Path, problem: &Path, libraries: &[PathBuf]) -> Result<Loaded, String> {
    let mut sources = SourceMap::new();
    let read = |sources: &mut SourceMap, path: &Path| {
        sources
            .load(path)
            .map_err(|e| format!("{}: {e}", path.display()))
    };
    let d = read(&mut sources, domain)?;
    let p = read(&mut sources, problem)?;
    let mut libs = Vec::new();
    for path in libraries {
        libs.push(read(&mut sources, path)?);
    }
    let (task, diagnostics) = load_task(&mut sources, d, Some(p), &libs);
    if let Some(error) = diagnostics.iter().find(|d| d.severity() == Severity::Error) {
        return Err(error.display(&sources).to_string());
    }
    let Some(task) = task.filter(|t| !t.checked.has_errors()) else {
        return Err("the specification has errors".to_owned());
    };
    let warnings = diagnostics
        .iter()
        .filter(|d| d.kind() == DiagnosticKind::SuspiciousRelation)
        .map(|d| d.message().to_owned())
        .collect();
    let ground = |scoping| {
        ground_with(&task, GroundConfig::new().with_scoping(scoping))
            .map_err(|d| d.display(&sources).to_string())
    };
    let grounding = ground(Scoping::Lexical)?;
    Ok(Loaded {
        plank_scoping: ground(Scoping::Plank).ok(),
        grounding,
        warnings,
    })
}

fn audit_problem(
    domain_name: &str,
    problem_name: &str,
    domain: &Path,
    problem: &Path,
    libraries: &[PathBuf],
    limits: Limits,
) -> Row {
    let loaded = match load(domain, problem, libraries) {
        Ok(loaded) => loaded,
        Err(error) => {
            let first = error.lines().next().unwrap_or("").to_owned();
            return Row::bad(domain_name, problem_name, format!("does not load: {first}"));
        }
    };
    let mut row = Row::new(domain_name, problem_name);
    row.initial_warnings = loaded.warnings;
    row.initial_warnings
        .extend(empty_relations(&loaded.grounding.initial));
    let differing: Vec<String> = loaded
        .plank_scoping
        .as_ref()
        .map(|plank| {
            loaded
                .grounding
                .actions
                .iter()
                .zip(&plank.actions)
                .filter(|(ours, theirs)| ours != theirs)
                .map(|(ours, _)| ours.name().to_owned())
                .collect()
        })
        .unwrap_or_default();
    let plank_task: Option<GroundTask> = loaded.plank_scoping.map(Into::into);
    let task: GroundTask = loaded.grounding.into();
    let search = |semantics: Semantics| {
        // The audit counts the states of the plain state space (what other planners'
        // counts compare with), so it searches without symmetry reduction.
        let config = PlannerConfig::new()
            .with_semantics(semantics)
            .with_symmetry(false)
            .with_node_limit(limits.node_limit)
            .with_time_limit(limits.time_limit);
        Planner::new(&task, config).bfs()
    };
    let lenient = match search(Semantics::Lenient) {
        Ok((outcome, stats)) => SearchResult::of(outcome, stats),
        Err(e) => return Row::bad(domain_name, problem_name, format!("does not plan: {e}")),
    };
    if let Some(plan) = &lenient.plan {
        let steps: Vec<Step> = plan.iter().map(|a| Step::parse(a)).collect();
        match (
            validate_sequence(&task, &steps, Semantics::Strict),
            validate_sequence(&task, &steps, Semantics::Lenient),
        ) {
            (Ok(strict), Ok(lenient_replay)) => {
                row.strict_valid = Some(strict.valid);
                if !strict.valid {
                    row.strict_reason = Some(strict.reason.clone());
                }
                row.unfounded = unfounded(&lenient_replay);
            }
            (Err(e), _) | (_, Err(e)) => row.strict_reason = Some(e.to_string()),
        }
        if !differing.is_empty() {
            row.plank_scoping = Some(ScopingDifference {
                actions: differing.clone(),
                plan_valid_under_plank_scoping: plank_task.as_ref().and_then(|t| {
                    validate_sequence(t, &steps, Semantics::Lenient)
                        .ok()
                        .map(|v| v.valid)
                }),
            });
        }
    } else if !differing.is_empty() {
        row.plank_scoping = Some(ScopingDifference {
            actions: differing,
            plan_valid_under_plank_scoping: None,
        });
    }
    // Every strict plan is a lenient one, so a lenient plan that validates strictly is also a
    // shortest strict plan: no second search is needed.
    row.strict = Some(if row.strict_valid == Some(true) {
        SearchResult {
            inferred: true,
            states: 0,
            ..lenient.clone()
        }
    } else {
        match search(Semantics::Strict) {
            Ok((outcome, stats)) => SearchResult::of(outcome, stats),
            Err(e) => return Row::bad(domain_name, problem_name, format!("does not plan: {e}")),
        }
    });
    row.lenient = Some(lenient);
    row
}

/// The agents that consider no world possible at a world of the initial state.
fn empty_relations(initial: &KripkeModel) -> Vec<String> {
    let vocab = initial.vocab();
    // A relation stored by its classes is an equivalence: nothing to audit (and Tiger's
    // finitary S5 theory would make walking its edges costly).
    if vocab
        .agents()
        .all(|a| initial.relation(a).classes().is_some())
    {
        return Vec::new();
    }
    let mut by_agent: Vec<(String, Vec<String>)> = Vec::new();
    for empty in initial.vacuity_audit() {
        let agent = vocab.agent_name(empty.agent).to_owned();
        let world = initial.world_name(empty.world).into_owned();
        match by_agent.iter_mut().find(|(a, _)| *a == agent) {
            Some((_, worlds)) => worlds.push(world),
            None => by_agent.push((agent, vec![world])),
        }
    }
    by_agent
        .into_iter()
        .map(|(agent, worlds)| {
            format!(
                "{agent} considers no world possible at {} in the initial state",
                worlds.join(", ")
            )
        })
        .collect()
}

fn unfounded(replay: &Validation) -> Vec<Unfounded> {
    let mut out = Vec::new();
    for (kind, list) in [
        ("vacuous", &replay.vacuous),
        ("false", &replay.false_beliefs),
    ] {
        for v in list {
            out.push(Unfounded {
                kind,
                agent: v.agent.clone(),
                step: v.step,
                at: v.action.clone(),
            });
        }
    }
    out.sort_by(|a, b| (a.step, &a.agent, a.kind).cmp(&(b.step, &b.agent, b.kind)));
    out
}

/// `B vacuous at 5, goal; C false at goal`: each agent and kind with its steps.
fn unfounded_cell(list: &[Unfounded]) -> String {
    let mut groups: Vec<(&str, &str, Vec<String>)> = Vec::new();
    for u in list {
        let step = if u.at == "goal" {
            "goal".to_owned()
        } else {
            u.step.to_string()
        };
        match groups
            .iter_mut()
            .find(|(agent, kind, _)| *agent == u.agent && *kind == u.kind)
        {
            Some((_, _, steps)) => {
                if !steps.contains(&step) {
                    steps.push(step);
                }
            }
            None => groups.push((&u.agent, u.kind, vec![step])),
        }
    }
    if groups.is_empty() {
        return "-".to_owned();
    }
    groups
        .iter()
        .map(|(agent, kind, steps)| format!("{agent} {kind} at {}", steps.join(", ")))
        .collect::<Vec<_>>()
        .join("; ")
}

fn table(rows: &[Row]) -> String {
    let header = [
        "problem",
        "lenient",
        "strict verdict",
        "unfounded knowledge",
        "strict plan",
        "initial warnings",
        "plank scoping",
    ];
    let mut cells: Vec<Vec<String>> = Vec::new();
    let mut notes: Vec<String> = Vec::new();
    for row in rows {
        let name = if row.problem.is_empty() {
            row.domain.clone()
        } else {
            format!("{}/{}", row.domain, row.problem)
        };
        if let Some(error) = &row.error {
            cells.push(vec![name, error.clone()]);
            continue;
        }
        let lenient = row
            .lenient
            .as_ref()
            .map_or("-".to_owned(), SearchResult::cell);
        let verdict = match row.strict_valid {
            Some(true) => "valid",
            Some(false) => "invalid",
            None => "-",
        };
        let scoping = row.plank_scoping.as_ref().map_or("-".to_owned(), |s| {
            let plan = match s.plan_valid_under_plank_scoping {
                Some(true) => "; plan still valid",
                Some(false) => "; plan invalid there",
                None => "",
            };
            format!("{} action(s) differ{plan}", s.actions.len())
        });
        let warnings = if row.initial_warnings.is_empty() {
            "-".to_owned()
        } else {
            row.initial_warnings.len().to_string()
        };
        for w in &row.initial_warnings {
            notes.push(format!("{name}: {w}"));
        }
        cells.push(vec![
            name,
            lenient,
            verdict.to_owned(),
            unfounded_cell(&row.unfounded),
            row.strict
                .as_ref()
                .map_or("-".to_owned(), SearchResult::cell),
            warnings,
            scoping,
        ]);
    }
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in &cells {
        // A row of bad input spans the table after its name: it does not widen the columns.
        if row.len() == header.len() {
            for (w, cell) in widths.iter_mut().zip(row) {
                *w = (*w).max(cell.chars().count());
            }
        }
    }
    widths[0] = cells
        .iter()
        .map(|r| r[0].chars().count())
        .chain([widths[0]])
        .max()
        .unwrap_or(0);
    let line = |row: &[String]| {
        let mut text = String::new();
        for (i, cell) in row.iter().enumerate() {
            if i + 1 == row.len() {
                text.push_str(cell);
            } else {
                text.push_str(&format!("{cell:<width$}  ", width = widths[i]));
            }
        }
        text.trim_end().to_owned() + "\n"
    };
    let mut out = line(&header.map(str::to_owned));
    out.push_str(&line(
        &widths.iter().map(|&w| "-".repeat(w)).collect::<Vec<_>>(),
    ));
    for row in &cells {
        out.push_str(&line(row));
    }
    if !notes.is_empty() {
        out.push('\n');
        for note in notes {
            out.push_str(&note);
            out.push('\n');
        }
    }
    out
}
