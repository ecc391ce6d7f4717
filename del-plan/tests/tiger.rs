//! Tiger grounds: its finitary S5 initial theory has 20 480 worlds in one class of the
//! knight's, about 4.2 × 10⁸ edges, which are stored by their single class.

use std::path::{Path, PathBuf};

use del_plan::epddl::ground::{ground, Grounding};
use del_plan::epddl::{load_task, SourceMap};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/epddl")
}

fn ground_tiger() -> Grounding {
    let dir = corpus().join("domains/Tiger");
    let mut sources = SourceMap::new();
    let d = sources.load(dir.join("tig.epddl")).unwrap();
    let p = sources.load(dir.join("instances/problem_1.epddl")).unwrap();
    // Only the built-in `basic` library, which the domain names.
    let (loaded, diagnostics) = load_task(&mut sources, d, Some(p), &[]);
    let loaded = loaded.unwrap_or_else(|| panic!("{diagnostics:?}"));
    ground(&loaded).unwrap_or_else(|e| panic!("{}", e.display(&sources)))
}

fn binomial(n: usize, k: usize) -> usize {
    (0..k).fold(1, |acc, i| acc * (n - i) / (i + 1))
}

#[test]
fn tiger_grounds_with_its_total_relation_stored_by_classes() {
    let g = ground_tiger();
    let rooms = 5;
    // Atoms, facts included as plank counts them: four unary fluents over the rooms
    // (at-knight, at-princess, tiger, opened), the nullary saved-princess, and the facts
    // neighbor (rooms²), leftmost and rightmost (rooms each).
    let atoms = 4 * rooms + 1 + rooms * rooms + 2 * rooms;
    assert_eq!(g.vocab.num_atoms(), atoms);
    assert_eq!(atoms, 56);
    // Actions: left and right have no parameters; open, save-princess, listen and look take
    // a room each.
    assert_eq!(g.actions.len(), 2 + 4 * rooms);
    assert_eq!(g.vocab.num_agents(), 1);
    // Worlds: the theory fixes `at-knight room1` only, so the other four at-knight atoms,
    // the five opened atoms and saved-princess (never mentioned) range freely: 2^10. The
    // princess is in exactly one room (5 ways) and exactly three tigers are in the four other
    // rooms (C(4, 3) = 4 ways).
    let free = (rooms - 1) + rooms + 1;
    let worlds = (1 << free) * rooms * binomial(rooms - 1, 3);
    assert_eq!(g.initial.num_worlds(), worlds);
    assert_eq!(worlds, 20_480);
    // Designated: the princess in room5 and tigers in rooms 1, 2 and 4; the free atoms still
    // range over both values.
    assert_eq!(g.initial.designated().len(), 1 << free);
    // The theory has no `[Kw. Knight]` formula, so the knight cannot tell any two worlds
    // apart: one class, every pair an edge.
    let knight = g.vocab.agents().next().unwrap();
    let relation = g.initial.relation(knight);
    let classes = relation.classes().expect("stored by classes");
    assert!(classes.iter().all(|&c| c == classes[0]));
    assert_eq!(relation.num_edges(), worlds * worlds);
    // Every world satisfies the theory's counting constraints.
    let count = |w, pred: &str| {
        g.initial
            .true_atoms(w)
            .filter(|&a| g.vocab.atom_name(a).predicate() == pred)
            .count()
    };
    for w in g.initial.worlds() {
        assert_eq!(count(w, "at-princess"), 1);
        assert_eq!(count(w, "tiger"), 3);
    }
}
