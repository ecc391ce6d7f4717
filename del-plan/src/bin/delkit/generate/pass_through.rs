//! The scaled pass-through family as EPDDL text: `n` bays `t1..tn` of which exactly one is
//! open, `s` scouts `s1..ss` each covering its own bay, `c` carriers `c1..cc` (the report's
//! instance is n = 3, s = 2, c = 1), or the single-world problem in which bay `k` is open and
//! everybody knows it (for sequential planners).
//!
//! The text depends on nothing but the standard library, so the pass-through example's tests
//! read this very file to check that the problems ground as its API-built domain does
//! (`examples/pass-through/tests/family.rs`). The scouts are spread over the bays as the
//! example's `Shape::scaled` spreads them: the first covers `t1`, the last the last bay.

use std::fmt::{self, Write as _};

/// The semi-private domain: the same text as `examples/pass-through/epddl/domain.epddl`.
pub const DOMAIN: &str = include_str!("epddl/pass-through-domain.epddl");

/// The private variant (exchanges are private announcements): the same text as
/// `examples/pass-through/epddl/domain-private.epddl`.
pub const DOMAIN_PRIVATE: &str = include_str!("epddl/pass-through-domain-private.epddl");

/// One problem of the family.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Family {
    bays: usize,
    scouts: usize,
    carriers: usize,
    private: bool,
    open: Option<usize>,
}

/// An argument out of range, with the flag it came from.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct FamilyError {
    /// The flag: `--bays`, `--scouts`, `--carriers` or `--open`.
    pub argument: &'static str,
    /// What is wrong with it.
    pub reason: String,
}

impl fmt::Display for FamilyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.argument, self.reason)
    }
}

impl Family {
    /// The problem with `bays` bays, `scouts` scouts and `carriers` carriers, with private
    /// exchanges if `private`, and with only bay `open` (counted from 1) if given.
    ///
    /// # Errors
    ///
    /// No bay, no scout or more scouts than bays (each scout covers a bay of its own), no
    /// carrier, or an open bay that is not one of `1..=bays`.
    pub fn new(
        bays: usize,
        scouts: usize,
        carriers: usize,
        private: bool,
        open: Option<usize>,
    ) -> Result<Self, FamilyError> {
        let refuse = |argument, reason: String| Err(FamilyError { argument, reason });
        if bays == 0 {
            return refuse("--bays", "the family needs at least one bay".to_owned());
        }
        if scouts == 0 {
            return refuse("--scouts", "the family needs at least one scout".to_owned());
        }
        if scouts > bays {
            return refuse(
                "--scouts",
                format!("{scouts} scouts for {bays} bays: each scout covers a bay of its own"),
            );
        }
        if carriers == 0 {
            return refuse(
                "--carriers",
                "the family needs at least one carrier".to_owned(),
            );
        }
        if let Some(k) = open {
            if !(1..=bays).contains(&k) {
                return refuse(
                    "--open",
                    format!("there is no bay {k}: the bays are 1 to {bays}"),
                );
            }
        }
        Ok(Self {
            bays,
            scouts,
            carriers,
            private,
            open,
        })
    }

