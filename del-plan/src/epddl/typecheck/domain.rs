//! Checking of a domain: its type hierarchy, constants, predicates, events and actions
//! (action types, event arguments, event conditions and observability conditions).

use rustc_hash::FxHashMap;

use super::checker::{Checker, EntityKind, EventSig, PredicateSig};
use super::formulas::{is_propositional, FormulaRole};
use super::types::{TypeId, TypeTable};
use crate::epddl::ast::{
    ActionDecl, Domain, Effect, EventCondition, EventDecl, ObsCondition, TypeRef,
};
use crate::epddl::diagnostics::DiagnosticKind;

impl<'t> Checker<'t> {
    /// Declares the domain's types and checks the hierarchy.
    pub(crate) fn declare_types(&mut self, domain: &'t Domain) {
        self.set_context(Some("types declaration".into()));
        if let Some(first) = domain.types.first() {
            self.require(first.name.span, ":typing", "declaring types");
        }
        let mut declared: Vec<(TypeId, &'t crate::epddl::ast::TypeDecl)> = Vec::new();
        for decl in &domain.types {
            let name = &decl.name;
            if let Some(existing) = self.types.get(&name.text) {
                match self.types.span(existing) {
                    None => self.error(
                        DiagnosticKind::ReservedName,
                        name.span,
                        format!(
                            "`{}` is a reserved type and cannot be redeclared",
                            name.text
                        ),
                    ),
                    Some(span) => self.error(
                        DiagnosticKind::DuplicateDeclaration,
                        name.span,
                        format!(
                            "type `{}` is already declared at {}:{}",
                            name.text, span.line, span.col
                        ),
                    ),
                }
                continue;
            }
            let id = self.types.add(&name.text, name.span);
            declared.push((id, decl));
        }
        for &(id, decl) in &declared {
            let Some(parent) = &decl.parent else { continue };
            let Some(parent_id) = self.resolve_type(&TypeRef::Named(parent.clone())) else {
                continue;
            };
            let parent_id = parent_id[0];
            if !self.types.is_specializable(parent_id) {
                self.error(
                    DiagnosticKind::BadTypeHierarchy,
                    parent.span,
                    format!("type `{}` cannot have subtypes", parent.text),
                );
                continue;
            }
            if self.types.is_subtype(parent_id, id) {
                self.error(
                    DiagnosticKind::BadTypeHierarchy,
                    parent.span,
                    format!(
                        "making `{}` a subtype of `{}` creates a cycle",
                        decl.name.text, parent.text
                    ),
                );
                continue;
            }
            self.types.set_parent(id, parent_id);
        }
    }

    /// Declares the domain's constants (any subtype of `entity`; `object` by default).
    pub(crate) fn declare_constants(&mut self, domain: &'t Domain) {
        self.set_context(Some("constants declaration".into()));
        for constant in &domain.constants {
            let ty = self.entity_type(constant.ty.as_ref(), TypeTable::OBJECT, TypeTable::ENTITY);
            let kind = if ty.is_some_and(|t| self.types.is_subtype(t, TypeTable::AGENT)) {
                EntityKind::Agent
            } else {
                EntityKind::Constant
            };
            self.declare_entity(&constant.name, ty.unwrap_or(TypeTable::OBJECT), kind);
        }
    }

    /// The single type of a declared entity, which must be below `max`.
    pub(crate) fn entity_type(
        &mut self,
        ty: Option<&TypeRef>,
        default: TypeId,
        max: TypeId,
    ) -> Option<TypeId> {
        let Some(ty) = ty else { return Some(default) };
        if let TypeRef::Either(_, span) = ty {
            self.error(
                DiagnosticKind::TypeMismatch,
                *span,
                "an entity must have a single type, not `either`".into(),
            );
            return None;
        }
        let id = self.resolve_type(ty)?[0];
        if !self.types.is_subtype(id, max) {
            let message = format!(
                "type `{}` is not a subtype of `{}`",
                self.types.name(id),
                self.types.name(max)
            );
            self.error(DiagnosticKind::TypeMismatch, ty.span(), message);
            return None;
        }
        Some(id)
    }

    /// Declares the predicates.
    pub(crate) fn declare_predicates(&mut self, domain: &'t Domain) {
        for decl in &domain.predicates {
            self.set_context(Some(format!("predicate `{}`", decl.name.text)));
            if decl.is_fact {
                self.require(decl.span, ":facts", "`:fact` predicates");
            }
            let mark = self.scope_mark();
            let params = self.bind_params(&decl.params, TypeTable::OBJECT);
            self.leave_scope(mark);
            if let Some(previous) = self.predicates.get(decl.name.text.as_str()) {
                let span = previous.span;
                self.error(
                    DiagnosticKind::DuplicateDeclaration,
                    decl.name.span,
                    format!(
                        "predicate `{}` is already declared at {}:{}",
                        decl.name.text, span.line, span.col
                    ),
                );
                continue;
            }
            self.predicates.insert(
                decl.name.text.as_str(),
                PredicateSig {
                    params,
                    is_fact: decl.is_fact,
                    span: decl.name.span,
                },
            );
        }
    }

    /// Declares the events' signatures (so that actions may refer to them in any order).
    pub(crate) fn declare_events(&mut self, domain: &'t Domain) {
        for event in &domain.events {
            self.set_context(Some(format!("event `{}`", event.name.text)));
            let mark = self.scope_mark();
            let params = self.bind_params(&event.params, TypeTable::OBJECT);
            self.leave_scope(mark);
            if let Some(previous) = self.events.get(event.name.text.as_str()) {
                let span = previous.decl.name.span;
                self.error(
                    DiagnosticKind::DuplicateDeclaration,
                    event.name.span,
                    format!(
                        "event `{}` is already declared at {}:{}",
                        event.name.text, span.line, span.col
                    ),
                );
                continue;
            }
            self.events.insert(
                event.name.text.as_str(),
                EventSig {
                    decl: event,
                    params,
                },
            );
        }
    }

    /// Checks an event's precondition and effects.
    pub(crate) fn check_event(&mut self, event: &'t EventDecl) {
        self.set_context(Some(format!("event `{}`", event.name.text)));
        let mark = self.scope_mark();
        // Duplicates and undeclared types were reported when the signature was declared.
        let diagnostics_before = self.diagnostics.len();
        self.bind_params(&event.params, TypeTable::OBJECT);
        self.diagnostics.truncate(diagnostics_before);
        if let Some(pre) = &event.precondition {
            self.check_formula(pre, FormulaRole::Precondition);
        }
        if let Some(effects) = &event.effects {
            self.require(event.name.span, ":ontic-actions", "effects");
            self.check_list(effects, TypeTable::OBJECT, &mut |c, effect| match effect {
                Effect::Literal(l) => c.check_literal(l, "an effect"),
                Effect::When(cond, literals, span) | Effect::Iff(cond, literals, span) => {
                    c.require(*span, ":conditional-effects", "conditional effects");
                    c.check_formula(cond, FormulaRole::Postcondition);
                    c.check_list(literals, TypeTable::OBJECT, &mut |c, l| {
                        c.check_literal(l, "an effect")
                    });
                }
            });
        }
        self.leave_scope(mark);
    }

    /// Checks an action: parameters, action type and events, observability conditions.
    pub(crate) fn check_action(&mut self, action: &'t ActionDecl) {
        self.set_context(Some(format!("action `{}`", action.name.text)));
        let mark = self.scope_mark();
        self.enter_comprehension(&action.params, TypeTable::OBJECT);
        let signature = &action.signature;
        let type_name = signature.action_type.text.as_str();
        let is_basic = type_name == "basic" && !self.action_types.contains_key("basic");
        let (event_vars, obs_types): (Vec<&str>, Vec<&'t str>) = if is_basic {
            (vec!["?e"], Vec::new())
        } else if let Some(entry) = self.action_types.get(type_name) {
            (
                entry.decl.events.iter().map(|e| e.text.as_str()).collect(),
                entry
                    .decl
                    .obs_types
                    .iter()
                    .map(|o| o.text.as_str())
                    .collect(),
            )
        } else {
            self.error(
                DiagnosticKind::UndeclaredActionType,
                signature.action_type.span,
                format!(
                    "undeclared action type `{type_name}` (not `basic` and not in any loaded library)"
                ),
            );
            self.check_event_refs(action);
            self.leave_scope(mark);
            return;
        };
        if !is_basic {
            self.require(
                signature.action_type.span,
                ":partial-observability",
                "action types other than `basic`",
            );
        }
        if event_vars.len() != signature.events.len() {
            self.error(
                DiagnosticKind::WrongArity,
                signature.action_type.span,
                format!(
                    "action type `{type_name}` has {} event{}, found {}",
                    event_vars.len(),
                    if event_vars.len() == 1 { "" } else { "s" },
                    signature.events.len()
                ),
            );
        }
        self.check_event_refs(action);
        if !is_basic && event_vars.len() == signature.events.len() {
            self.check_event_conditions(action);
        }
        match &action.obs_conditions {
            Some(conditions) => self.check_obs_conditions(action, conditions, &obs_types, is_basic),
            None if !is_basic => self.error(
                DiagnosticKind::MissingObservability,
                action.name.span,
                format!(
                    "action `{}` of type `{type_name}` needs `:observability-conditions`",
                    action.name.text
                ),
            ),
            None => {}
        }
        self.leave_scope(mark);
    }

    fn check_event_refs(&mut self, action: &'t ActionDecl) {
        for event_ref in &action.signature.events {
            let name = event_ref.event.text.as_str();
            match self.events.get(name) {
                None => {
                    self.error(
                        DiagnosticKind::UndeclaredEvent,
                        event_ref.event.span,
                        format!("undeclared event `{name}`"),
                    );
                    for arg in &event_ref.args {
                        self.term_type(arg);
                    }
                }
                Some(sig) => {
                    let params = sig.params.clone();
                    let event = sig.decl;
                    self.warn_plank_capture(event, event_ref);
                    self.check_args(
                        &format!("event `{name}`"),
                        event_ref.event.span,
                        &event_ref.args,
                        &params,
                    );
                }
            }
        }
    }

    /// Warns when an event parameter has the name of a variable of the action but receives
    /// another term: delkit binds the parameter to the argument, while plank resolves the name
    /// to the action's variable.
    fn warn_plank_capture(
        &mut self,
        event: &'t EventDecl,
        event_ref: &'t crate::epddl::ast::EventRef,
    ) {
        for (param, arg) in event.params.iter().zip(&event_ref.args) {
            let name = param.name.text.as_str();
            let passes_itself =
                matches!(arg, crate::epddl::ast::Term::Variable(v) if v.text == name);
            if !passes_itself && self.lookup_variable(name).is_some() {
                self.warning(
                    DiagnosticKind::PlankDivergence,
                    arg.span(),
                    format!(
                        "event `{}` calls its parameter `{name}`, like a parameter of this action, \
                         but receives `{}`: delkit binds `{name}` to `{}`, plank to the action's \
                         `{name}`",
                        event.name.text,
                        arg.name().text,
                        arg.name().text
                    ),
                );
            }
        }
    }

    /// Checks the conditions the action type puts on the events bound to its variables.
    fn check_event_conditions(&mut self, action: &'t ActionDecl) {
        let Some(entry) = self
            .action_types
            .get(action.signature.action_type.text.as_str())
        else {
            return;
        };
        let decl = entry.decl;
        let bound: FxHashMap<&str, usize> = decl
            .events
            .iter()
            .enumerate()
            .map(|(i, v)| (v.text.as_str(), i))
            .collect();
        for conditions in &decl.conditions {
            let Some(&index) = bound.get(conditions.event.text.as_str()) else {
                continue;
            };
            let event_ref = &action.signature.events[index];
            let Some(sig) = self.events.get(event_ref.event.text.as_str()) else {
                continue;
            };
            let event = sig.decl;
            let trivial_pre = event
                .precondition
                .as_ref()
                .is_none_or(|p| matches!(p.kind, crate::epddl::ast::FormulaKind::True));
            let trivial_post = event.effects.is_none();
            let prop_pre = event.precondition.as_ref().is_none_or(is_propositional);
            let prop_post = event.effects.as_ref().is_none_or(|effects| {
                let mut all = true;
                effects.for_each_element(&mut |e| {
                    if let Effect::When(c, _, _) | Effect::Iff(c, _, _) = e {
                        all &= is_propositional(c);
                    }
                });
                all
            });
            for &(condition, _) in &conditions.conditions {
                let (holds, requirement) = match condition {
                    EventCondition::TrivialPrecondition => (trivial_pre, "a trivial precondition"),
                    EventCondition::NonTrivialPrecondition => {
                        (!trivial_pre, "a non-trivial precondition")
                    }
                    EventCondition::TrivialPostconditions => (trivial_post, "no effects"),
                    EventCondition::NonTrivialPostconditions => (!trivial_post, "effects"),
                    EventCondition::TrivialEvent => (
                        trivial_pre && trivial_post,
                        "a trivial precondition and no effects",
                    ),
                    EventCondition::NonTrivialEvent => (
                        !trivial_pre || !trivial_post,
                        "a non-trivial precondition or effects",
                    ),
                    EventCondition::PropositionalPrecondition => {
                        (prop_pre, "a propositional precondition")
                    }
                    EventCondition::PropositionalPostconditions => {
                        (prop_post, "propositional effect conditions")
                    }
                    EventCondition::PropositionalEvent => (
                        prop_pre && prop_post,
                        "a propositional precondition and effect conditions",
                    ),
                };
                if !holds {
                    self.error(
                        DiagnosticKind::EventConditionViolated,
                        event_ref.event.span,
                        format!(
                            "action type `{}` requires its event `{}` to have {requirement}, \
                             but event `{}` does not",
                            decl.name.text, conditions.event.text, event.name.text
                        ),
                    );
                }
            }
        }
    }

    fn check_obs_conditions(
        &mut self,
        action: &'t ActionDecl,
        conditions: &'t crate::epddl::ast::List<ObsCondition>,
        obs_types: &[&'t str],
        is_basic: bool,
    ) {
        let type_name = action.signature.action_type.text.clone();
        let check_type = |c: &mut Self, name: &crate::epddl::ast::Name| {
            if !obs_types.contains(&name.text.as_str()) {
                let known = if is_basic {
                    "it has none".to_string()
                } else {
                    format!("it has `{}`", obs_types.join("`, `"))
                };
                c.error(
                    DiagnosticKind::UndeclaredObservabilityType,
                    name.span,
                    format!(
                        "observability type `{}` is not one of action type `{type_name}` ({known})",
                        name.text
                    ),
                );
            }
        };
        let mut defaults = Vec::new();
        let mut open_ended = Vec::new();
        self.check_list(
            conditions,
            TypeTable::AGENT,
            &mut |c, condition| match condition {
                ObsCondition::Static {
                    agent, obs_type, ..
                } => {
                    c.check_agent(agent, false);
                    check_type(c, obs_type);
                }
                ObsCondition::IfThenElse {
                    agent,
                    branches,
                    otherwise,
                    span,
                } => {
                    c.check_agent(agent, false);
                    for (cond, obs_type) in branches {
                        c.check_formula(cond, FormulaRole::ObsCondition);
                        check_type(c, obs_type);
                    }
                    match otherwise {
                        Some(obs_type) => check_type(c, obs_type),
                        None => open_ended.push(*span),
                    }
                }
                ObsCondition::Default { obs_type, span } => {
                    check_type(c, obs_type);
                    defaults.push(*span);
                }
            },
        );
        for extra in defaults.iter().skip(1) {
            self.error(
                DiagnosticKind::DuplicateDefault,
                *extra,
                "only one `default` observability condition is allowed".into(),
            );
        }
        if defaults.is_empty() {
            for span in open_ended {
                self.error(
                    DiagnosticKind::MissingObservability,
                    span,
                    "an `if` observability condition needs an `else` branch or a `default` condition"
                        .into(),
                );
            }
        }
    }
}
