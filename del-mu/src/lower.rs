//! Lowering of a checked formula to the fast evaluator's form: negation normal form in
//! which every fixed point is a least one, atoms are bit planes, and modalities name their
//! relation by index.
//!
//! A greatest fixed point νZ. φ becomes the complement of μZ'. ¬φ[¬Z'/Z] (`CoMu`): its stages
//! of leaving are then the stages at which the complement's cells enter. Because negation
//! stands only over closed subformulas, every occurrence of a variable is lowered with the
//! same polarity as its binder's body unless a `CoMu` boundary lies between them, in which
//! case it reads the complement of the variable (`negated`).

use crate::domain::{AtomValue, Domain};
use crate::error::MuError;
use crate::planes::{Layout, Planes};
use crate::syntax::MuFormula;
use std::rc::Rc;

/// One relation over worlds (K_a, or D_G through the intersection), with its converse.
#[derive(Debug)]
pub(crate) struct WorldRelation {
    pub succ: Vec<Vec<u32>>,
    pub pred: Vec<Vec<u32>>,
    /// The interior cells of the worlds without successors, where the box holds vacuously.
    pub vacuous: Planes,
    agents: Vec<String>,
}

#[derive(Debug)]
pub(crate) enum Ir {
    Const(Rc<Planes>),
    Var {
        var: usize,
        negated: bool,
    },
    Or(Box<Ir>, Box<Ir>),
    And(Box<Ir>, Box<Ir>),
    Dia(Box<Ir>),
    Square(Box<Ir>),
    /// Every successor through relation `rel` (K_a, D_G).
    RelBox(usize, Box<Ir>),
    /// Some successor through relation `rel` (the dual, from negated K or D).
    RelDia(usize, Box<Ir>),
    /// μ var. body.
    Mu {
        var: usize,
        body: Box<Ir>,
        free: Vec<usize>,
    },
    /// The complement of μ var. body (a ν, or a negated μ).
    CoMu {
        var: usize,
        body: Box<Ir>,
        free: Vec<usize>,
    },
}

impl Ir {
    /// The variables free in this node, sorted.
    pub fn free_vars(&self) -> Vec<usize> {
        let mut out = Vec::new();
        self.collect_free(&mut out);
        out.sort_unstable();
        out.dedup();
        out
    }

    fn collect_free(&self, out: &mut Vec<usize>) {
        match self {
            Ir::Const(_) => {}
            Ir::Var { var, .. } => out.push(*var),
            Ir::Or(a, b) | Ir::And(a, b) => {
                a.collect_free(out);
                b.collect_free(out);
            }
            Ir::Dia(a) | Ir::Square(a) | Ir::RelBox(_, a) | Ir::RelDia(_, a) => a.collect_free(out),
            Ir::Mu { free, .. } | Ir::CoMu { free, .. } => out.extend(free),
        }
    }
}

pub(crate) struct Lowered {
    pub root: Ir,
    pub num_vars: usize,
    pub relations: Vec<WorldRelation>,
}

struct Lowerer<'d, 'm> {
    domain: &'d Domain<'m>,
    layout: Layout,
    interior: Rc<Planes>,
    empty: Rc<Planes>,
    /// Enclosing binders: name, var id, the polarity their body was lowered with.
    scope: Vec<(String, usize, bool)>,
    num_vars: usize,
    relations: Vec<WorldRelation>,
    /// Atoms read so far, with their complement once a negation needed it.
    atoms: Vec<(String, Rc<Planes>, Option<Rc<Planes>>)>,
}

impl Lowerer<'_, '_> {
    fn atom(&mut self, name: &str, negated: bool) -> Result<Rc<Planes>, MuError> {
        let i = match self.atoms.iter().position(|(n, _, _)| n == name) {
            Some(i) => i,
            None => {
                let planes = match self.domain.atom(name)? {
                    AtomValue::Uniform(layer) => Planes::from_layer(&self.layout, layer),
                    AtomValue::PerWorld(layers) => Planes::from_layers(&self.layout, layers),
                    AtomValue::WorldBits(bits) => Planes::from_world_bits(&self.layout, bits),
                };
                self.atoms.push((name.to_owned(), Rc::new(planes), None));
                self.atoms.len() - 1
            }
        };
        let (_, pos, neg) = &mut self.atoms[i];
        if !negated {
            return Ok(pos.clone());
        }
        let interior = &self.interior;
        Ok(neg
            .get_or_insert_with(|| Rc::new(pos.complement_within(interior)))
            .clone())
    }

