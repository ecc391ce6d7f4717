//! Checking of action-type libraries: event variables, observability types, relations,
//! designated events and event conditions; then registering the action types.

use super::checker::{ActionTypeEntry, Checker};
use super::types::TypeTable;
use crate::epddl::ast::{Library, Name, Term};
use crate::epddl::diagnostics::DiagnosticKind;

fn first_duplicate(names: &[Name]) -> Option<(&Name, &Name)> {
    names.iter().enumerate().find_map(|(i, n)| {
        names[..i]
            .iter()
            .find(|m| m.text == n.text)
            .map(|first| (first, n))
    })
}

impl<'t> Checker<'t> {
    /// Checks a library and registers its action types (a later library's action type hides an
    /// earlier one of the same name, with a warning).
    pub(crate) fn check_library(&mut self, library: &'t Library) {
        let library_name = library.name.as_ref().map_or("", |n| n.text.as_str());
        let mut own: Vec<&str> = Vec::new();
        for decl in &library.action_types {
            self.set_context(Some(format!("action type `{}`", decl.name.text)));
            for names in [&decl.events, &decl.obs_types] {
                if let Some((first, again)) = first_duplicate(names) {
                    self.error(
                        DiagnosticKind::DuplicateDeclaration,
                        again.span,
                        format!(
                            "`{}` is already declared at {}:{}",
                            again.text, first.span.line, first.span.col
                        ),
                    );
                }
            }
            if decl.events.is_empty() {
                self.error(
                    DiagnosticKind::WrongArity,
                    decl.name.span,
                    "an action type needs at least one event".into(),
                );
            }
            if !decl.conditions.is_empty() {
                self.require(decl.name.span, ":events-conditions", "event conditions");
            }
            let mark = self.scope_mark();
            self.bind_fixed(&decl.events, TypeTable::EVENT);
            for relation in &decl.relations {
                if !decl.obs_types.iter().any(|o| o.text == relation.owner.text) {
                    self.error(
                        DiagnosticKind::UndeclaredObservabilityType,
                        relation.owner.span,
                        format!(
                            "`{}` is not an observability type of this action type",
                            relation.owner.text
                        ),
                    );
                }
                self.check_list(&relation.pairs, TypeTable::EVENT, &mut |c, pair| {
                    for node in [&pair.from, &pair.to] {
                        c.check_event_variable(node);
                    }
                });
            }
            for obs_type in &decl.obs_types {
                if !decl.relations.iter().any(|r| r.owner.text == obs_type.text) {
                    self.warning(
                        DiagnosticKind::SuspiciousRelation,
                        obs_type.span,
                        format!(
                            "observability type `{}` has no relation (agents of this type \
                             consider no event possible)",
                            obs_type.text
                        ),
                    );
                }
            }
            for designated in &decl.designated {
                self.check_event_variable(&Term::Variable(designated.clone()));
            }
            for conditions in &decl.conditions {
                self.check_event_variable(&Term::Variable(conditions.event.clone()));
            }
            self.leave_scope(mark);
            if own.contains(&decl.name.text.as_str()) {
                self.error(
                    DiagnosticKind::DuplicateDeclaration,
                    decl.name.span,
                    format!(
                        "action type `{}` is declared twice in library `{library_name}`",
                        decl.name.text
                    ),
                );
                continue;
            }
            own.push(decl.name.text.as_str());
            if let Some(previous) = self.action_types.get(decl.name.text.as_str()) {
                let message = format!(
                    "action type `{}` of library `{library_name}` hides the one of library `{}`",
                    decl.name.text, previous.library
                );
                self.warning(
                    DiagnosticKind::DuplicateDeclaration,
                    decl.name.span,
                    message,
                );
            }
            self.action_types.insert(
                decl.name.text.as_str(),
                ActionTypeEntry {
                    library: library_name,
                    decl,
                },
            );
        }
    }

    /// An end of an event pair or a designated event: a variable of type `event`.
    fn check_event_variable(&mut self, term: &Term) {
        match term {
            Term::Entity(n) => self.error(
                DiagnosticKind::UnexpectedToken,
                n.span,
                format!("expected an event variable, found the name `{}`", n.text),
            ),
            Term::Variable(_) => {
                self.check_term_against(term, &[TypeTable::EVENT], "event");
            }
        }
    }
}
