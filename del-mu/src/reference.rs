//! The reference evaluator: plain Kleene iteration over plain booleans, recomputing the
//! whole image of the body at every step. It is the oracle the fast evaluator is tested
//! against, so it shares none of the fast evaluator's machinery (no bit planes, no padding,
//! no lowering).

use crate::domain::{AtomValue, Domain};
use crate::error::MuError;
use crate::eval::Config;
use crate::planes::Layout;
use crate::result::{FixedPointKind, MuResult};
use crate::syntax::MuFormula;
use rustc_hash::FxHashMap;

struct Reference<'d, 'm> {
    domain: &'d Domain<'m>,
    moves: &'static [(i32, i32)],
    width: usize,
    height: usize,
    worlds: usize,
    relations: FxHashMap<Vec<String>, Vec<Vec<u32>>>,
}

type Env = Vec<(String, Vec<bool>)>;

impl Reference<'_, '_> {
    fn cells(&self) -> usize {
        self.width * self.height
    }

    fn total(&self) -> usize {
        self.cells() * self.worlds
    }

    fn relation(&mut self, agents: &[String]) -> Result<&Vec<Vec<u32>>, MuError> {
        if !self.relations.contains_key(agents) {
            let rel = self.domain.relation(agents)?;
            self.relations.insert(agents.to_vec(), rel);
        }
        Ok(&self.relations[agents])
    }

    fn atom(&self, name: &str) -> Result<Vec<bool>, MuError> {
        let value: &AtomValue = self.domain.atom(name)?;
        let mut out = Vec::with_capacity(self.total());
        for w in 0..self.worlds {
            for y in 0..self.height {
                for x in 0..self.width {
                    out.push(Domain::atom_at(value, w, x, y));
                }
            }
        }
        Ok(out)
    }

    /// ◇ (`any`) or □ (`!any`) over the grid moves inside the grid.
    fn grid_step(&self, inner: &[bool], any: bool) -> Vec<bool> {
        let mut out = vec![false; self.total()];
        for w in 0..self.worlds {
            for y in 0..self.height {
                for x in 0..self.width {
                    let mut neighbours = self.moves.iter().filter_map(|&(dx, dy)| {
                        let nx = x
                            .checked_add_signed(dx as isize)
                            .filter(|&v| v < self.width)?;
                        let ny = y
                            .checked_add_signed(dy as isize)
                            .filter(|&v| v < self.height)?;
                        Some(inner[w * self.cells() + ny * self.width + nx])
                    });
                    out[w * self.cells() + y * self.width + x] = if any {
                        neighbours.any(|b| b)
                    } else {
                        neighbours.all(|b| b)
                    };
                }
            }
        }
        out
    }

    fn eval(&mut self, f: &MuFormula, env: &mut Env) -> Result<Vec<bool>, MuError> {
        Ok(match f {
            MuFormula::True => vec![true; self.total()],
            MuFormula::False => vec![false; self.total()],
            MuFormula::Atom(name) => self.atom(name)?,
            MuFormula::Var(z) => {
                let (_, value) = env
                    .iter()
                    .rev()
                    .find(|(name, _)| name == z)
                    .ok_or_else(|| MuError::new(crate::MuErrorKind::FreeVariable, z.clone()))?;
                value.clone()
            }
            MuFormula::Not(g) => self.eval(g, env)?.into_iter().map(|b| !b).collect(),
            MuFormula::And(a, b) => {
                let (a, b) = (self.eval(a, env)?, self.eval(b, env)?);
                a.iter().zip(&b).map(|(x, y)| *x && *y).collect()
            }
            MuFormula::Or(a, b) => {
                let (a, b) = (self.eval(a, env)?, self.eval(b, env)?);
                a.iter().zip(&b).map(|(x, y)| *x || *y).collect()
            }
            MuFormula::Diamond(g) => {
                let inner = self.eval(g, env)?;
                self.grid_step(&inner, true)
            }
            MuFormula::Square(g) => {
                let inner = self.eval(g, env)?;
                self.grid_step(&inner, false)
            }
            MuFormula::Knows(a, g) => self.knows(std::slice::from_ref(a), g, env)?,
            MuFormula::Distributed(group, g) => self.knows(group, g, env)?,
            MuFormula::Mu(z, body) => self.fixed_point(true, z, body, env, None)?.0,
            MuFormula::Nu(z, body) => self.fixed_point(false, z, body, env, None)?.0,
        })
    }

