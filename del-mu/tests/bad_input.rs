//! Bad input gets typed errors naming the culprit, never a panic: free and negated
//! variables, unknown names, layers of the wrong size, models with another world count,
//! malformed text.

use del_core::{Formula, ModelBuilder, Vocabulary};
use del_mu::{
    parse, reference, Config, Domain, Evaluator, GridLayer, MuErrorKind, MuFormula, ParseErrorKind,
    ResultErrorKind,
};
use std::sync::Arc;

fn both(f: &MuFormula, d: &Domain<'_>) -> (MuErrorKind, MuErrorKind) {
    let fast = Evaluator::new(Config::new()).evaluate(f, d).unwrap_err();
    let slow = reference::evaluate(f, d, &Config::new()).unwrap_err();
    (fast.kind().clone(), slow.kind().clone())
}

fn domain() -> Domain<'static> {
    let mut d = Domain::new(4, 3).unwrap();
    d.add_layer("a", GridLayer::from_fn(4, 3, |x, _| x == 0))
        .unwrap();
    d
}

#[test]
fn free_variable_is_named() {
    let f = parse("mu Z. a | <>Y").unwrap();
    let d = domain();
    assert_eq!(
        both(&f, &d),
        (MuErrorKind::FreeVariable, MuErrorKind::FreeVariable)
    );
    let err = Evaluator::default().evaluate(&f, &d).unwrap_err();
    assert_eq!(err.culprit(), "Y");
    assert!(
        err.to_string().contains("free fixed-point variable: Y"),
        "{err}"
    );
}

#[test]
fn negated_fixed_point_variable_is_rejected() {
    let d = domain();
    for text in ["mu Z. a | !<>Z", "nu Z. !!Z", "mu Z. nu Y. a & !(Z | Y)"] {
        let f = parse(text).unwrap();
        assert_eq!(
            both(&f, &d),
            (MuErrorKind::NegatedVariable, MuErrorKind::NegatedVariable),
            "{text}"
        );
    }
    // A negation over a closed fixed point is fine.
    let ok = parse("mu Z. !(nu Y. a & <>Y) | <>Z").unwrap();
    assert!(Evaluator::default().evaluate(&ok, &d).is_ok());
}

#[test]
fn atoms_of_the_wrong_size_and_unknown_atoms() {
    let mut d = domain();
    let err = d.add_layer("b", GridLayer::new(3, 4)).unwrap_err();
    assert_eq!(err.kind(), &MuErrorKind::WrongLayerSize);
    assert!(
        err.culprit().contains("`b` is 3 x 4, the grid 4 x 3"),
        "{err}"
    );
    let err = d
        .add_per_world("c", vec![GridLayer::new(4, 3), GridLayer::new(4, 2)])
        .unwrap_err();
    assert_eq!(err.kind(), &MuErrorKind::WrongLayerSize);
    assert_eq!(
        d.add_layer("a", GridLayer::new(4, 3)).unwrap_err().kind(),
        &MuErrorKind::DuplicateAtom
    );
    assert_eq!(
        d.add_layer("Bad", GridLayer::new(4, 3)).unwrap_err().kind(),
        &MuErrorKind::InvalidName
    );
    let f = parse("mu Z. missing | <>Z").unwrap();
    assert_eq!(
        both(&f, &d),
        (MuErrorKind::UnknownAtom, MuErrorKind::UnknownAtom)
    );
    assert_eq!(
        Domain::new(0, 5).unwrap_err().kind(),
        &MuErrorKind::GridSize
    );
}

#[test]
fn a_model_with_another_world_count_is_rejected() {
    let mut v = Vocabulary::new();
    let a = v.add_agent("carrier").unwrap();
    let p = v.add_atom("open", &["t2"]).unwrap();
    let mut b = ModelBuilder::new(Arc::new(v));
    let ws: Vec<_> = (0..3).map(|i| b.add_world((i == 0).then_some(p))).collect();
    b.add_class(a, &ws);
    b.designate(ws[0]);
    let model = b.build().unwrap();

    let mut d = Domain::with_model(4, 3, &model).unwrap();
    let err = d
        .add_per_world("free", vec![GridLayer::new(4, 3); 2])
        .unwrap_err();
    assert_eq!(err.kind(), &MuErrorKind::WorldCountMismatch);
    assert!(err.culprit().contains("2 layers for 3 worlds"), "{err}");
    assert_eq!(
        d.add_world_bits("lifted", vec![true; 4])
            .unwrap_err()
            .kind(),
        &MuErrorKind::WorldCountMismatch
    );

    // Per-world atoms fix the world count of a domain without a model, too.
    let mut plain = Domain::new(4, 3).unwrap();
    plain
        .add_per_world("x", vec![GridLayer::new(4, 3); 2])
        .unwrap();
    assert_eq!(
        plain
            .add_per_world("y", vec![GridLayer::new(4, 3); 3])
            .unwrap_err()
            .kind(),
        &MuErrorKind::WorldCountMismatch
    );

    // Epistemic atoms and modalities need a model, and agents must exist.
    assert_eq!(
        plain
            .add_epistemic("k", &Formula::knows(a, Formula::atom(p)))
            .unwrap_err()
            .kind(),
        &MuErrorKind::NoModel
    );
    let f = parse("mu Z. x | K[carrier] <>Z").unwrap();
    assert_eq!(
        both(&f, &plain),
        (MuErrorKind::NoModel, MuErrorKind::NoModel)
    );
    d.add_layer("dock", GridLayer::new(4, 3)).unwrap();
    let f = parse("mu Z. dock | K[scout] <>Z").unwrap();
    assert_eq!(
        both(&f, &d),
        (MuErrorKind::UnknownAgent, MuErrorKind::UnknownAgent)
    );
    let f = MuFormula::distributed([], MuFormula::True);
    assert_eq!(
        both(&f, &d),
        (MuErrorKind::EmptyGroup, MuErrorKind::EmptyGroup)
    );
}

