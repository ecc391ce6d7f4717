//! The parser and type checker never panic: random text, random bytes, deep nesting and random
//! mutations of the corpus files all give diagnostics, never a crash.

use std::path::{Path, PathBuf};

use del_plan::epddl::ground::ground;
use del_plan::epddl::{load_task, parse_file, DiagnosticKind, SourceMap, MAX_NESTING};
use proptest::prelude::*;

fn corpus_file(relative: &str) -> String {
    let path: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/epddl")
        .join(relative);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Domain/problem pairs whose mutations are checked together.
const PAIRS: [(&str, &str); 7] = [
    (
        "domains/Grapevine/gra.epddl",
        "domains/Grapevine/instances/problem_1.epddl",
    ),
    (
        "domains/Collaboration-through-Communication/cc.epddl",
        "domains/Collaboration-through-Communication/instances/cc_2_2_3/problem_3.epddl",
    ),
    (
        "domains/Coin-in-the-Box/cb.epddl",
        "domains/Coin-in-the-Box/instances/problem_5.epddl",
    ),
    (
        "domains/Tiger/tig.epddl",
        "domains/Tiger/instances/problem_1.epddl",
    ),
    (
        "domains/Selective-Communication/sc.epddl",
        "domains/Selective-Communication/instances/problem_1.epddl",
    ),
    (
        "domains/Blocks-World/bw.epddl",
        "domains/Blocks-World/instances/problem_1.epddl",
    ),
    ("tests/domain.epddl", "tests/problem.epddl"),
];

/// Fragments that make mutations likely to reach deep into the grammar.
const FRAGMENTS: [&str; 24] = [
    "(",
    ")",
    "(:and",
    "(:forall (?x - agent)",
    "[C. All]",
    "<Kw. ?i>",
    "[(?i ?j)]",
    "|",
    "-",
    "(either",
    "?x",
    "A",
    "not",
    "(when",
    "(iff",
    ":effects",
    ":parameters",
    "(:init",
    "else",
    "(default Fully)",
    ":worlds",
    "/=",
    "[D. (A B)]",
    "; comment\n",
];

#[derive(Clone, Debug)]
enum Mutation {
    Delete { at: usize, len: usize },
    Insert { at: usize, fragment: usize },
    Duplicate { at: usize, len: usize },
    Truncate { at: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1..40usize).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), 0..FRAGMENTS.len())
            .prop_map(|(at, fragment)| Mutation::Insert { at, fragment }),
        (any::<usize>(), 1..80usize).prop_map(|(at, len)| Mutation::Duplicate { at, len }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
    ]
}

/// Applies a mutation at character (not byte) positions, so the text stays valid UTF-8.
fn apply(text: &str, m: &Mutation) -> String {
    let chars: Vec<char> = text.chars().collect();
    let n = chars.len().max(1);
    let s = |a: usize, b: usize| {
        chars[a.min(chars.len())..b.min(chars.len())]
            .iter()
            .collect::<String>()
    };
    match *m {
        Mutation::Delete { at, len } => {
            let at = at % n;
            s(0, at) + &s(at + len, chars.len())
        }
        Mutation::Insert { at, fragment } => {
            let at = at % n;
            s(0, at) + FRAGMENTS[fragment] + &s(at, chars.len())
        }
        Mutation::Duplicate { at, len } => {
            let at = at % n;
            s(0, at + len) + &s(at, chars.len())
        }
        Mutation::Truncate { at } => s(0, at % n),
    }
}

fn parse_any(text: &str) {
    let mut sources = SourceMap::new();
    let file = sources.add("fuzz.epddl", text);
    let (_, diagnostics) = parse_file(&sources, file);
    for d in &diagnostics {
        // Formatting must not panic either.
        let _ = d.display(&sources).to_string();
    }
}

fn check_pair(domain: &str, problem: &str) {
    let mut sources = SourceMap::new();
    let d = sources.add("d.epddl", domain);
    let p = sources.add("p.epddl", problem);
    let (loaded, diagnostics) = load_task(&mut sources, d, Some(p), &[]);
    for d in &diagnostics {
        let _ = d.display(&sources).to_string();
    }
    // A mutation that still checks must also ground (or fail with a diagnostic).
    if let Some(loaded) = loaded.filter(|l| !l.checked.has_errors()) {
        if let Err(e) = ground(&loaded) {
            let _ = e.display(&sources).to_string();
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn random_text_never_panics(text in "\\PC{0,300}") {
        parse_any(&text);
    }

    #[test]
    fn random_epddl_like_text_never_panics(text in "[()\\[\\]<>?:|=/ .;\\-\naAbC?xKw0-9]{0,300}") {
        parse_any(&text);
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        parse_any(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn mutated_corpus_pairs_never_panic(
        pair in 0..PAIRS.len(),
        mutate_problem in any::<bool>(),
        mutations in proptest::collection::vec(mutation(), 1..6),
    ) {
        let (d, p) = PAIRS[pair];
        let (mut domain, mut problem) = (corpus_file(d), corpus_file(p));
        {
            let target = if mutate_problem { &mut problem } else { &mut domain };
            for m in &mutations {
                *target = apply(target, m);
            }
        }
        check_pair(&domain, &problem);
        parse_any(if mutate_problem { &problem } else { &domain });
    }
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let depth = 100_000;
    let formula = "(not ".repeat(depth) + "(p)" + &")".repeat(depth);
    let text = format!("(define (problem q) (:domain d) (:goal {formula}))");
    let mut sources = SourceMap::new();
    let file = sources.add("deep.epddl", text);
    let (_, diagnostics) = parse_file(&sources, file);
    assert_eq!(diagnostics[0].kind(), DiagnosticKind::NestingTooDeep);
    // The goal's `(` is at column 40 and each `(not ` takes five columns; the refused formula
    // is number MAX_NESTING + 1, reported at its `not`.
    assert_eq!(
        diagnostics[0].line_col(),
        (1, 40 + 5 * MAX_NESTING as u32 + 1)
    );
    let lists = "(:and ".repeat(depth);
    let text = format!("(define (problem q) (:domain d) (:init {lists}");
    let file = sources.add("deep-lists.epddl", text);
    let (_, diagnostics) = parse_file(&sources, file);
    assert_eq!(diagnostics[0].kind(), DiagnosticKind::NestingTooDeep);
}