    fn knows(
        &mut self,
        agents: &[String],
        g: &MuFormula,
        env: &mut Env,
    ) -> Result<Vec<bool>, MuError> {
        let inner = self.eval(g, env)?;
        let cells = self.cells();
        let rel = self.relation(agents)?;
        let mut out = vec![false; inner.len()];
        for (w, succ) in rel.iter().enumerate() {
            for c in 0..cells {
                out[w * cells + c] = succ.iter().all(|&v| inner[v as usize * cells + c]);
            }
        }
        Ok(out)
    }

    /// Kleene iteration from ∅ (μ) or everything (ν); records stages when asked. Returns the
    /// fixed point and the iteration count.
    fn fixed_point(
        &mut self,
        least: bool,
        z: &str,
        body: &MuFormula,
        env: &mut Env,
        mut stages: Option<&mut Vec<u32>>,
    ) -> Result<(Vec<bool>, usize), MuError> {
        let mut current = vec![!least; self.total()];
        let mut k = 0;
        loop {
            env.push((z.to_owned(), current));
            let next = self.eval(body, env);
            current = env.pop().expect("pushed above").1;
            let next = next?;
            if next == current {
                return Ok((current, k));
            }
            k += 1;
            if let Some(stages) = stages.as_deref_mut() {
                for (i, (&before, &after)) in current.iter().zip(&next).enumerate() {
                    if before != after {
                        stages[i] = k as u32;
                    }
                }
            }
            current = next;
        }
    }
}

fn reference<'d, 'm>(domain: &'d Domain<'m>, config: &Config) -> Reference<'d, 'm> {
    Reference {
        domain,
        moves: config.connectivity.moves(),
        width: domain.width(),
        height: domain.height(),
        worlds: domain.num_worlds(),
        relations: FxHashMap::default(),
    }
}

/// Evaluates `formula` on `domain` by plain Kleene iteration.
///
/// # Complexity
///
/// O(k · |φ| · n) for n = cells × worlds and k iterations at each level of fixed-point
/// nesting (multiplied across nesting levels); the fast evaluator ([`crate::Evaluator`])
/// computes the same result in about O(|φ| · n) for alternation-free formulas.
///
/// # Errors
///
/// The errors of [`MuFormula::check`], and [`crate::MuErrorKind::UnknownAtom`],
/// [`crate::MuErrorKind::UnknownAgent`] or [`crate::MuErrorKind::NoModel`] for names the
/// domain cannot resolve.
///
/// # Example
///
/// ```
/// use del_mu::{reference, parse, Config, Domain, GridLayer};
/// let mut d = Domain::new(3, 1).unwrap();
/// d.add_layer("dock", GridLayer::from_fn(3, 1, |x, _| x == 0)).unwrap();
/// d.add_layer("safe", GridLayer::full(3, 1)).unwrap();
/// let r = reference::evaluate(&parse("mu Z. dock | safe & <>Z").unwrap(), &d, &Config::new()).unwrap();
/// assert_eq!((r.stage(0, 2, 0), r.iterations()), (Some(3), 3));
/// ```
pub fn evaluate(
    formula: &MuFormula,
    domain: &Domain<'_>,
    config: &Config,
) -> Result<MuResult, MuError> {
    formula.check()?;
    let mut r = reference(domain, config);
    let layout = Layout::new(domain.width(), domain.height(), domain.num_worlds());
    let mut env = Vec::new();
    let (region, stages, iterations, kind) = match formula {
        MuFormula::Mu(z, body) | MuFormula::Nu(z, body) => {
            let least = matches!(formula, MuFormula::Mu(..));
            let mut stages = vec![0; r.total()];
            let (region, k) = r.fixed_point(least, z, body, &mut env, Some(&mut stages))?;
            let kind = if least {
                FixedPointKind::Least
            } else {
                FixedPointKind::Greatest
            };
            (region, Some(stages), k, Some(kind))
        }
        _ => (r.eval(formula, &mut env)?, None, 0, None),
    };
    Ok(MuResult::from_unpadded(
        layout,
        config.connectivity,
        region,
        stages.as_deref(),
        iterations,
        kind,
        domain.designated(),
    ))
}

/// φ(value): one application of `body` with `var` bound to `value` (booleans indexed
/// `world · width · height + y · width + x`), for [`MuResult::verify`].
pub(crate) fn image(
    body: &MuFormula,
    var: &str,
    value: &[bool],
    domain: &Domain<'_>,
    config: &Config,
) -> Result<Vec<bool>, MuError> {
    let mut r = reference(domain, config);
    let mut env = vec![(var.to_owned(), value.to_vec())];
    r.eval(body, &mut env)
}
