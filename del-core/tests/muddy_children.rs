//! Muddy children, 3 to 8 children, every number of muddy ones: after the father's
//! announcement, "nobody knows whether they are muddy" can be truthfully announced exactly
//! m − 1 times, after which every muddy child knows.

use del_core::action_type::public_announcement;
use del_core::puzzles::MuddyChildren;
use del_core::{Formula, KripkeModel};

/// Announces `formula` publicly; `None` if it is false at the actual world.
fn announce(model: &KripkeModel, formula: &Formula, round: usize) -> Option<KripkeModel> {
    let action = public_announcement(
        &format!("round{round}"),
        model.vocab().clone(),
        formula.clone(),
    )
    .expect("announcements are well formed");
    model
        .update(&action)
        .expect("same vocabulary")
        .map(|u| u.model)
}

fn check(n: usize, m: usize) {
    let actual: Vec<bool> = (0..n).map(|i| i < m).collect();
    let puzzle = MuddyChildren::new(n, &actual);
    let mut model = announce(&puzzle.model, &puzzle.at_least_one_muddy(), 0)
        .expect("the father's announcement is true when someone is muddy");
    assert_eq!(
        model.num_worlds(),
        (1 << n) - 1,
        "n={n}: the clean world is gone"
    );
    let nobody = puzzle.nobody_knows();
    let mut rounds = 0;
    while model.satisfies(&nobody).unwrap() {
        rounds += 1;
        model = announce(&model, &nobody, rounds).expect("a true formula can be announced");
        assert!(rounds <= n, "n={n} m={m}: the children never learn");
    }
    assert_eq!(
        rounds,
        m - 1,
        "n={n} m={m}: truthful announcements of ignorance"
    );
    for i in 0..n {
        let knows_muddy = Formula::knows(puzzle.children[i], Formula::atom(puzzle.muddy[i]));
        assert_eq!(
            model.satisfies(&knows_muddy).unwrap(),
            i < m,
            "n={n} m={m} child {i}"
        );
    }
    assert!(model.is_s5(), "public announcements keep the model S5");

    // The same count, as one formula with nested announcements evaluated on the initial
    // model: [!father] [!nobody]^(m-1) (every muddy child knows, and nobody knew before).
    let every_muddy_knows = Formula::and(
        (0..m).map(|i| Formula::knows(puzzle.children[i], Formula::atom(puzzle.muddy[i]))),
    );
    let mut nested = every_muddy_knows;
    for _ in 0..m - 1 {
        nested = Formula::and([nobody.clone(), Formula::announce(nobody.clone(), nested)]);
    }
    let whole = Formula::announce(puzzle.at_least_one_muddy(), nested);
    assert!(
        puzzle.model.satisfies(&whole).unwrap(),
        "n={n} m={m}: nested announcements"
    );
}

macro_rules! muddy_tests {
    ($($name:ident: $n:expr, $m:expr;)*) => {
        $( #[test] fn $name() { check($n, $m); } )*
    };
}

muddy_tests! {
    n3_m1: 3, 1; n3_m2: 3, 2; n3_m3: 3, 3;
    n4_m1: 4, 1; n4_m2: 4, 2; n4_m3: 4, 3; n4_m4: 4, 4;
    n5_m1: 5, 1; n5_m2: 5, 2; n5_m3: 5, 3; n5_m4: 5, 4; n5_m5: 5, 5;
    n6_m1: 6, 1; n6_m2: 6, 2; n6_m3: 6, 3; n6_m4: 6, 4; n6_m5: 6, 5; n6_m6: 6, 6;
    n7_m1: 7, 1; n7_m2: 7, 2; n7_m3: 7, 3; n7_m4: 7, 4; n7_m5: 7, 5; n7_m6: 7, 6; n7_m7: 7, 7;
    n8_m1: 8, 1; n8_m2: 8, 2; n8_m3: 8, 3; n8_m4: 8, 4; n8_m5: 8, 5; n8_m6: 8, 6; n8_m7: 8, 7; n8_m8: 8, 8;
}
