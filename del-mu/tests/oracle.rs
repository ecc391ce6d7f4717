//! Oracle tests: the fast evaluator against the reference Kleene iteration, exactly (region,
//! every stage, iteration count), on random floors and on random formulas with nested and
//! alternating fixed points, epistemic atoms and modalities over random models.

use del_core::{AtomId, Formula, KripkeModel, ModelBuilder, Vocabulary, WorldId};
use del_mu::{parse, reference, Config, Connectivity, Domain, Evaluator, GridLayer, MuFormula};
use proptest::prelude::*;
use std::sync::Arc;

/// A small deterministic generator, so one proptest seed describes a whole floor or formula.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
    fn layer(&mut self, w: usize, h: usize, percent: u64) -> GridLayer {
        GridLayer::from_fn(w, h, |_, _| self.chance(percent))
    }
}

/// A random model over agents a and b with `worlds` worlds and one atom p.
fn random_model(rng: &mut Rng, worlds: usize) -> (KripkeModel, AtomId) {
    let mut v = Vocabulary::new();
    let a = v.add_agent("a").unwrap();
    let b = v.add_agent("b").unwrap();
    let p = v.add_atom("p", &[]).unwrap();
    let mut builder = ModelBuilder::new(Arc::new(v));
    let ws: Vec<WorldId> = (0..worlds)
        .map(|_| {
            let truth = rng.chance(50);
            builder.add_world(truth.then_some(p))
        })
        .collect();
    for &agent in &[a, b] {
        for &from in &ws {
            for &to in &ws {
                // Sometimes a world has no successor: K holds there vacuously.
                if rng.chance(45) {
                    builder.add_edge(agent, from, to);
                }
            }
        }
    }
    builder.designate(ws[rng.below(worlds)]);
    (builder.build().unwrap(), p)
}

fn assert_same(formula: &MuFormula, domain: &Domain<'_>, config: Config) {
    let fast = Evaluator::new(config).evaluate(formula, domain).unwrap();
    // The generic engine and the reachability kernel agree, too.
    let generic = Evaluator::new(config.reachability_kernel(false))
        .evaluate(formula, domain)
        .unwrap();
    assert_eq!(fast, generic, "kernel against generic engine on {formula}");
    let slow = reference::evaluate(formula, domain, &config).unwrap();
    assert_eq!(
        fast.iterations(),
        slow.iterations(),
        "iterations of {formula}"
    );
    for w in 0..domain.num_worlds() {
        assert_eq!(
            fast.region(w),
            slow.region(w),
            "region at world {w} of {formula}"
        );
        for y in 0..domain.height() {
            for x in 0..domain.width() {
                assert_eq!(
                    fast.stage(w, x, y),
                    slow.stage(w, x, y),
                    "stage ({x},{y},{w}) of {formula}"
                );
            }
        }
    }
    assert_eq!(fast, slow, "{formula}");
    fast.verify(formula, domain, &config).unwrap();
}

/// Distances from the targets through safe cells, by a plain queue (the test's own oracle).
fn bfs(target: &GridLayer, safe: &GridLayer, moves: &[(i32, i32)]) -> Vec<Option<usize>> {
    let (w, h) = (target.width(), target.height());
    let mut dist = vec![None; w * h];
    let mut queue = std::collections::VecDeque::new();
    for (x, y) in target.cells() {
        dist[y * w + x] = Some(0);
        queue.push_back((x, y));
    }
    while let Some((x, y)) = queue.pop_front() {
        let d = dist[y * w + x].unwrap();
        for &(dx, dy) in moves {
            let (nx, ny) = (x as i64 + dx as i64, y as i64 + dy as i64);
            if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                continue;
            }
            let (nx, ny) = (nx as usize, ny as usize);
            if safe.get(nx, ny) && dist[ny * w + nx].is_none() {
                dist[ny * w + nx] = Some(d + 1);
                queue.push_back((nx, ny));
            }
        }
    }
    dist
}

