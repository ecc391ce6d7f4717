//! A naive reference evaluator: the satisfaction relation read off its definition, one world
//! at a time, with no sharing. It is slow on purpose and exists to check the bitset
//! evaluator of [`KripkeModel::extension`] (the oracle tests).

use crate::error::{CheckError, CheckErrorKind};
use crate::formula::Formula;
use crate::ids::WorldId;
use crate::model::KripkeModel;
use crate::sets::WorldSet;
use crate::update::full_product;
use crate::wellformed::check_formula;

/// Whether `formula` holds at `w`, by direct recursion on the definition of satisfaction.
///
/// # Complexity
///
/// Exponential in the modal depth in the worst case: nothing is shared between worlds.
///
/// # Errors
///
/// As [`KripkeModel::holds_at`].
pub fn holds(model: &KripkeModel, w: WorldId, formula: &Formula) -> Result<bool, CheckError> {
    check_formula(model.vocab(), formula)?;
    if w.index() >= model.num_worlds() {
        return Err(CheckError::new(CheckErrorKind::UnknownWorld, w.to_string()));
    }
    Ok(sat(model, w, formula))
}

fn sat(m: &KripkeModel, w: WorldId, formula: &Formula) -> bool {
    match formula {
        Formula::True => true,
        Formula::False => false,
        Formula::Atom(p) => m.holds_atom(w, *p),
        Formula::Not(f) => !sat(m, w, f),
        Formula::And(fs) => fs.iter().all(|f| sat(m, w, f)),
        Formula::Or(fs) => fs.iter().any(|f| sat(m, w, f)),
        Formula::Implies(a, b) => !sat(m, w, a) || sat(m, w, b),
        Formula::Iff(a, b) => sat(m, w, a) == sat(m, w, b),
        Formula::OneOf(fs) => fs.iter().filter(|f| sat(m, w, f)).count() == 1,
        Formula::Knows(a, f) => m.successors(*a, w).iter().all(|&v| sat(m, v, f)),
        Formula::KnowsWhether(a, f) => {
            let succ = m.successors(*a, w);
            succ.iter().all(|&v| sat(m, v, f)) || succ.iter().all(|&v| !sat(m, v, f))
        }
        Formula::Everybody(g, f) => m
            .members(g)
            .iter()
            .all(|&a| m.successors(a, w).iter().all(|&v| sat(m, v, f))),
        Formula::Distributed(g, f) => {
            let members = m.members(g);
            // The intersection of the relations, written out world by world.
            m.worlds()
                .filter(|&v| members.iter().all(|&a| m.successors(a, w).contains(&v)))
                .all(|v| sat(m, v, f))
        }
        Formula::Common(g, f) => {
            let members = m.members(g);
            let mut first = WorldSet::empty(m.num_worlds());
            for &a in &members {
                for &v in m.successors(a, w) {
                    first.insert(v);
                }
            }
            m.reachable_from(&first, &members)
                .iter()
                .all(|v| sat(m, v, f))
        }
        Formula::After {
            action,
            event,
            body,
        } => {
            if !sat(m, w, action.event(*event).precondition()) {
                return true;
            }
            let product = full_product(m, action);
            let pair = product
                .origin
                .iter()
                .position(|&(v, e)| v == w && e == *event)
                .map(WorldId::new);
            pair.is_none_or(|p| sat(&product.model, p, body))
        }
        Formula::Announce(announced, body) => {
            if !sat(m, w, announced) {
                return true;
            }
            let keep =
                WorldSet::from_ids(m.num_worlds(), m.worlds().filter(|&v| sat(m, v, announced)));
            let (restricted, old_of_new) = m.restrict_allowing_empty(&keep);
            let new = old_of_new
                .iter()
                .position(|&old| old == w)
                .map(WorldId::new)
                .expect("w satisfies the announcement, so it is kept");
            sat(&restricted, new, body)
        }
    }
}
