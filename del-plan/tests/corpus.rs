//! Every file of the public EPDDL corpus parses, and every domain/problem pair type-checks,
//! with no errors.

use std::path::{Path, PathBuf};

use del_plan::epddl::{has_errors, load_task, parse_file, Diagnostic, DiagnosticKind, SourceMap};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/epddl")
}

fn epddl_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            epddl_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "epddl") {
            out.push(path);
        }
    }
}

fn render(sources: &SourceMap, diagnostics: &[Diagnostic]) -> String {
    diagnostics
        .iter()
        .map(|d| d.display(sources).to_string())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn every_corpus_file_parses_without_errors() {
    let mut files = Vec::new();
    epddl_files(&corpus(), &mut files);
    assert!(files.len() == 33, "found only {} files", files.len());
    let mut sources = SourceMap::new();
    for path in files {
        let id = sources.load(&path).unwrap();
        let (file, diagnostics) = parse_file(&sources, id);
        assert!(file.is_some(), "{}", path.display());
        assert!(
            diagnostics.is_empty(),
            "{}:\n{}",
            path.display(),
            render(&sources, &diagnostics)
        );
    }
}

/// Every (domain, problem) pair of the corpus, as paths relative to the corpus root.
fn pairs() -> Vec<(PathBuf, PathBuf)> {
    let root = corpus();
    let mut pairs = vec![(
        root.join("tests/domain.epddl"),
        root.join("tests/problem.epddl"),
    )];
    let mut domains: Vec<_> = std::fs::read_dir(root.join("domains"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    domains.sort();
    for dir in domains {
        let mut files = Vec::new();
        epddl_files(&dir, &mut files);
        let (domain_files, problems): (Vec<_>, Vec<_>) =
            files.into_iter().partition(|p| p.parent() == Some(&dir));
        assert_eq!(domain_files.len(), 1, "{}", dir.display());
        for problem in problems {
            pairs.push((domain_files[0].clone(), problem));
        }
    }
    pairs
}

fn check_pair(
    domain: &Path,
    problem: &Path,
    library: Option<&Path>,
) -> (SourceMap, Vec<Diagnostic>) {
    let mut sources = SourceMap::new();
    let d = sources.load(domain).unwrap();
    let p = sources.load(problem).unwrap();
    let libs: Vec<_> = library
        .into_iter()
        .map(|l| sources.load(l).unwrap())
        .collect();
    let (task, diagnostics) = load_task(&mut sources, d, Some(p), &libs);
    assert!(task.is_some(), "{}", render(&sources, &diagnostics));
    (sources, diagnostics)
}

#[test]
fn every_corpus_pair_type_checks_with_the_built_in_libraries() {
    let pairs = pairs();
    assert_eq!(pairs.len(), 20);
    for (domain, problem) in pairs {
        // Grapevine names no library (its `:action-type-libraries` is commented out); plank's
        // counts were measured with `-l libraries/intermediate.epddl`, so give it that file.
        let library = domain
            .ends_with("Grapevine/gra.epddl")
            .then(|| corpus().join("libraries/intermediate.epddl"));
        let (sources, diagnostics) = check_pair(&domain, &problem, library.as_deref());
        assert!(
            !has_errors(&diagnostics),
            "{}:\n{}",
            problem.display(),
            render(&sources, &diagnostics)
        );
    }
}

#[test]
fn every_corpus_pair_type_checks_with_the_corpus_library_file_as_plank_was_run() {
    let library = corpus().join("libraries/intermediate.epddl");
    for (domain, problem) in pairs() {
        let (sources, diagnostics) = check_pair(&domain, &problem, Some(&library));
        assert!(
            !has_errors(&diagnostics),
            "{}:\n{}",
            problem.display(),
            render(&sources, &diagnostics)
        );
    }
}

#[test]
fn grapevine_without_a_library_reports_its_unknown_action_types() {
    let root = corpus().join("domains/Grapevine");
    let mut sources = SourceMap::new();
    let d = sources.load(root.join("gra.epddl")).unwrap();
    let p = sources
        .load(root.join("instances/problem_1.epddl"))
        .unwrap();
    let (_, diagnostics) = load_task(&mut sources, d, Some(p), &[]);
    let unknown: Vec<_> = diagnostics
        .iter()
        .filter(|d| d.kind() == DiagnosticKind::UndeclaredActionType)
        .map(|d| d.line_col())
        .collect();
    // `public-ontic` twice, `private-announcement` once.
    assert_eq!(unknown, [(26, 23), (40, 23), (54, 23)]);
}

#[test]
fn the_corpus_gives_exactly_these_warnings() {
    let root = corpus().canonicalize().unwrap();
    let mut seen = std::collections::BTreeSet::new();
    for (domain, problem) in pairs() {
        let library = domain
            .ends_with("Grapevine/gra.epddl")
            .then(|| corpus().join("libraries/intermediate.epddl"));
        let (sources, diagnostics) = check_pair(&domain, &problem, library.as_deref());
        for d in diagnostics {
            let path = Path::new(sources.name(d.span().file))
                .canonicalize()
                .unwrap();
            let relative = path.strip_prefix(&root).unwrap().display().to_string();
            seen.insert((relative, d.line_col(), format!("{:?}", d.kind())));
        }
    }
    let cc = "domains/Collaboration-through-Communication";
    let expected = [
        (format!("{cc}/cc.epddl"), (33, 43), "MissingRequirement"),
        (
            format!("{cc}/instances/cc_2_2_3/problem_2.epddl"),
            (40, 14),
            "MissingRequirement",
        ),
        (
            format!("{cc}/instances/cc_2_2_3/problem_3.epddl"),
            (40, 14),
            "MissingRequirement",
        ),
        (
            format!("{cc}/instances/cc_2_2_3/problem_4.epddl"),
            (40, 14),
            "MissingRequirement",
        ),
        (
            format!("{cc}/instances/cc_2_2_3/problem_5.epddl"),
            (40, 14),
            "MissingRequirement",
        ),
        (
            format!("{cc}/instances/cc_2_2_3/problem_5.epddl"),
            (43, 18),
            "MissingRequirement",
        ),
        (
            format!("{cc}/instances/cc_2_2_3/problem_6.epddl"),
            (40, 14),
            "MissingRequirement",
        ),
        (
            format!("{cc}/instances/cc_2_2_3/problem_6.epddl"),
            (42, 23),
            "MissingRequirement",
        ),
        (
            "domains/Grapevine/gra.epddl".into(),
            (54, 52),
            "PlankDivergence",
        ),
        (
            "domains/Selective-Communication/instances/problem_1.epddl".into(),
            (30, 9),
            "SuspiciousRelation",
        ),
        (
            "domains/Selective-Communication/instances/problem_1.epddl".into(),
            (33, 14),
            "SuspiciousRelation",
        ),
    ]
    .map(|(f, lc, k)| (f, lc, k.to_string()));
    assert_eq!(seen, expected.into_iter().collect());
}
