//! The `delkit` command line: exit status 0 on success, 1 for an invalid plan, 2 for bad
//! usage, 4 for invalid input, 5 for a file that cannot be read; JSON outputs with the
//! documented keys; messages on stderr.

use serde_json::Value;
use std::path::Path;
use std::process::Output;

mod common;
use common::{corpus, delkit, pass_through};

fn with_task(command: &str, domain: &Path, problem: &Path, rest: &[&str]) -> Output {
    let (d, p) = (domain.to_str().unwrap(), problem.to_str().unwrap());
    let mut args = vec![command, "-d", d, "-p", p];
    args.extend_from_slice(rest);
    delkit(&args)
}

fn json(output: &Output) -> Value {
    serde_json::from_slice(&output.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&output.stdout)))
}

#[test]
fn ground_json_reports_the_reports_counts() {
    let out = with_task(
        "ground",
        &pass_through("domain.epddl"),
        &pass_through("problem.epddl"),
        &["--json"],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json(&out);
    assert_eq!(
        (
            v["atoms"].as_u64(),
            v["actions"].as_u64(),
            v["agents"].as_u64()
        ),
        (Some(16), Some(72), Some(3))
    );
    assert_eq!(v["atom_names"].as_array().unwrap().len(), 16);
    assert_eq!(
        v["agent_names"],
        serde_json::json!(["carrier", "east", "west"])
    );
    assert!(v["action_names"]
        .as_array()
        .unwrap()
        .iter()
        .any(|a| a == "share-shut_east_carrier_t3"));
}

#[test]
fn ground_counts_atoms_as_plank_does_facts_included() {
    let library = corpus("libraries/intermediate.epddl");
    let out = with_task(
        "ground",
        &corpus("domains/Selective-Communication/sc.epddl"),
        &corpus("domains/Selective-Communication/instances/problem_1.epddl"),
        &["-l", library.to_str().unwrap(), "--json"],
    );
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    assert_eq!(
        (
            v["atoms"].as_u64(),
            v["actions"].as_u64(),
            v["agents"].as_u64()
        ),
        (Some(104), Some(20), Some(5))
    );
    assert_eq!(v["facts"], 48);
    // The corpus problem leaves agent B without a relation: the CLI says so.
    assert!(String::from_utf8_lossy(&out.stderr).contains("B considers no world possible"));
}

#[test]
fn plan_json_is_figure_1() {
    let out = with_task(
        "plan",
        &pass_through("domain.epddl"),
        &pass_through("problem.epddl"),
        &["--json"],
    );
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    assert_eq!(v["solved"], true);
    assert_eq!(v["strategy"], "aostar");
    let stats = &v["stats"];
    assert_eq!(
        (
            stats["nodes"].as_u64(),
            stats["depth"].as_u64(),
            stats["leaves"].as_u64()
        ),
        (Some(9), Some(5), Some(3))
    );
    for key in ["expansions", "generations", "millis"] {
        assert!(stats[key].is_u64(), "{key}");
    }
}

#[test]
fn sequential_plan_on_the_corpus() {
    let out = with_task(
        "plan",
        &corpus("domains/Coin-in-the-Box/cb.epddl"),
        &corpus("domains/Coin-in-the-Box/instances/problem_4.epddl"),
        &["--strategy", "bfs", "--lenient", "--json"],
    );
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    assert_eq!(v["stats"]["depth"], 6, "{v}");
    assert_eq!(v["status"], "solved");
    assert_eq!(v["sequence"].as_array().unwrap().len(), 6);
    // The sequence is also a policy: a chain of six nodes.
    assert_eq!(v["policy"]["nodes"].as_array().unwrap().len(), 6);
}

#[test]
fn validate_refuses_the_section_5_exploit_in_strict_mode_only() {
    let (d, p) = (
        pass_through("domain-private.epddl"),
        pass_through("problem-private.epddl"),
    );
    let plan = [
        "survey_east_t3:e-shut",
        "share-shut_east_west_t3",
        "share-shut_west_carrier_t3",
        "cross_carrier_t1",
    ];
    let mut args = vec!["-a"];
    args.extend_from_slice(&plan);
    args.push("--json");
    let strict = with_task("validate", &d, &p, &args);
    assert_eq!(strict.status.code(), Some(1));
    let v = json(&strict);
    assert_eq!(v["valid"], false);
    assert_eq!(v["vacuous"][0]["step"], 4);
    assert_eq!(v["vacuous"][0]["agent"], "carrier");
    assert_eq!(v["vacuous"][0]["action"], "cross_carrier_t1");
    args.push("--lenient");
    let lenient = with_task("validate", &d, &p, &args);
    assert_eq!(lenient.status.code(), Some(0));
    assert_eq!(json(&lenient)["valid"], true);
    // Plain output: `true`/`false` first, then the reason, as plank prints it.
    let plain = with_task(
        "validate",
        &d,
        &p,
        &[
            "-a",
            "survey_east_t3:e-shut",
            "share-shut_east_west_t3",
            "share-shut_west_carrier_t3",
            "cross_carrier_t1",
        ],
    );
    let text = String::from_utf8_lossy(&plain.stdout);
    assert!(
        text.starts_with("false\n") && text.contains("carrier"),
        "{text}"
    );
}

#[test]
fn trace_json_is_table_2() {
    let out = with_task(
        "trace",
        &pass_through("domain.epddl"),
        &pass_through("problem.epddl"),
        &[
            "-a",
            "survey_east_t3:e-shut",
            "share-shut_east_carrier_t3",
            "survey_west_t1:e-shut",
            "share-shut_west_carrier_t1",
            "cross_carrier_t2",
            "--family",
            "open",
            "--group",
            "west,east",
            "--json",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = json(&out)["rows"].as_array().unwrap().clone();
    let summary: Vec<(u64, u64, Value, Value, Value, Value)> = rows
        .iter()
        .map(|r| {
            (
                r["worlds"].as_u64().unwrap(),
                r["designated"].as_u64().unwrap(),
                r["agents"]["west"].clone(),
                r["agents"]["east"].clone(),
                r["agents"]["carrier"].clone(),
                r["groups"]["west+east"].clone(),
            )
        })
        .collect();
    let s = |v: &[&str]| serde_json::json!(v);
    let all = s(&["t1", "t2", "t3"]);
    assert_eq!(
        summary[0],
        (3, 3, all.clone(), all.clone(), all.clone(), all.clone())
    );
    assert_eq!(
        summary[3],
        (
            3,
            1,
            s(&["t2", "t3"]),
            s(&["t1", "t2"]),
            s(&["t1", "t2"]),
            s(&["t2"])
        )
    );
    assert_eq!(
        summary[5],
        (1, 1, s(&["t2"]), s(&["t2"]), s(&["t2"]), s(&["t2"]))
    );
    assert_eq!(rows[1]["after"], "survey_east_t3 → e-shut");
}

#[test]
fn bad_input_exit_statuses() {
    let (d, p) = (pass_through("domain.epddl"), pass_through("problem.epddl"));
    // Bad usage: 2.
    assert_eq!(delkit(&["plan"]).status.code(), Some(2));
    assert_eq!(delkit(&["frobnicate"]).status.code(), Some(2));
    assert_eq!(
        with_task("plan", &d, &p, &["--strategy", "dfs"])
            .status
            .code(),
        Some(2)
    );
    // A file that cannot be read: 5; invalid input: 4; each with the culprit named on stderr.
    let missing = with_task("ground", &d, Path::new("/nonexistent/problem.epddl"), &[]);
    assert_eq!(missing.status.code(), Some(5));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/problem.epddl"));
    let unknown = with_task("validate", &d, &p, &["-a", "teleport_carrier"]);
    assert_eq!(unknown.status.code(), Some(4));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("teleport_carrier"));
    let bad_event = with_task(
        "trace",
        &d,
        &p,
        &["-a", "survey_east_t3:e-maybe", "--family", "open"],
    );
    assert_eq!(bad_event.status.code(), Some(4));
    assert!(String::from_utf8_lossy(&bad_event.stderr).contains("e-maybe"));
    let bad_group = with_task(
        "trace",
        &d,
        &p,
        &[
            "-a",
            "survey_east_t3",
            "--family",
            "open",
            "--group",
            "west,nobody",
        ],
    );
    assert_eq!(bad_group.status.code(), Some(4));
    assert!(String::from_utf8_lossy(&bad_group.stderr).contains("nobody"));
    // A policy of another problem.
    let dir = std::env::temp_dir().join(format!("delkit-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let foreign = dir.join("foreign.json");
    std::fs::write(&foreign, r#"{"root":0,"nodes":[{"action":"open_A","sensing":false,"branches":[{"event":null,"next":null}]}]}"#).unwrap();
    let out = with_task("validate", &d, &p, &["--policy", foreign.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(4));
    assert!(String::from_utf8_lossy(&out.stderr).contains("open_A"));
    std::fs::write(&foreign, "not json").unwrap();
    assert_eq!(
        with_task("validate", &d, &p, &["--policy", foreign.to_str().unwrap()])
            .status
            .code(),
        Some(4)
    );
    // A malformed domain: 4, with file:line:col.
    let broken = dir.join("broken.epddl");
    std::fs::write(&broken, "(define (domain broken)\n  (:predicates (p)\n").unwrap();
    let out = with_task("parse", &broken, &p, &[]);
    assert_eq!(out.status.code(), Some(4));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("broken.epddl:"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plank_scoping_reproduces_the_published_grapevine_plan() {
    // Grapevine's `tell ?i ?j` passes ?j to `e-tell ?i`; plank reads the event's ?i as the
    // action's ?i, delkit by position. The corpus's solution is valid only the plank way.
    let library = corpus("libraries/intermediate.epddl");
    let (d, p) = (
        corpus("domains/Grapevine/gra.epddl"),
        corpus("domains/Grapevine/instances/problem_1.epddl"),
    );
    let plan = [
        "-a",
        "tell_C_A",
        "right_C",
        "tell_B_C",
        "tell_A_C",
        "-l",
        library.to_str().unwrap(),
        "--lenient",
    ];
    assert_eq!(with_task("validate", &d, &p, &plan).status.code(), Some(1));
    let mut plank = plan.to_vec();
    plank.push("--plank-scoping");
    let out = with_task("validate", &d, &p, &plank);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn a_strict_goal_out_of_reach_for_good_is_proved_unsolvable_before_search() {
    // Selective-Communication's problem gives B no relation and asks for [C. All] (info):
    // strictly, B's knowledge is vacuous in every state the task can reach.
    let out = with_task(
        "plan",
        &corpus("domains/Selective-Communication/sc.epddl"),
        &corpus("domains/Selective-Communication/instances/problem_1.epddl"),
        &["--strategy", "bfs"],
    );
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("unsolvable: the goal needs B's knowledge at the designated worlds"),
        "{stdout}"
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("0 expansions"), "{stderr}");
}

#[test]
fn generate_pass_through_writes_a_task_that_grounds() {
    let dir = tempfile::tempdir().unwrap();
    let out = delkit(&[
        "generate",
        "pass-through",
        "--bays",
        "6",
        "--scouts",
        "5",
        "--carriers",
        "1",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let printed = String::from_utf8(out.stdout).unwrap();
    let paths: Vec<&str> = printed.lines().collect();
    assert_eq!(paths.len(), 2, "{printed}");
    assert!(
        paths[1].ends_with("pass-through-b6-s5-c1.epddl"),
        "{printed}"
    );
    let ground = with_task(
        "ground",
        Path::new(paths[0]),
        Path::new(paths[1]),
        &["--json"],
    );
    assert_eq!(
        ground.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ground.stderr)
    );
    let v = json(&ground);
    // 6 open, 36 covers, 6 hauls, delivered; 2·6·6 surveys and crossings, 2·36·6 shares.
    assert_eq!(
        (
            v["atoms"].as_u64(),
            v["actions"].as_u64(),
            v["initial_worlds"].as_u64()
        ),
        (Some(49), Some(504), Some(6))
    );
}

#[test]
fn generate_refuses_arguments_out_of_range_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    for (args, flag) in [
        (["--bays", "0", "--scouts", "1"], "--bays"),
        (["--bays", "3", "--scouts", "4"], "--scouts"),
        (["--bays", "3", "--open", "4"], "--open"),
    ] {
        let mut all = vec!["generate", "pass-through", "-o", d];
        all.extend_from_slice(&args);
        if !args.contains(&"--scouts") {
            all.extend_from_slice(&["--scouts", "2"]);
        }
        let out = delkit(&all);
        assert_eq!(out.status.code(), Some(2), "{all:?}");
        let message = String::from_utf8_lossy(&out.stderr);
        assert!(message.contains(flag), "{all:?}: {message}");
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn generate_names_an_output_directory_that_is_missing_or_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "kept").unwrap();
    for (output, expected) in [
        (dir.path().join("missing"), "missing: no such directory"),
        (file.clone(), "a-file: not a directory"),
    ] {
        let out = delkit(&[
            "generate",
            "pass-through",
            "--bays",
            "3",
            "--scouts",
            "2",
            "-o",
            output.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{output:?}");
        let message = String::from_utf8_lossy(&out.stderr);
        assert!(message.contains(expected), "{output:?}: {message}");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "kept");
    assert!(!dir.path().join("missing").exists());
}

#[test]
fn two_uncovered_bays_are_refuted_by_the_relaxation_and_searched_without_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let out = delkit(&[
        "generate",
        "pass-through",
        "--bays",
        "4",
        "--scouts",
        "2",
        "-o",
        d,
    ]);
    assert_eq!(out.status.code(), Some(0));
    let (domain, problem) = (
        dir.path().join("domain.epddl"),
        dir.path().join("pass-through-b4-s2-c1.epddl"),
    );
    let refuted = json(&with_task(
        "plan",
        &domain,
        &problem,
        &["--json", "--quiet"],
    ));
    assert_eq!(refuted["status"], "unsolvable");
    let reason = refuted["reason"].as_str().unwrap();
    assert!(
        reason.contains("relaxation") && reason.contains("w2"),
        "{reason}"
    );
    assert_eq!(refuted["stats"]["expansions"], 0);
    let searched = json(&with_task(
        "plan",
        &domain,
        &problem,
        &["--json", "--quiet", "--no-relaxation"],
    ));
    assert_eq!(searched["status"], "unsolvable");
    assert!(searched["stats"]["expansions"].as_u64().unwrap() > 0);
    assert!(!searched["reason"].as_str().unwrap().contains("relaxation"));
}
