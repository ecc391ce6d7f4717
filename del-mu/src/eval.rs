//! The fast evaluator: closed subformulas once as bit planes, fixed points by semi-naive
//! (frontier) propagation that records each cell's Kleene stage, inner fixed points
//! warm-started where that is sound and recomputed where it is not.
//!
//! Every fixed point is a least one after lowering (see [`crate::lower`]), so propagation
//! only ever adds cells. A fixed point μZ. φ is solved in rounds: round k hands the cells that
//! entered Z at stage k (the frontier) to the leaves reading Z, and each node of φ turns the
//! new cells of its operands into its own new cells (a ◇ node marks the neighbours of each
//! new cell, an ∧ node keeps the new cells of one operand that the other holds, and so on).
//! After the round, the body's new cells are exactly Z_{k+1} \ Z_k, the cells of stage k + 1.
//! Each cell enters each node once, so a round costs the size of its frontier, not of the
//! grid.
//!
//! An inner μY inside the body of Z only grows as Z grows and its old value is a post-fixed
//! point of its new body, so it continues from where it stopped (warm start). The complement
//! of an inner μ (a ν of the formula) would have to shrink, which propagation cannot do; it is
//! recomputed from scratch whenever a variable it reads changes (alternation by nesting).
//!
//! The reachability formula μZ. (T ∨ (S ∧ ◇Z)) is recognised after constant folding and
//! solved by the kernel of [`crate::reach`], a breadth-first search in all but name.

use crate::domain::Domain;
use crate::error::MuError;
use crate::grid::Connectivity;
use crate::lower::{lower, Ir, WorldRelation};
use crate::planes::{Layout, Planes};
use crate::reach::{reach, Reached};
use crate::result::{FixedPointKind, MuResult};
use crate::syntax::MuFormula;
use std::rc::Rc;

/// Evaluation settings, passed by value.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Default)]
pub struct Config {
    pub(crate) connectivity: Connectivity,
    pub(crate) generic_only: bool,
}

impl Config {
    /// Four-connectivity.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets the grid moves of ◇ and □.
    #[must_use]
    pub fn connectivity(mut self, connectivity: Connectivity) -> Self {
        self.connectivity = connectivity;
        self
    }

    /// The grid moves of ◇ and □.
    #[must_use]
    pub fn get_connectivity(&self) -> Connectivity {
        self.connectivity
    }

    /// Whether the reachability kernel may solve a root of the form μZ. (T ∨ (S ∧ ◇Z))
    /// (the default). Turning it off makes the generic semi-naive engine solve it, with the
    /// same result; that is for tests and benchmarks of the engine.
    #[must_use]
    pub fn reachability_kernel(mut self, enabled: bool) -> Self {
        self.generic_only = !enabled;
        self
    }

    /// Whether the reachability kernel may be used.
    #[must_use]
    pub fn get_reachability_kernel(&self) -> bool {
        !self.generic_only
    }
}

/// The fast evaluator (immutable; one can serve any number of evaluations).
///
/// # Complexity
///
/// For an alternation-free formula, O(|φ| · n · m) for n = cells × worlds and m moves per
/// cell (plus the relation sizes for K and D), independently of the number of iterations.
/// An alternating inner fixed point is recomputed at each step of the one around it.
///
/// # Example
///
/// ```
/// use del_mu::{parse, Config, Domain, Evaluator, GridLayer};
/// let mut d = Domain::new(5, 1).unwrap();
/// d.add_layer("dock", GridLayer::from_fn(5, 1, |x, _| x == 0)).unwrap();
/// d.add_layer("safe", GridLayer::from_fn(5, 1, |x, _| x != 2)).unwrap();
/// let f = parse("mu Z. dock | safe & <>Z").unwrap();
/// let r = Evaluator::new(Config::new()).evaluate(&f, &d).unwrap();
/// assert_eq!((r.stage(0, 1, 0), r.stage(0, 3, 0), r.iterations()), (Some(2), None, 2));
/// assert_eq!(r, del_mu::reference::evaluate(&f, &d, &Config::new()).unwrap());
/// ```
#[derive(Clone, Debug, Default)]
pub struct Evaluator {
    config: Config,
}

