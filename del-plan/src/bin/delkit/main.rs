//! `delkit`: the command-line tool of del-plan, with plank's flags.
//!
//! ```text
//! delkit parse    -d DOMAIN -p PROBLEM [-l LIB...]
//! delkit ground   -d DOMAIN -p PROBLEM [-l LIB...] [--json]
//! delkit export   -d DOMAIN -p PROBLEM [-l LIB...] [-o DIR]
//! delkit plan     (-d DOMAIN -p PROBLEM [-l LIB...] | --ground-json FILE) [--strategy aostar|bfs|astar|greedy] [--lenient] [--plank-observability] [--json] [--dot FILE] [--node-limit N] [--time-limit S] [--memory-limit BYTES] [--threads N] [--no-relaxation] [--no-unsolvable-memo] [--symmetry | --no-symmetry] [--quiet | --progress]
//! delkit validate (-d DOMAIN -p PROBLEM [-l LIB...] | --ground-json FILE) (-a ACTION[:EVENT]... | --policy FILE) [--lenient] [--plank-observability] [--json]
//! delkit audit    [-l LIB...] [--json] [--node-limit N] [--time-limit S] DIR...
//! delkit trace    -d DOMAIN -p PROBLEM [-l LIB...] -a ACTION[:EVENT]... --family PRED [--group a,b]... [--json]
//! delkit generate pass-through --bays N --scouts S --carriers C [--private] [--open K] [-o DIR]
//! ```
//!
//! Every command that reads a task also takes the caps `--max-atoms`, `--max-actions`,
//! `--max-worlds`, `--max-edges` and `--max-input-bytes` (see
//! [`del_plan::epddl::ground::GroundConfig`]).
//!
//! `export` writes the ground task in plank's ground JSON format (see
//! [`del_plan::ground_json`]) into DIR (default `.`), named as plank names its exports:
//! `<domain directory>__<problem>.json`, where `<problem>` is the problem file's path below
//! the domain directory's `instances/` with `/` as `_` and no extension
//! (`Coin-in-the-Box__problem_1.json`, `Collaboration-through-Communication__cc_2_2_3_problem_1.json`),
//! or the problem file's name without extension when it is not below `instances/`. The file
//! is written to a temporary file in DIR and renamed, so it appears whole or not at all; its
//! path is printed. `plan` and `validate` take a task either from EPDDL files or, with
//! `--ground-json`, from such an export (plank's or delkit's); action names are then the
//! export's (`open_A`).
//!
//! Exit status (see [`exit`]): 0 solved, valid or done; 1 proved unsolvable or an invalid
//! plan; 2 bad usage (an output directory that does not exist included); 3 stopped by a
//! limit; 4 invalid input (a malformed specification, task, plan or policy, or one over a
//! cap); 5 an I/O error (a file that cannot be read, an output that cannot be written);
//! 141, silently, when standard output is closed early (a broken pipe). Messages go to
//! standard error; results to standard output.

mod audit;
mod commands;
mod exit;
mod generate;
mod load;
mod output;
mod progress;
mod techniques;

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// The caps on the size of a task (each refused task names the one it passed and its flag).
#[derive(Args, Debug, Clone, Copy, Default)]
struct Caps {
    /// The most ground atoms a task may have [default: 4194304].
    #[arg(long, value_name = "N")]
    max_atoms: Option<usize>,
    /// The most ground actions a task may have [default: 262144].
    #[arg(long, value_name = "N")]
    max_actions: Option<usize>,
    /// The most worlds an initial state may have [default: 1048576].
    #[arg(long, value_name = "N")]
    max_worlds: Option<usize>,
    /// The most edges the relations of an explicit initial state may have [default: 33554432].
    #[arg(long, value_name = "N")]
    max_edges: Option<usize>,
    /// The most bytes an input file may have [default: 16777216].
    #[arg(long, value_name = "N")]
    max_input_bytes: Option<usize>,
}

impl Caps {
    /// The grounding configuration with these caps.
    fn config(self) -> del_plan::epddl::ground::GroundConfig {
        let mut config = del_plan::epddl::ground::GroundConfig::new();
        if let Some(n) = self.max_atoms {
            config = config.with_max_atoms(n);
        }
        if let Some(n) = self.max_actions {
            config = config.with_max_actions(n);
        }
        if let Some(n) = self.max_worlds {
            config = config.with_max_worlds(n);
        }
        if let Some(n) = self.max_edges {
            config = config.with_max_edges(n);
        }
        if let Some(n) = self.max_input_bytes {
            config = config.with_max_input_bytes(n);
        }
        config
    }
}