#[test]
fn parse_errors_carry_line_and_column() {
    let err = parse("mu Z.\n  dock | (safe &\n <>Z").unwrap_err();
    assert_eq!(err.kind(), &ParseErrorKind::UnexpectedEnd);
    assert_eq!((err.line(), err.column()), (3, 5));
    let err = parse("mu Z.\n  dock | $").unwrap_err();
    assert_eq!(
        (err.kind(), err.line(), err.column()),
        (&ParseErrorKind::UnexpectedCharacter, 2, 10)
    );
    assert!(
        err.to_string()
            .starts_with("2:10: unexpected character `$`"),
        "{err}"
    );
}

#[test]
fn queries_out_of_range_are_errors() {
    let d = domain();
    let f = parse("mu Z. a | <>Z").unwrap();
    let r = Evaluator::default().evaluate(&f, &d).unwrap();
    assert_eq!(
        r.route(0, 9, 0).unwrap_err().kind(),
        &ResultErrorKind::OutOfRange
    );
    assert_eq!(
        r.route(1, 0, 0).unwrap_err().kind(),
        &ResultErrorKind::OutOfRange
    );
    assert_eq!(r.stage(0, 9, 9), None);
    assert!(!r.contains(3, 0, 0));
    let other = Domain::new(5, 3).unwrap();
    assert_eq!(
        r.verify(&f, &other, &Config::new()).unwrap_err().kind(),
        &ResultErrorKind::Mismatch
    );
    let nu = parse("nu Z. a & <>Z").unwrap();
    let r = Evaluator::default().evaluate(&nu, &d).unwrap();
    assert_eq!(
        r.route(0, 0, 0).unwrap_err().kind(),
        &ResultErrorKind::NotLeastFixedPoint
    );
}

#[test]
fn too_deep_formulas_are_rejected() {
    let mut f = MuFormula::atom("a");
    for _ in 0..300 {
        f = MuFormula::diamond(f);
    }
    assert_eq!(
        both(&f, &domain()),
        (MuErrorKind::TooDeep, MuErrorKind::TooDeep)
    );
}

#[test]
fn formulas_at_the_depth_limit_evaluate_without_overflowing_the_stack() {
    let d = domain();
    // 120 nested least fixed points, each reading all the enclosing variables.
    let mut body = MuFormula::atom("a");
    for i in (0..120).rev() {
        let var = format!("X{i}");
        body = MuFormula::mu(
            &var,
            MuFormula::or(body, MuFormula::diamond(MuFormula::var(&var))),
        );
    }
    assert!(body.depth() <= del_mu::MAX_DEPTH);
    let fast = Evaluator::default().evaluate(&body, &d).unwrap();
    assert_eq!(fast.count(0), 12);
    // Alternating fixed points 40 deep.
    let mut alt = MuFormula::var("X0");
    for i in (0..40).rev() {
        let var = format!("X{i}");
        let step = MuFormula::and(
            MuFormula::atom("a"),
            MuFormula::diamond(MuFormula::var(&var)),
        );
        alt = if i % 2 == 0 {
            MuFormula::mu(
                &var,
                MuFormula::or(step, if i == 39 { MuFormula::True } else { alt }),
            )
        } else {
            MuFormula::nu(&var, MuFormula::or(step, alt))
        };
    }
    assert!(Evaluator::default().evaluate(&alt, &d).is_ok());
    // A chain of 250 modalities.
    let mut chain = MuFormula::atom("a");
    for _ in 0..250 {
        chain = MuFormula::diamond(chain);
    }
    let fast = Evaluator::default().evaluate(&chain, &d).unwrap();
    let slow = reference::evaluate(&chain, &d, &Config::new()).unwrap();
    assert_eq!(fast, slow);
}