impl Evaluator {
    /// An evaluator with the given settings.
    #[must_use]
    pub fn new(config: Config) -> Self {
        Self { config }
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Evaluates `formula` at every (cell, world) pair of `domain`; the result is exactly
    /// the reference's ([`crate::reference::evaluate`]): region, every stage and the iteration
    /// count.
    ///
    /// # Errors
    ///
    /// As [`crate::reference::evaluate`].
    pub fn evaluate(&self, formula: &MuFormula, domain: &Domain<'_>) -> Result<MuResult, MuError> {
        formula.check()?;
        let layout = Layout::new(domain.width(), domain.height(), domain.num_worlds());
        let interior = Rc::new(Planes::interior(&layout));
        let lowered = lower(formula, domain, layout, interior.clone())?;
        let ctx = Ctx::new(
            layout,
            interior,
            self.config.connectivity,
            lowered.relations,
        );
        let mut arena = vec![Planes::empty(&layout); lowered.num_vars];
        let mut root = lowered.root;
        fold_closed(&mut root, true, &mut arena, &ctx);
        // Stages belong to a fixed point at the root of the formula as written (a negated μ
        // lowers to a complemented μ too, but reports no stages).
        // The result's arrays are made here, in their final order and encoding (unpadded,
        // bool and int32 with −1 for no stage), so that a caller hands them on as they are.
        let (region, stages, iterations) = match &root {
            Ir::Mu { var, body, .. } | Ir::CoMu { var, body, .. } if formula.is_fixed_point() => {
                let complemented = matches!(root, Ir::CoMu { .. });
                let mut solver = Solver::new(body, Some(*var), &[*var], &mut arena, &ctx);
                let kernel = (!self.config.generic_only)
                    .then(|| solver.as_reach(*var))
                    .flatten();
                match kernel {
                    Some((target, safe)) => {
                        let Reached {
                            mut region,
                            stages,
                            iterations,
                        } = reach(&ctx, &target, &safe);
                        if complemented {
                            region.iter_mut().for_each(|cell| *cell = !*cell);
                        }
                        (region, stages, iterations)
                    }
                    None => {
                        let mut padded = vec![0u32; layout.total_bits()];
                        let iterations = solver.run(&[], &mut arena, &ctx, Some(&mut padded)).1;
                        let value = std::mem::replace(&mut arena[*var], Planes::empty(&layout));
                        let region = if complemented {
                            value.complement_within(&ctx.interior)
                        } else {
                            value
                        };
                        let stages = layout.unpad_stages(&padded);
                        (region.to_bools(&layout), stages, iterations)
                    }
                }
            }
            other => {
                let region = evaluate_ir(other, &mut arena, &ctx);
                (region.to_bools(&layout), vec![-1; layout.cells()], 0)
            }
        };
        let kind = match formula {
            MuFormula::Mu(..) => Some(FixedPointKind::Least),
            MuFormula::Nu(..) => Some(FixedPointKind::Greatest),
            _ => None,
        };
        Ok(MuResult {
            layout,
            connectivity: self.config.connectivity,
            region,
            stages,
            iterations,
            kind,
            designated: domain.designated(),
        })
    }
}

/// What every solver of one evaluation shares.
pub(crate) struct Ctx {
    pub(crate) layout: Layout,
    pub(crate) interior: Rc<Planes>,
    pub(crate) offsets: Vec<isize>,
    /// Interior cells with no grid neighbour, where □ holds vacuously (none unless the grid
    /// has a single cell).
    square_vacuous: Option<Planes>,
    relations: Vec<WorldRelation>,
}

impl Ctx {
    pub(crate) fn new(
        layout: Layout,
        interior: Rc<Planes>,
        connectivity: Connectivity,
        relations: Vec<WorldRelation>,
    ) -> Self {
        let offsets = layout.offsets(connectivity);
        // Every cell of a grid of two or more cells has a neighbour in both connectivities.
        let square_vacuous = (layout.width * layout.height == 1).then(|| interior.as_ref().clone());
        Self {
            layout,
            interior,
            offsets,
            square_vacuous,
            relations,
        }
    }
}

#[inline]
pub(crate) fn neighbour(g: u32, offset: isize) -> u32 {
    (g as isize + offset) as u32
}

/// Replaces every closed subformula below the root by its value, computed once here, so that
/// a fixed point that is recomputed (alternation) does not recompute what never changes.
fn fold_closed(ir: &mut Ir, is_root: bool, arena: &mut [Planes], ctx: &Ctx) {
    if !is_root && !matches!(ir, Ir::Const(_)) && ir.free_vars().is_empty() {
        *ir = Ir::Const(Rc::new(evaluate_ir(ir, arena, ctx)));
        return;
    }
    match ir {
        Ir::Const(_) | Ir::Var { .. } => {}
        Ir::Or(a, b) | Ir::And(a, b) => {
            fold_closed(a, false, arena, ctx);
            fold_closed(b, false, arena, ctx);
        }
        Ir::Dia(a) | Ir::Square(a) | Ir::RelBox(_, a) | Ir::RelDia(_, a) => {
            fold_closed(a, false, arena, ctx);
        }
        Ir::Mu { body, .. } | Ir::CoMu { body, .. } => fold_closed(body, false, arena, ctx),
    }
}

/// The value of a node that reads no live variable, with the variables it reads taken from
/// `arena`.
fn evaluate_ir(ir: &Ir, arena: &mut [Planes], ctx: &Ctx) -> Planes {
    match ir {
        Ir::Const(p) => (**p).clone(),
        Ir::Var {
            var,
            negated: false,
        } => arena[*var].clone(),
        Ir::Var { var, negated: true } => arena[*var].complement_within(&ctx.interior),
        Ir::Mu { var, body, .. } | Ir::CoMu { var, body, .. } => {
            let mut solver = Solver::new(body, Some(*var), &[*var], arena, ctx);
            solver.run(&[], arena, ctx, None);
            let value = std::mem::replace(&mut arena[*var], Planes::empty(&ctx.layout));
            if matches!(ir, Ir::CoMu { .. }) {
                value.complement_within(&ctx.interior)
            } else {
                value
            }
        }
        // Boolean combinations of constants are computed a word at a time.
        Ir::Or(a, b) => {
            let mut value = evaluate_ir(a, arena, ctx);
            value.union_with(&evaluate_ir(b, arena, ctx));
            value
        }
        Ir::And(a, b) => {
            let mut value = evaluate_ir(a, arena, ctx);
            value.intersect_with(&evaluate_ir(b, arena, ctx));
            value
        }
        _ => {
            let mut solver = Solver::new(ir, None, &[], arena, ctx);
            solver.pass(&[], true, arena, ctx);
            std::mem::replace(
                &mut solver.values[solver.nodes.len() - 1],
                Planes::empty(&ctx.layout),
            )
        }
    }
}

/// A node of a solver's body, with operands by index (operands come first).
enum Node<'ir> {
    Const(Rc<Planes>),
    /// A variable whose new cells arrive as deltas.
    Live(usize),
    Or(usize, usize),
    And(usize, usize),
    Dia(usize),
    /// mask ∧ ◇operand, for a constant mask.
    MaskedDia(Rc<Planes>, usize),
    Square(usize),
    RelBox(usize, usize),
    RelDia(usize, usize),
    /// An inner μ that grows with the live variables: continued, never restarted.
    Warm(Box<Solver<'ir>>),
    /// A complemented inner μ that reads live variables: recomputed when they change.
    Cold {
        ir: &'ir Ir,
        reads: Vec<usize>,
    },
}

/// If `a ∧ b` is a constant (reading no live variable) and a ◇, the constant and the operand
/// of the ◇.
fn masked_diamond<'ir>(a: &'ir Ir, b: &'ir Ir, live: &[usize]) -> Option<(&'ir Ir, &'ir Ir)> {
    let constant = |ir: &Ir| ir.free_vars().iter().all(|v| !live.contains(v));
    match (a, b) {
        (mask, Ir::Dia(step)) | (Ir::Dia(step), mask) if constant(mask) => Some((mask, step)),
        _ => None,
    }
}