#[test]
fn reachability_on_sixty_random_floors_matches_reference_and_bfs() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let f = parse("mu Z. dock | (free | bay & kopen) & <>Z").unwrap();
    for floor in 0..64 {
        let (w, h) = (3 + rng.below(22), 2 + rng.below(14));
        let worlds = 1 + rng.below(3);
        let (model, p) = random_model(&mut rng, worlds);
        let mut d = Domain::with_model(w, h, &model).unwrap();
        let dock = rng.layer(w, h, 4);
        let free = rng.layer(w, h, 70);
        let bay = rng.layer(w, h, 20);
        d.add_layer("dock", dock.clone()).unwrap();
        d.add_layer("free", free.clone()).unwrap();
        d.add_layer("bay", bay.clone()).unwrap();
        d.add_epistemic(
            "kopen",
            &Formula::knows(del_core::AgentId::new(0), Formula::atom(p)),
        )
        .unwrap();
        let connectivity = if floor % 4 == 3 {
            Connectivity::Eight
        } else {
            Connectivity::Four
        };
        let config = Config::new().connectivity(connectivity);
        assert_same(&f, &d, config);

        // Stages are 1 + BFS distance through Safe, and routes are shortest paths.
        let kopen = model
            .extension(&Formula::knows(del_core::AgentId::new(0), Formula::atom(p)))
            .unwrap();
        let r = Evaluator::new(config).evaluate(&f, &d).unwrap();
        for world in 0..worlds {
            let lifted = kopen.contains(WorldId::new(world));
            let safe = GridLayer::from_fn(w, h, |x, y| free.get(x, y) || (bay.get(x, y) && lifted));
            let dist = bfs(&dock, &safe, connectivity.moves());
            let mut deepest = 0;
            for y in 0..h {
                for x in 0..w {
                    let expected = dist[y * w + x].map(|d| d as u32 + 1);
                    assert_eq!(
                        r.stage(world, x, y),
                        expected,
                        "floor {floor} cell ({x},{y}) world {world}"
                    );
                    if let Some(s) = expected {
                        deepest = deepest.max(s as usize);
                        let route = r.route(world, x, y).unwrap();
                        assert_eq!(route.len(), s as usize);
                        assert!(dock.get(route[route.len() - 1].0, route[route.len() - 1].1));
                        assert!(route
                            .iter()
                            .skip(1)
                            .all(|&(cx, cy)| dist[cy * w + cx].is_some()));
                    }
                }
            }
            assert!(r.iterations() >= deepest);
        }
    }
}

/// A random formula over atoms a, b (layers), c (per world), e (epistemic), the variables in
/// `scope`, and K/D over agents a and b. Negation stands only over closed formulas.
fn random_formula(
    rng: &mut Rng,
    depth: usize,
    scope: &mut Vec<String>,
    epistemic: bool,
) -> MuFormula {
    if depth == 0 || rng.chance(20) {
        let pick = rng.below(6 + 3 * scope.len());
        return match pick {
            0 => MuFormula::True,
            1 => MuFormula::False,
            2 => MuFormula::atom("a"),
            3 => MuFormula::atom("b"),
            4 => MuFormula::atom("c"),
            5 if epistemic => MuFormula::atom("e"),
            5 => MuFormula::atom("a"),
            i => MuFormula::var(&scope[(i - 6) % scope.len()]),
        };
    }
    let sub =
        |rng: &mut Rng, scope: &mut Vec<String>| random_formula(rng, depth - 1, scope, epistemic);
    match rng.below(if epistemic { 12 } else { 10 }) {
        0 | 1 => MuFormula::and(sub(rng, scope), sub(rng, scope)),
        2 | 3 => MuFormula::or(sub(rng, scope), sub(rng, scope)),
        4 => MuFormula::diamond(sub(rng, scope)),
        5 => MuFormula::square(sub(rng, scope)),
        6 | 7 => {
            let var = format!("X{}", scope.len());
            scope.push(var.clone());
            let body = sub(rng, scope);
            let step = random_step(rng, &var, epistemic);
            let guard = random_formula(rng, 1, scope, epistemic);
            scope.pop();
            // A guarded step through the new variable keeps most fixed points non-trivial.
            let body = if rng.chance(50) {
                MuFormula::or(body, MuFormula::and(guard, step))
            } else {
                MuFormula::and(body, MuFormula::or(guard, step))
            };
            if rng.chance(50) {
                MuFormula::mu(&var, body)
            } else {
                MuFormula::nu(&var, body)
            }
        }
        8 | 9 => MuFormula::not(sub(rng, &mut Vec::new())),
        10 => MuFormula::knows(if rng.chance(50) { "a" } else { "b" }, sub(rng, scope)),
        _ => MuFormula::distributed(["a", "b"], sub(rng, scope)),
    }
}

/// One modal step (◇, □, K or D) to the variable `var`.
fn random_step(rng: &mut Rng, var: &str, epistemic: bool) -> MuFormula {
    let v = MuFormula::var(var);
    match rng.below(if epistemic { 5 } else { 3 }) {
        0 | 1 => MuFormula::diamond(v),
        2 => MuFormula::square(v),
        3 => MuFormula::knows("a", MuFormula::diamond(v)),
        _ => MuFormula::distributed(["a", "b"], v),
    }
}

fn random_root(rng: &mut Rng, epistemic: bool) -> MuFormula {
    let mut scope = vec!["Z".to_owned()];
    let body = random_formula(rng, 4, &mut scope, epistemic);
    let guard = random_formula(rng, 1, &mut scope, epistemic);
    let step = random_step(rng, "Z", epistemic);
    let body = if rng.chance(50) {
        MuFormula::or(body, MuFormula::and(guard, step))
    } else {
        MuFormula::and(body, MuFormula::or(guard, step))
    };
    let root = if rng.chance(50) {
        MuFormula::mu("Z", body)
    } else {
        MuFormula::nu("Z", body)
    };
    // Now and then a root that is not a fixed point itself.
    match rng.below(10) {
        0 => MuFormula::not(root),
        1 => MuFormula::and(MuFormula::atom("b"), root),
        _ => root,
    }
}