/// The files of a planning task.
#[derive(Args, Debug)]
struct TaskFiles {
    /// The EPDDL domain file.
    #[arg(short = 'd', long = "domain")]
    domain: PathBuf,
    /// The EPDDL problem file.
    #[arg(short = 'p', long = "problem")]
    problem: PathBuf,
    /// Action-type library files, added to the built-in `basic` and `intermediate` (a file
    /// defining a library of the same name overrides it).
    #[arg(short = 'l', long = "library")]
    libraries: Vec<PathBuf>,
    /// Resolve an event parameter to the action's variable of the same name, as plank does,
    /// instead of by position (the two differ on Grapevine's `tell`).
    #[arg(long)]
    plank_scoping: bool,
    #[command(flatten)]
    caps: Caps,
}

/// Where `plan` and `validate` take their task from: EPDDL files or a ground JSON export.
#[derive(Args, Debug)]
struct TaskSource {
    /// The EPDDL domain file.
    #[arg(short = 'd', long = "domain", required_unless_present = "ground_json")]
    domain: Option<PathBuf>,
    /// The EPDDL problem file.
    #[arg(short = 'p', long = "problem", required_unless_present = "ground_json")]
    problem: Option<PathBuf>,
    /// Action-type library files, added to the built-in `basic` and `intermediate`.
    #[arg(short = 'l', long = "library")]
    libraries: Vec<PathBuf>,
    /// A ground task in plank's ground JSON format, instead of EPDDL files.
    #[arg(long = "ground-json", value_name = "FILE", conflicts_with_all = ["domain", "problem", "libraries"])]
    ground_json: Option<PathBuf>,
    /// Resolve event parameters as plank does (see `ground --help`).
    #[arg(long, conflicts_with = "ground_json")]
    plank_scoping: bool,
    /// Choose conditional observability as plank does: the type whose condition holds at
    /// every designated world, and the action type's first type when none does (by default
    /// an agent then observes world by world). With `--lenient` and `--plank-scoping`, this
    /// is plank's semantics.
    #[arg(long)]
    plank_observability: bool,
    #[command(flatten)]
    caps: Caps,
}