/// The semi-naive state of one body: each node's current value and new cells.
struct Solver<'ir> {
    own: Option<usize>,
    nodes: Vec<Node<'ir>>,
    values: Vec<Planes>,
    deltas: Vec<Vec<u32>>,
    started: bool,
}

impl<'ir> Solver<'ir> {
    /// A solver of `body` whose variables `live` arrive as deltas (`own` among them, the
    /// variable this solver iterates, if any); every other variable is read from `arena`
    /// now, as a constant. The own variable starts empty.
    fn new(
        body: &'ir Ir,
        own: Option<usize>,
        live: &[usize],
        arena: &mut [Planes],
        ctx: &Ctx,
    ) -> Self {
        if let Some(v) = own {
            arena[v] = Planes::empty(&ctx.layout);
        }
        let mut solver = Solver {
            own,
            nodes: Vec::new(),
            values: Vec::new(),
            deltas: Vec::new(),
            started: false,
        };
        solver.add(body, true, live, arena, ctx);
        solver.values = solver
            .nodes
            .iter()
            .map(|_| Planes::empty(&ctx.layout))
            .collect();
        solver.deltas = solver.nodes.iter().map(|_| Vec::new()).collect();
        solver
    }

    fn add(
        &mut self,
        ir: &'ir Ir,
        is_root: bool,
        live: &[usize],
        arena: &mut [Planes],
        ctx: &Ctx,
    ) -> usize {
        let reads: Vec<usize> = ir
            .free_vars()
            .into_iter()
            .filter(|v| live.contains(v))
            .collect();
        let node = if reads.is_empty() && !is_root && !matches!(ir, Ir::Const(_)) {
            // Reads nothing that changes while this solver runs: a constant, computed once.
            Node::Const(Rc::new(evaluate_ir(ir, arena, ctx)))
        } else {
            match ir {
                Ir::Const(p) => Node::Const(p.clone()),
                Ir::Var { var, negated } => {
                    if reads.is_empty() {
                        Node::Const(Rc::new(evaluate_ir(ir, arena, ctx)))
                    } else {
                        debug_assert!(!negated, "a live variable is read positively");
                        Node::Live(*var)
                    }
                }
                Ir::Or(a, b) => {
                    let (a, b) = (
                        self.add(a, false, live, arena, ctx),
                        self.add(b, false, live, arena, ctx),
                    );
                    Node::Or(a, b)
                }
                Ir::And(a, b) => match masked_diamond(a, b, live) {
                    // A ◇ under a constant is one node: the usual guarded step of a route.
                    Some((mask, step)) => {
                        let mask = match mask {
                            Ir::Const(p) => p.clone(),
                            other => Rc::new(evaluate_ir(other, arena, ctx)),
                        };
                        Node::MaskedDia(mask, self.add(step, false, live, arena, ctx))
                    }
                    None => {
                        let (a, b) = (
                            self.add(a, false, live, arena, ctx),
                            self.add(b, false, live, arena, ctx),
                        );
                        Node::And(a, b)
                    }
                },
                Ir::Dia(a) => Node::Dia(self.add(a, false, live, arena, ctx)),
                Ir::Square(a) => Node::Square(self.add(a, false, live, arena, ctx)),
                Ir::RelBox(r, a) => Node::RelBox(*r, self.add(a, false, live, arena, ctx)),
                Ir::RelDia(r, a) => Node::RelDia(*r, self.add(a, false, live, arena, ctx)),
                Ir::Mu { var, body, .. } => {
                    let mut inner_live = live.to_vec();
                    inner_live.push(*var);
                    Node::Warm(Box::new(Solver::new(
                        body,
                        Some(*var),
                        &inner_live,
                        arena,
                        ctx,
                    )))
                }
                Ir::CoMu { .. } => Node::Cold { ir, reads },
            }
        };
        self.nodes.push(node);
        self.nodes.len() - 1
    }

