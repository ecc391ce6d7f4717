//! `delkit export` and `--ground-json`: the file is named as plank names its exports, holds
//! the task plank's export of the same problem holds, appears atomically, and can be planned
//! and validated on; exit statuses 0, 1 (invalid specification) and 2 (bad usage).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

mod common;
use common::{corpus, delkit};

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn export_into(dir: &Path, domain: &str, problem: &str, libraries: &[&str]) -> Output {
    let (d, p) = (corpus(domain), corpus(problem));
    let mut args = vec!["export", "-d", text(&d), "-p", text(&p), "-o", text(dir)];
    let libraries: Vec<PathBuf> = libraries.iter().map(|l| corpus(l)).collect();
    for l in &libraries {
        args.extend(["-l", text(l)]);
    }
    delkit(&args)
}

fn files_in(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn keys(v: &Value) -> BTreeSet<String> {
    v.as_object().unwrap().keys().cloned().collect()
}

fn strings(v: &Value) -> BTreeSet<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn export_writes_plank_named_files_with_plank_atoms_and_actions() {
    let dir = tempfile::tempdir().unwrap();
    for (domain, problem, name) in [
        (
            "domains/Coin-in-the-Box/cb.epddl",
            "domains/Coin-in-the-Box/instances/problem_1.epddl",
            "Coin-in-the-Box__problem_1.json",
        ),
        (
            "domains/Collaboration-through-Communication/cc.epddl",
            "domains/Collaboration-through-Communication/instances/cc_2_2_3/problem_1.epddl",
            "Collaboration-through-Communication__cc_2_2_3_problem_1.json",
        ),
    ] {
        let out = export_into(
            dir.path(),
            domain,
            problem,
            &["libraries/intermediate.epddl"],
        );
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let written = dir.path().join(name);
        assert_eq!(
            String::from_utf8_lossy(&out.stdout).trim(),
            text(&written),
            "the path is printed"
        );
        let ours = read_json(&written);
        let plank = read_json(&corpus(&format!("ground-json/{name}")));
        assert_eq!(
            strings(&ours["language"]["atoms"]),
            strings(&plank["language"]["atoms"]),
            "{name}"
        );
        assert_eq!(keys(&ours["actions"]), keys(&plank["actions"]), "{name}");
        assert_eq!(
            ours["initial-state"]["worlds"].as_array().unwrap().len(),
            plank["initial-state"]["worlds"].as_array().unwrap().len(),
            "{name}"
        );
        // The exported file is a valid import.
        del_plan::ground_json::import(&ours).unwrap();
    }
    // No temporary file is left behind.
    assert_eq!(
        files_in(dir.path()),
        BTreeSet::from([
            "Coin-in-the-Box__problem_1.json".to_string(),
            "Collaboration-through-Communication__cc_2_2_3_problem_1.json".to_string(),
        ])
    );
}

#[test]
fn a_problem_outside_instances_is_named_after_its_file() {
    let dir = tempfile::tempdir().unwrap();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/pass-through/epddl");
    let (d, p) = (
        examples.join("domain.epddl"),
        examples.join("problem.epddl"),
    );
    let out = delkit(&[
        "export",
        "-d",
        text(&d),
        "-p",
        text(&p),
        "-o",
        text(dir.path()),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(
        files_in(dir.path()),
        BTreeSet::from(["problem.json".to_string()])
    );
}

#[test]
fn plans_are_made_and_validated_from_a_plank_export() {
    let file = corpus("ground-json/Coin-in-the-Box__problem_1.json");
    let out = delkit(&[
        "plan",
        "--ground-json",
        text(&file),
        "--strategy",
        "bfs",
        "--lenient",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["solved"], true);
    let plan: Vec<&str> = v["sequence"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    assert_eq!(plan.len(), 2, "{v}");
    let mut args = vec!["validate", "--ground-json", text(&file), "--lenient", "-a"];
    args.extend(&plan);
    assert_eq!(delkit(&args).status.code(), Some(0));
    // One step short of the plan does not reach the goal.
    let short = [
        "validate",
        "--ground-json",
        text(&file),
        "--lenient",
        "-a",
        plan[0],
    ];
    assert_eq!(delkit(&short).status.code(), Some(1));
}

#[test]
fn exit_statuses_of_export_and_ground_json() {
    let dir = tempfile::tempdir().unwrap();
    // A missing output directory is bad usage.
    let missing = dir.path().join("missing");
    let out = export_into(
        &missing,
        "domains/Coin-in-the-Box/cb.epddl",
        "domains/Coin-in-the-Box/instances/problem_1.epddl",
        &[],
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("missing: no such directory"),
        "{}",
        stderr(&out)
    );
    // Tiger's initial state (4.2 × 10⁸ edges) cannot be written: nothing is left behind.
    let out = export_into(
        dir.path(),
        "domains/Tiger/tig.epddl",
        "domains/Tiger/instances/problem_1.epddl",
        &[],
    );
    assert_eq!(out.status.code(), Some(4));
    assert!(
        stderr(&out).contains("initial-state.relations"),
        "{}",
        stderr(&out)
    );
    assert!(files_in(dir.path()).is_empty());
    // --ground-json excludes EPDDL files.
    let file = corpus("ground-json/Gossip__problem_1.json");
    let d = corpus("domains/Gossip/gos.epddl");
    let out = delkit(&["plan", "--ground-json", text(&file), "-d", text(&d)]);
    assert_eq!(out.status.code(), Some(2));
    // A malformed export is invalid input (4), and the message names the JSON path.
    let broken = dir.path().join("broken.json");
    let mut doc = read_json(&file);
    doc["initial-state"]["designated"] = serde_json::json!(["nowhere"]);
    std::fs::write(&broken, doc.to_string()).unwrap();
    let out = delkit(&["plan", "--ground-json", text(&broken)]);
    assert_eq!(out.status.code(), Some(4));
    assert!(
        stderr(&out).contains("initial-state.designated[0]"),
        "{}",
        stderr(&out)
    );
    let not_json = dir.path().join("not.json");
    std::fs::write(&not_json, "{").unwrap();
    let out = delkit(&["validate", "--ground-json", text(&not_json), "-a", "x"]);
    assert_eq!(out.status.code(), Some(4));
}
