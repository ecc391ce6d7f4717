//! EPDDL requirements: the known requirement keywords and how one requirement implies others
//! (`:del` implies `:typing`, `:general-formulas` implies every `:negative-…`, and so on).

use rustc_hash::FxHashSet;

/// Every requirement EPDDL defines, plus delkit's `:distributed-knowledge`.
pub(crate) const KNOWN: &[&str] = &[
    ":agent-groups",
    ":common-knowledge",
    ":conditional-effects",
    ":del",
    ":disjunctive-formulas",
    ":disjunctive-goals",
    ":disjunctive-list-formulas",
    ":disjunctive-obs-conditions",
    ":disjunctive-postconditions",
    ":disjunctive-preconditions",
    ":distributed-knowledge",
    ":equality",
    ":events-conditions",
    ":existential-formulas",
    ":existential-goals",
    ":existential-list-formulas",
    ":existential-obs-conditions",
    ":existential-postconditions",
    ":existential-preconditions",
    ":facts",
    ":finitary-S5-theories",
    ":general-formulas",
    ":general-frames",
    ":general-goals",
    ":general-list-formulas",
    ":general-obs-conditions",
    ":general-postconditions",
    ":general-preconditions",
    ":group-modalities",
    ":KD45-frames",
    ":knowing-whether",
    ":list-comprehensions",
    ":lists",
    ":modal-formulas",
    ":modal-goals",
    ":modal-obs-conditions",
    ":modal-postconditions",
    ":modal-preconditions",
    ":multi-pointed-models",
    ":negative-formulas",
    ":negative-goals",
    ":negative-list-formulas",
    ":negative-obs-conditions",
    ":negative-postconditions",
    ":negative-preconditions",
    ":ontic-actions",
    ":pal",
    ":partial-observability",
    ":quantified-formulas",
    ":quantified-goals",
    ":quantified-list-formulas",
    ":quantified-obs-conditions",
    ":quantified-postconditions",
    ":quantified-preconditions",
    ":static-common-knowledge",
    ":typing",
    ":universal-formulas",
    ":universal-goals",
    ":universal-list-formulas",
    ":universal-obs-conditions",
    ":universal-postconditions",
    ":universal-preconditions",
];

/// The kinds of formula whose features have their own requirements (`:negative-goals`, …).
pub(crate) const FORMULA_KINDS: [&str; 5] = [
    "preconditions",
    "postconditions",
    "obs-conditions",
    "goals",
    "list-formulas",
];

const FEATURES: [&str; 6] = [
    "negative",
    "disjunctive",
    "modal",
    "existential",
    "universal",
    "quantified",
];

/// The requirements in force for one file: the declared ones and all they imply.
#[derive(Debug, Default, Clone)]
pub(crate) struct RequirementSet {
    set: FxHashSet<String>,
}

impl RequirementSet {
    /// The closure of `declared` under EPDDL's implications.
    pub(crate) fn expand<'a>(declared: impl IntoIterator<Item = &'a str>) -> Self {
        let mut set: FxHashSet<String> = declared.into_iter().map(str::to_string).collect();
        // `:facts` follows from `:static-common-knowledge` only when that is declared, not when
        // it is itself implied by `:common-knowledge`.
        let static_ck_declared = set.contains(":static-common-knowledge");
        // Every rule only adds requirements, so iterating to a fixed point terminates.
        loop {
            let before = set.len();
            let mut add = Vec::new();
            let has = |r: &str| set.contains(r);
            if has(":del") {
                add.extend(
                    [
                        ":typing",
                        ":equality",
                        ":partial-observability",
                        ":ontic-actions",
                        ":multi-pointed-models",
                        ":general-formulas",
                    ]
                    .map(String::from),
                );
            }
            for feature in [
                "general",
                "negative",
                "disjunctive",
                "quantified",
                "existential",
                "universal",
                "modal",
            ] {
                if has(&format!(":{feature}-formulas")) {
                    add.extend(FORMULA_KINDS.iter().map(|k| format!(":{feature}-{k}")));
                }
            }
            for kind in FORMULA_KINDS {
                if has(&format!(":general-{kind}")) {
                    add.extend(FEATURES.iter().map(|f| format!(":{f}-{kind}")));
                }
                if has(&format!(":negative-{kind}")) {
                    add.push(format!(":disjunctive-{kind}"));
                }
                if has(&format!(":quantified-{kind}")) {
                    add.push(format!(":universal-{kind}"));
                    add.push(format!(":existential-{kind}"));
                }
            }
            if FEATURES
                .iter()
                .chain(&["general"])
                .any(|f| has(&format!(":{f}-postconditions")))
            {
                add.push(":conditional-effects".into());
            }
            if has(":finitary-S5-theories") {
                add.extend([":common-knowledge", ":knowing-whether"].map(String::from));
            }
            if static_ck_declared {
                add.extend([":group-modalities", ":facts"].map(String::from));
            }
            if has(":common-knowledge") {
                add.extend([":group-modalities", ":static-common-knowledge"].map(String::from));
            }
            if has(":agent-groups") || has(":group-modalities") {
                add.push(":lists".into());
            }
            set.extend(add);
            if set.len() == before {
                return RequirementSet { set };
            }
        }
    }

    /// Whether `requirement` is in force.
    pub(crate) fn contains(&self, requirement: &str) -> bool {
        self.set.contains(requirement)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn implications_are_closed() {
        let set = RequirementSet::expand([":del"]);
        assert!(set.contains(":typing"));
        assert!(set.contains(":negative-goals"));
        assert!(set.contains(":disjunctive-list-formulas"));
        assert!(set.contains(":conditional-effects"));
        let set = RequirementSet::expand([":finitary-S5-theories"]);
        assert!(set.contains(":group-modalities"));
        assert!(set.contains(":lists"));
        assert!(!set.contains(":typing"));
        let set = RequirementSet::expand([":negative-preconditions"]);
        assert!(set.contains(":disjunctive-preconditions"));
        assert!(!set.contains(":disjunctive-goals"));
    }
}