    /// Recognises μZ. (T ∨ (S ∧ ◇Z)) and μZ. (T ∨ ◇Z), in either operand order.
    fn as_reach(&self, own: usize) -> Option<(Rc<Planes>, Option<Rc<Planes>>)> {
        let constant = |i: usize| match &self.nodes[i] {
            Node::Const(p) => Some(p.clone()),
            _ => None,
        };
        let dia_of_own = |i: usize| matches!(self.nodes[i], Node::Dia(j) if matches!(self.nodes[j], Node::Live(v) if v == own));
        let Node::Or(a, b) = self.nodes[self.nodes.len() - 1] else {
            return None;
        };
        let (target, step) = match (constant(a), constant(b)) {
            (Some(t), _) => (t, b),
            (_, Some(t)) => (t, a),
            _ => return None,
        };
        if dia_of_own(step) {
            return Some((target, None));
        }
        if let Node::MaskedDia(mask, j) = &self.nodes[step] {
            return matches!(self.nodes[*j], Node::Live(v) if v == own)
                .then(|| (target, Some(mask.clone())));
        }
        let Node::And(c, d) = self.nodes[step] else {
            return None;
        };
        match (constant(c), constant(d)) {
            (Some(s), _) if dia_of_own(d) => Some((target, Some(s))),
            (_, Some(s)) if dia_of_own(c) => Some((target, Some(s))),
            _ => None,
        }
    }