#[derive(Parser, Debug)]
#[command(
    name = "delkit",
    version,
    about = "Epistemic planning with EPDDL: parse, ground, export, plan, validate, trace."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Parse and type-check a domain and problem.
    Parse {
        #[command(flatten)]
        files: TaskFiles,
    },
    /// Ground a task and report its atoms, actions and agents.
    Ground {
        #[command(flatten)]
        files: TaskFiles,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Write the ground task in plank's ground JSON format.
    Export {
        #[command(flatten)]
        files: TaskFiles,
        /// The directory to write into.
        #[arg(short = 'o', long = "output", value_name = "DIR", default_value = ".")]
        output: PathBuf,
    },
    /// Search for a plan.
    Plan {
        #[command(flatten)]
        source: TaskSource,
        /// The search strategy.
        #[arg(long, default_value = "aostar", value_parser = ["aostar", "bfs", "astar", "greedy"])]
        strategy: String,
        /// Plain DEL semantics: accept knowledge that holds only vacuously.
        #[arg(long)]
        lenient: bool,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Write the policy as Graphviz DOT to this file.
        #[arg(long)]
        dot: Option<PathBuf>,
        /// Stop after this many distinct states (checked as each action's successors are
        /// built: at most one action's successors beyond it).
        #[arg(long)]
        node_limit: Option<usize>,
        /// Stop after this many seconds, counted from the start: loading and grounding count.
        #[arg(long)]
        time_limit: Option<f64>,
        /// Stop once the stored states take more than this many bytes (`K`, `M`, `G`
        /// suffixes: 512M).
        #[arg(long, value_name = "BYTES", value_parser = parse_bytes)]
        memory_limit: Option<usize>,
        /// No progress on standard error.
        #[arg(long, conflicts_with = "progress")]
        quiet: bool,
        /// Progress on standard error (once a second, after the first second) even when it
        /// is not a terminal.
        #[arg(long)]
        progress: bool,
        /// Seconds between progress reports, and before the first (default 1).
        #[arg(long, value_name = "SECONDS", hide = true)]
        progress_interval: Option<f64>,
        /// Threads for breadth-first search's expansions (default 1); the plan and the
        /// statistics do not depend on it.
        #[cfg_attr(
            not(feature = "parallel"),
            doc = "This delkit was built without the `parallel` feature: the search runs on one thread whatever N is."
        )]
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
        threads: Option<u32>,
        #[command(flatten)]
        techniques: techniques::Techniques,
    },
    /// Validate a sequence of actions or a policy.
    Validate {
        #[command(flatten)]
        source: TaskSource,
        /// The actions, in order (`action` or `action:event`).
        #[arg(short = 'a', long = "actions", num_args = 1.., conflicts_with = "policy")]
        actions: Vec<String>,
        /// A policy in the JSON form `delkit plan --json` prints (its `policy` field, or the
        /// whole output).
        #[arg(long)]
        policy: Option<PathBuf>,
        /// Plain DEL semantics.
        #[arg(long)]
        lenient: bool,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Audit whole corpora: for every domain and problem under the folders, the lenient BFS
    /// plan, its strict verdict, the unfounded knowledge it uses, whether a strict plan exists,
    /// the initial state's warnings and where plank's scoping grounds differently.
    Audit {
        /// Corpus folders (a folder of domain folders, each with a domain file and
        /// `instances/`), or domain folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Action-type library files for every problem (default: the `.epddl` files of a
        /// `libraries/` folder beside each folder given, as the corpus is laid out).
        #[arg(short = 'l', long = "library")]
        libraries: Vec<PathBuf>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Each search stops after this many distinct states.
        #[arg(long, default_value_t = 2_000_000)]
        node_limit: usize,
        /// Each search stops after this many seconds.
        #[arg(long, default_value_t = 60.0)]
        time_limit: f64,
    },
    /// The model after each step: |W|, |W_d| and what each agent and group considers possible.
    Trace {
        #[command(flatten)]
        files: TaskFiles,
        /// The actions, in order (`action` or `action:event`).
        #[arg(short = 'a', long = "actions", num_args = 1.., required = true)]
        actions: Vec<String>,
        /// The atom family: a predicate (`open`, every argument free) or a pattern (`open(?)`).
        #[arg(long)]
        family: String,
        /// A group whose distributed knowledge gets a column (`west,east`); repeatable.
        #[arg(long = "group")]
        groups: Vec<String>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Write the EPDDL domain and a problem of a benchmark family, for any EPDDL planner.
    Generate {
        #[command(subcommand)]
        family: Family,
    },
}

/// The families `delkit generate` writes.
#[derive(Subcommand, Debug)]
enum Family {
    /// The scaled pass-through problem (the report's instance: 3 bays, 2 scouts, 1 carrier):
    /// one bay of N open, S scouts each covering a bay of its own (the first t1, the last tN),
    /// C carriers. Writes `domain.epddl` (or `domain-private.epddl`) and
    /// `pass-through-bN-sS-cC[-private][-open-tK].epddl` and prints their paths.
    PassThrough {
        /// Bays t1..tN (at least 1).
        #[arg(long, value_name = "N")]
        bays: usize,
        /// Scouts s1..sS (1 to N).
        #[arg(long, value_name = "S")]
        scouts: usize,
        /// Carriers c1..cC (at least 1).
        #[arg(long, value_name = "C", default_value_t = 1)]
        carriers: usize,
        /// Exchanges as private announcements, bystanders oblivious (the report's Section 5).
        #[arg(long)]
        private: bool,
        /// The single-world problem in which bay K (1 to N) is open and everybody knows it,
        /// for sequential planners.
        #[arg(long, value_name = "K")]
        open: Option<usize>,
        /// The directory to write into.
        #[arg(short = 'o', long = "output", value_name = "DIR", default_value = ".")]
        output: PathBuf,
    },
}

/// Reads a byte count: digits, optionally followed by `K`, `M` or `G` (powers of 1024).
fn parse_bytes(text: &str) -> Result<usize, String> {
    let text = text.trim();
    let (digits, shift) = match text.char_indices().last() {
        Some((at, 'k' | 'K')) => (&text[..at], 10),
        Some((at, 'm' | 'M')) => (&text[..at], 20),
        Some((at, 'g' | 'G')) => (&text[..at], 30),
        _ => (text, 0),
    };
    let n: usize = digits
        .parse()
        .map_err(|_| format!("`{text}` is not a byte count (digits, then K, M or G)"))?;
    n.checked_mul(1 << shift)
        .ok_or_else(|| format!("`{text}` bytes is more than this machine can address"))
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            let _ = err.print();
            return ExitCode::from(if err.use_stderr() { 2 } else { 0 });
        }
    };
    match commands::run(cli.command) {
        Ok(code) => code,
        Err(failure) => {
            if let Some(message) = &failure.message {
                output::note(&format!("delkit: {message}"));
            }
            failure.status.into()
        }
    }
}
