//! Checks that a formula fits a vocabulary before it is evaluated, so evaluation never meets
//! an id it cannot index.

use crate::error::{CheckError, CheckErrorKind};
use crate::formula::{Formula, Group};
use crate::model::vocab_equal;
use crate::vocab::Vocabulary;

/// The deepest formula the evaluators accept. Evaluation recurses on the syntax tree, and this
/// bound keeps it well inside the stack of any thread.
pub const MAX_FORMULA_DEPTH: usize = 1000;

/// Checks every agent, atom, group and event of `formula` against `vocab`, and its depth
/// against [`MAX_FORMULA_DEPTH`].
///
/// # Errors
///
/// A [`CheckError`] naming the first unknown id, empty group or foreign event model.
pub fn check_formula(vocab: &Vocabulary, formula: &Formula) -> Result<(), CheckError> {
    // Planners check a goal at every state they meet: small formulas must not allocate.
    let mut stack: smallvec::SmallVec<[(&Formula, usize); 32]> =
        smallvec::smallvec![(formula, 1usize)];
    while let Some((f, depth)) = stack.pop() {
        if depth > MAX_FORMULA_DEPTH {
            return Err(CheckError::new(
                CheckErrorKind::TooDeep,
                format!("deeper than {MAX_FORMULA_DEPTH}"),
            ));
        }
        match f {
            Formula::Atom(p) if !vocab.has_atom(*p) => {
                return Err(CheckError::new(CheckErrorKind::UnknownAtom, p.to_string()));
            }
            Formula::Knows(a, _) | Formula::KnowsWhether(a, _) if !vocab.has_agent(*a) => {
                return Err(CheckError::new(CheckErrorKind::UnknownAgent, a.to_string()));
            }
            Formula::Everybody(g, _) | Formula::Common(g, _) | Formula::Distributed(g, _) => {
                check_group(vocab, g)?;
            }
            Formula::After { action, event, .. } => {
                if !vocab_equal(action.vocab(), vocab) {
                    return Err(CheckError::new(
                        CheckErrorKind::VocabularyMismatch,
                        action.name().to_owned(),
                    ));
                }
                if event.index() >= action.num_events() {
                    return Err(CheckError::new(
                        CheckErrorKind::UnknownEvent,
                        format!("{event} of action {}", action.name()),
                    ));
                }
            }
            _ => {}
        }
        stack.extend(f.children().into_iter().map(|c| (c, depth + 1)));
    }
    Ok(())
}

fn check_group(vocab: &Vocabulary, group: &Group) -> Result<(), CheckError> {
    match group {
        Group::All if vocab.num_agents() == 0 => Err(CheckError::new(
            CheckErrorKind::EmptyGroup,
            "{*} with no agents",
        )),
        Group::All => Ok(()),
        Group::Agents(list) if list.is_empty() => {
            Err(CheckError::new(CheckErrorKind::EmptyGroup, "{}"))
        }
        Group::Agents(list) => match list.iter().find(|a| !vocab.has_agent(**a)) {
            Some(a) => Err(CheckError::new(CheckErrorKind::UnknownAgent, a.to_string())),
            None => Ok(()),
        },
    }
}