    /// Runs rounds until the own variable is stable, starting with the deltas `outer` of
    /// the live variables of enclosing solvers. Returns the cells the own variable gained and
    /// the number of rounds that added cells; records stage = round when asked.
    fn run(
        &mut self,
        outer: &[(usize, Vec<u32>)],
        arena: &mut [Planes],
        ctx: &Ctx,
        mut stages: Option<&mut Vec<u32>>,
    ) -> (Vec<u32>, usize) {
        let own = self.own.expect("run is for fixed points");
        let root = self.nodes.len() - 1;
        let mut live: Vec<(usize, Vec<u32>)> = outer.to_vec();
        live.push((own, Vec::new()));
        let own_slot = live.len() - 1;
        // Only an inner fixed point reports what it gained; the root records stages instead.
        let report = stages.is_none();
        let mut gained = Vec::new();
        let mut rounds = 0;
        loop {
            let first = !self.started;
            self.started = true;
            self.pass(&live, first, arena, ctx);
            // The new frontier becomes the own variable's delta, and the old delta's buffer
            // is handed back to the root node so that no round allocates.
            let mut frontier = std::mem::take(&mut live[own_slot].1);
            std::mem::swap(&mut frontier, &mut self.deltas[root]);
            if frontier.is_empty() {
                return (gained, rounds);
            }
            rounds += 1;
            for &g in &frontier {
                arena[own].insert(g);
            }
            if let Some(stages) = stages.as_deref_mut() {
                for &g in &frontier {
                    stages[g as usize] = rounds as u32;
                }
            }
            if report {
                gained.extend_from_slice(&frontier);
            }
            // The outer deltas were consumed by the first pass.
            for (_, delta) in &mut live[..own_slot] {
                delta.clear();
            }
            live[own_slot].1 = frontier;
        }
    }