    /// The domain's text.
    #[must_use]
    pub fn domain(&self) -> &'static str {
        if self.private {
            DOMAIN_PRIVATE
        } else {
            DOMAIN
        }
    }

    /// The domain file's name: `domain.epddl` or `domain-private.epddl`.
    #[must_use]
    pub fn domain_file(&self) -> &'static str {
        if self.private {
            "domain-private.epddl"
        } else {
            "domain.epddl"
        }
    }

    /// The problem's name, also its file's stem: `pass-through-b6-s5-c1`, with `-private`
    /// and `-open-t2` where they apply.
    #[must_use]
    pub fn problem_name(&self) -> String {
        let mut name = format!(
            "pass-through-b{}-s{}-c{}",
            self.bays, self.scouts, self.carriers
        );
        if self.private {
            name.push_str("-private");
        }
        if let Some(k) = self.open {
            let _ = write!(name, "-open-t{k}");
        }
        name
    }

    /// The bay (counted from 0) that scout `k` (counted from 0) covers: spread evenly, the
    /// first scout on the first bay and, with two or more, the last on the last.
    fn bay_of(&self, k: usize) -> usize {
        if self.scouts == 1 {
            0
        } else {
            (k * (self.bays - 1) + (self.scouts - 1) / 2) / (self.scouts - 1)
        }
    }

    /// The problem's text: one world per bay (the bay open there), all designated, every
    /// relation total; or, with an open bay, that world alone.
    #[must_use]
    pub fn problem(&self) -> String {
        let mut agents: Vec<String> = (1..=self.carriers)
            .map(|k| format!("c{k}"))
            .chain((1..=self.scouts).map(|k| format!("s{k}")))
            .collect();
        // Alphabetical, as the API builds them: the planners break ties by the order of
        // grounding, so the two give the same policies.
        agents.sort();
        let bays: Vec<String> = (1..=self.bays).map(|k| format!("t{k}")).collect();
        let mut statics: Vec<String> = (0..self.scouts)
            .map(|k| format!("(covers s{} {})", k + 1, bays[self.bay_of(k)]))
            .collect();
        statics.extend((1..=self.carriers).map(|k| format!("(hauls c{k})")));
        let statics = statics.join(" ");
        let worlds: Vec<usize> = match self.open {
            Some(k) => vec![k],
            None => (1..=self.bays).collect(),
        };
        let world_names = worlds
            .iter()
            .map(|k| format!("w{k}"))
            .collect::<Vec<_>>()
            .join(" ");
        let mut text = String::new();
        let _ = writeln!(
            text,
            "; The scaled pass-through problem: {}, {}, {}{}.",
            count(self.bays, "bay"),
            count(self.scouts, "scout"),
            count(self.carriers, "carrier"),
            match self.open {
                Some(k) => format!("; bay t{k} is open and everybody knows it"),
                None => "; exactly one bay is open, and nobody knows which".to_owned(),
            }
        );
        let _ = writeln!(text, "; Written by `delkit generate pass-through`.");
        let _ = writeln!(text, "(define (problem {})", self.problem_name());
        let domain = if self.private {
            "pass-through-private"
        } else {
            "pass-through"
        };
        let _ = writeln!(text, "    (:domain {domain})\n");
        let _ = writeln!(
            text,
            "    (:requirements :typing :lists :multi-pointed-models)\n"
        );
        let _ = writeln!(text, "    (:agents {})\n", agents.join(" "));
        let _ = writeln!(text, "    (:objects {} - tunnel)\n", bays.join(" "));
        let _ = writeln!(text, "    (:init");
        let _ = writeln!(text, "        :worlds ({world_names})");
        let relations: Vec<String> = agents
            .iter()
            .map(|a| format!("{a} (:forall (?x ?y - world) (?x ?y))"))
            .collect();
        let _ = writeln!(
            text,
            "        :relations\n            ({})",
            relations.join("\n            ")
        );
        let labels: Vec<String> = worlds
            .iter()
            .map(|k| format!("w{k}\n                (:and (open t{k}) {statics})"))
            .collect();
        let _ = writeln!(
            text,
            "        :labels\n            ({})",
            labels.join("\n            ")
        );
        let _ = writeln!(text, "        :designated ({world_names})");
        let _ = writeln!(text, "    )\n");
        let _ = writeln!(text, "    (:goal (delivered))");
        let _ = writeln!(text, ")");
        text
    }
}

/// `1 bay`, `3 bays`.
fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_instance_covers_t1_and_t3() {
        let text = Family::new(3, 2, 1, false, None).unwrap().problem();
        assert!(text.contains("(:agents c1 s1 s2)"), "{text}");
        assert!(text.contains("(covers s1 t1) (covers s2 t3) (hauls c1)"));
        assert!(text.contains(":designated (w1 w2 w3)"));
    }

    #[test]
    fn an_open_bay_is_the_only_world() {
        let family = Family::new(6, 4, 1, false, Some(5)).unwrap();
        let text = family.problem();
        assert!(text.contains(":worlds (w5)") && text.contains(":designated (w5)"));
        assert_eq!(family.problem_name(), "pass-through-b6-s4-c1-open-t5");
    }

    #[test]
    fn out_of_range_arguments_name_their_flag() {
        let flag = |r: Result<Family, FamilyError>| r.unwrap_err().argument;
        assert_eq!(flag(Family::new(0, 1, 1, false, None)), "--bays");
        assert_eq!(flag(Family::new(3, 4, 1, false, None)), "--scouts");
        assert_eq!(flag(Family::new(3, 0, 1, false, None)), "--scouts");
        assert_eq!(flag(Family::new(3, 2, 0, false, None)), "--carriers");
        assert_eq!(flag(Family::new(3, 2, 1, false, Some(4))), "--open");
        assert_eq!(flag(Family::new(3, 2, 1, false, Some(0))), "--open");
    }
}