    fn relation(&mut self, agents: &[String]) -> Result<usize, MuError> {
        if let Some(i) = self.relations.iter().position(|r| r.agents == agents) {
            return Ok(i);
        }
        let succ = self.domain.relation(agents)?;
        let mut pred = vec![Vec::new(); succ.len()];
        let mut vacuous = Planes::empty(&self.layout);
        for (w, targets) in succ.iter().enumerate() {
            for &v in targets {
                pred[v as usize].push(w as u32);
            }
            if targets.is_empty() {
                for g in self.layout.world_cells(w) {
                    vacuous.insert(g);
                }
            }
        }
        self.relations.push(WorldRelation {
            succ,
            pred,
            vacuous,
            agents: agents.to_vec(),
        });
        Ok(self.relations.len() - 1)
    }

    fn binder(
        &mut self,
        name: &str,
        body: &MuFormula,
        body_negated: bool,
        complement: bool,
    ) -> Result<Ir, MuError> {
        let var = self.num_vars;
        self.num_vars += 1;
        self.scope.push((name.to_owned(), var, body_negated));
        let body = self.lower(body, body_negated);
        self.scope.pop();
        let body = Box::new(body?);
        let free = body.free_vars().into_iter().filter(|&v| v != var).collect();
        Ok(if complement {
            Ir::CoMu { var, body, free }
        } else {
            Ir::Mu { var, body, free }
        })
    }

    /// Lowers `f` (when `negated` is false) or ¬f in negation normal form (when true).
    fn lower(&mut self, f: &MuFormula, negated: bool) -> Result<Ir, MuError> {
        let boxed = |ir: Ir| Box::new(ir);
        Ok(match f {
            MuFormula::True | MuFormula::False => {
                let full = matches!(f, MuFormula::True) != negated;
                Ir::Const(if full {
                    self.interior.clone()
                } else {
                    self.empty.clone()
                })
            }
            MuFormula::Atom(name) => Ir::Const(self.atom(name, negated)?),
            MuFormula::Var(z) => {
                let &(_, var, polarity) = self
                    .scope
                    .iter()
                    .rev()
                    .find(|(name, _, _)| name == z)
                    .ok_or_else(|| MuError::new(crate::MuErrorKind::FreeVariable, z.clone()))?;
                Ir::Var {
                    var,
                    negated: polarity != negated,
                }
            }
            MuFormula::Not(g) => self.lower(g, !negated)?,
            MuFormula::And(a, b) | MuFormula::Or(a, b) => {
                let (a, b) = (
                    boxed(self.lower(a, negated)?),
                    boxed(self.lower(b, negated)?),
                );
                if matches!(f, MuFormula::And(..)) != negated {
                    Ir::And(a, b)
                } else {
                    Ir::Or(a, b)
                }
            }
            MuFormula::Diamond(g) | MuFormula::Square(g) => {
                let g = boxed(self.lower(g, negated)?);
                if matches!(f, MuFormula::Diamond(..)) != negated {
                    Ir::Dia(g)
                } else {
                    Ir::Square(g)
                }
            }
            MuFormula::Knows(a, g) => self.modal(std::slice::from_ref(a), g, negated)?,
            MuFormula::Distributed(group, g) => self.modal(group, g, negated)?,
            // ¬μZ.φ is the complement of μZ.φ; ¬νZ.φ is μZ'.¬φ[¬Z'/Z].
            MuFormula::Mu(z, body) => self.binder(z, body, false, negated)?,
            MuFormula::Nu(z, body) => self.binder(z, body, true, !negated)?,
        })
    }

    fn modal(&mut self, agents: &[String], g: &MuFormula, negated: bool) -> Result<Ir, MuError> {
        let rel = self.relation(agents)?;
        let g = Box::new(self.lower(g, negated)?);
        Ok(if negated {
            Ir::RelDia(rel, g)
        } else {
            Ir::RelBox(rel, g)
        })
    }
}

/// Lowers a checked formula; atoms and agents are resolved against `domain`.
pub(crate) fn lower(
    formula: &MuFormula,
    domain: &Domain<'_>,
    layout: Layout,
    interior: Rc<Planes>,
) -> Result<Lowered, MuError> {
    let mut l = Lowerer {
        domain,
        layout,
        empty: Rc::new(Planes::empty(&layout)),
        interior,
        scope: Vec::new(),
        num_vars: 0,
        relations: Vec::new(),
        atoms: Vec::new(),
    };
    let root = l.lower(formula, false)?;
    Ok(Lowered {
        root,
        num_vars: l.num_vars,
        relations: l.relations,
    })
}