    /// One propagation pass: each node turns its operands' new cells into its own. On the
    /// first pass every leaf hands over its whole current value.
    fn pass(&mut self, live: &[(usize, Vec<u32>)], first: bool, arena: &mut [Planes], ctx: &Ctx) {
        // Values are allocated on the first pass, so that a body solved by the reachability
        // kernel never pays for them.
        if self.values.is_empty() {
            self.values = self
                .nodes
                .iter()
                .map(|_| Planes::empty(&ctx.layout))
                .collect();
        }
        for i in 0..self.nodes.len() {
            let mut out = std::mem::take(&mut self.deltas[i]);
            out.clear();
            let (before, rest) = self.values.split_at_mut(i);
            let value = &mut rest[0];
            let deltas = &self.deltas;
            let mut push = |g: u32, out: &mut Vec<u32>| {
                if value.insert(g) {
                    out.push(g);
                }
            };
            let boxed = matches!(self.nodes[i], Node::RelBox(..));
            match &mut self.nodes[i] {
                Node::Const(p) => {
                    if first {
                        for g in p.ones() {
                            push(g, &mut out);
                        }
                    }
                }
                Node::Live(v) => {
                    if first {
                        for g in arena[*v].ones() {
                            push(g, &mut out);
                        }
                    } else if let Some((_, d)) = live.iter().find(|(w, _)| w == v) {
                        for &g in d {
                            push(g, &mut out);
                        }
                    }
                }
                Node::Or(a, b) => {
                    for &g in deltas[*a].iter().chain(&deltas[*b]) {
                        push(g, &mut out);
                    }
                }
                Node::And(a, b) => {
                    for &g in &deltas[*a] {
                        if before[*b].contains(g) {
                            push(g, &mut out);
                        }
                    }
                    for &g in &deltas[*b] {
                        if before[*a].contains(g) {
                            push(g, &mut out);
                        }
                    }
                }
                Node::Dia(a) => {
                    for &g in &deltas[*a] {
                        for &o in &ctx.offsets {
                            let h = neighbour(g, o);
                            if ctx.interior.contains(h) {
                                push(h, &mut out);
                            }
                        }
                    }
                }
                Node::MaskedDia(mask, a) => {
                    // The mask is inside the grid, so it also keeps moves from leaving it.
                    for &g in &deltas[*a] {
                        for &o in &ctx.offsets {
                            let h = neighbour(g, o);
                            if mask.contains(h) {
                                push(h, &mut out);
                            }
                        }
                    }
                }
                Node::Square(a) => {
                    if let (true, Some(vacuous)) = (first, &ctx.square_vacuous) {
                        for g in vacuous.ones() {
                            push(g, &mut out);
                        }
                    }
                    let operand = &before[*a];
                    for &g in &deltas[*a] {
                        for &o in &ctx.offsets {
                            let h = neighbour(g, o);
                            if ctx.interior.contains(h)
                                && ctx.offsets.iter().all(|&p| {
                                    let n = neighbour(h, p);
                                    !ctx.interior.contains(n) || operand.contains(n)
                                })
                            {
                                push(h, &mut out);
                            }
                        }
                    }
                }
                Node::RelBox(r, a) | Node::RelDia(r, a) => {
                    let rel = &ctx.relations[*r];
                    if first && boxed {
                        for g in rel.vacuous.ones() {
                            push(g, &mut out);
                        }
                    }
                    let plane = ctx.layout.plane_bits as u32;
                    let operand = &before[*a];
                    for &g in &deltas[*a] {
                        let (world, cell) = (g / plane, g % plane);
                        for &w in &rel.pred[world as usize] {
                            let all = !boxed
                                || rel.succ[w as usize]
                                    .iter()
                                    .all(|&v| operand.contains(v * plane + cell));
                            if all {
                                push(w * plane + cell, &mut out);
                            }
                        }
                    }
                }
                Node::Warm(inner) => {
                    let outer: Vec<(usize, Vec<u32>)> = live.to_vec();
                    let (gained, _) = inner.run(&outer, arena, ctx, None);
                    for g in gained {
                        push(g, &mut out);
                    }
                }
                Node::Cold { ir, reads } => {
                    let changed =
                        first || live.iter().any(|(v, d)| !d.is_empty() && reads.contains(v));
                    if changed {
                        let fresh = evaluate_ir(ir, arena, ctx);
                        for g in fresh.ones() {
                            push(g, &mut out);
                        }
                    }
                }
            }
            self.deltas[i] = out;
        }
    }
}