fn random_domain<'m>(
    rng: &mut Rng,
    model: Option<&'m KripkeModel>,
    p: Option<AtomId>,
) -> Domain<'m> {
    let (w, h) = (1 + rng.below(8), 1 + rng.below(6));
    let mut d = match model {
        Some(m) => Domain::with_model(w, h, m).unwrap(),
        None => Domain::new(w, h).unwrap(),
    };
    let worlds = model.map_or(1 + rng.below(3), KripkeModel::num_worlds);
    d.add_layer("a", rng.layer(w, h, 55)).unwrap();
    d.add_layer("b", rng.layer(w, h, 45)).unwrap();
    let per_world = (0..worlds).map(|_| rng.layer(w, h, 50)).collect();
    d.add_per_world("c", per_world).unwrap();
    if let (Some(m), Some(p)) = (model, p) {
        let a = m.vocab().agent("b").unwrap();
        d.add_epistemic("e", &Formula::knows(a, Formula::atom(p)))
            .unwrap();
    }
    d
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_formulas_without_model_match_reference(seed in 1u64.., eight in any::<bool>()) {
        let mut rng = Rng(seed);
        let f = random_root(&mut rng, false);
        let d = random_domain(&mut rng, None, None);
        let connectivity = if eight { Connectivity::Eight } else { Connectivity::Four };
        assert_same(&f, &d, Config::new().connectivity(connectivity));
    }

    #[test]
    fn random_epistemic_formulas_over_random_models_match_reference(seed in 1u64..) {
        let mut rng = Rng(seed);
        let worlds = 1 + rng.below(4);
        let (model, p) = random_model(&mut rng, worlds);
        let f = random_root(&mut rng, true);
        let d = random_domain(&mut rng, Some(&model), Some(p));
        assert_same(&f, &d, Config::new());
    }

    #[test]
    fn printing_then_parsing_gives_the_same_formula(seed in 1u64..) {
        let mut rng = Rng(seed);
        let f = random_root(&mut rng, true);
        prop_assert_eq!(parse(&f.to_string()).unwrap(), f);
    }

    #[test]
    fn parser_never_panics(text in "[a-zA-Z_ ()<>\\[\\]!&|.,#\n]{0,40}") {
        let _ = parse(&text);
    }
}

#[test]
fn nested_and_alternating_fixed_points_on_random_floors_match_reference() {
    let formulas = [
        // Alternation: a ν around a μ that reads it (Büchi: reach a, forever).
        "nu Z. mu Y. a & <>Z | b & <>Y",
        "mu Z. nu Y. (a | <>Z) & (b | []Y)",
        // Same-kind nesting: the inner fixed point is warm-started.
        "mu Z. mu Y. a | <>Z & (b | <>Y)",
        "nu Z. nu Y. (c | <>Y) & (b | []Z)",
        "mu Z. a | (mu Y. b & <>Z | c & <>Y)",
        // Three levels with alternation in the middle.
        "mu X. nu Y. mu Z. a & <>X | b & []Y | c & <>Z",
        // Epistemic steps over the variable.
        "mu Z. a | K[a] <>Z | D[a,b] Z & b",
        "nu Z. c & K[b] Z & (a | <>Z)",
        "mu Z. e | b & K[a] (nu Y. Z | c & <>Y)",
        // Roots that are not fixed points: no stages, 0 iterations.
        "!(nu Z. a & <>Z)",
        "b & (mu Z. a | <>Z)",
        "!(mu Z. a | c & []Z) | K[b] e",
    ];
    let mut rng = Rng(0xDEAD_BEEF_1234_5678);
    for round in 0..12 {
        let worlds = 1 + rng.below(3);
        let (model, p) = random_model(&mut rng, worlds);
        let (w, h) = (4 + rng.below(9), 3 + rng.below(7));
        let mut d = Domain::with_model(w, h, &model).unwrap();
        let density = 20 + 10 * (round % 5) as u64;
        d.add_layer("a", rng.layer(w, h, density / 3)).unwrap();
        d.add_layer("b", rng.layer(w, h, density + 20)).unwrap();
        let per_world = (0..worlds).map(|_| rng.layer(w, h, density + 10)).collect();
        d.add_per_world("c", per_world).unwrap();
        let b = model.vocab().agent("b").unwrap();
        d.add_epistemic("e", &Formula::knows(b, Formula::atom(p)))
            .unwrap();
        for text in formulas {
            assert_same(&parse(text).unwrap(), &d, Config::new());
        }
    }
}
