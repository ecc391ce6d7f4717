//! The report's Tables 2 and 3, recomputed by product update along one leaf of each policy.

use crate::domain::{Exchange, PassThrough};
use del_core::{
    trace, AtomFamily, Group, KnowledgeTable, TraceError, TraceStep, Viewpoint, Vocabulary,
};

/// The steps of the third leaf of Figure 1's policy (Table 2).
pub const TABLE_2_STEPS: [(&str, Option<&str>); 5] = [
    ("survey_east_t3", Some("e-shut")),
    ("share-shut_east_carrier_t3", None),
    ("survey_west_t1", Some("e-shut")),
    ("share-shut_west_carrier_t1", None),
    ("cross_carrier_t2", None),
];

/// The steps of the second leaf of the private variant's policy (Table 3).
pub const TABLE_3_STEPS: [(&str, Option<&str>); 4] = [
    ("survey_east_t3", Some("e-shut")),
    ("share-shut_east_west_t3", None),
    ("share-shut_west_carrier_t3", None),
    ("cross_carrier_t1", None),
];

/// Why a table could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A step names an action or event the domain does not have.
    #[error("unknown action or event `{0}`")]
    Unknown(String),
    /// A step could not be taken.
    #[error(transparent)]
    Trace(#[from] TraceError),
}

/// An empty table in the report's layout: the family `open(?)`, columns west, east, carrier
/// and D{west,east}.
///
/// # Errors
///
/// [`TableError::Unknown`] if the vocabulary lacks one of the three agents.
pub fn report_table(vocab: &Vocabulary) -> Result<KnowledgeTable, TableError> {
    let agent = |n: &str| {
        vocab
            .agent(n)
            .ok_or_else(|| TableError::Unknown(n.to_owned()))
    };
    let (west, east, carrier) = (agent("west")?, agent("east")?, agent("carrier")?);
    let family = AtomFamily::parse("open(?)").map_err(|e| TableError::Unknown(e.to_string()))?;
    let columns = vec![
        ("west".to_owned(), Viewpoint::Agent(west)),
        ("east".to_owned(), Viewpoint::Agent(east)),
        ("carrier".to_owned(), Viewpoint::Agent(carrier)),
        (
            "D{west,east}".to_owned(),
            Viewpoint::Distributed(Group::of([west, east])),
        ),
    ];
    Ok(KnowledgeTable::with_headers(family, columns))
}

/// The knowledge table of `open(?)` for west, east, carrier and D{west,east} along `steps`.
///
/// # Errors
///
/// [`TableError`] if a step names something the domain lacks or cannot be taken.
pub fn knowledge_table(
    domain: &PassThrough,
    steps: &[(&str, Option<&str>)],
) -> Result<KnowledgeTable, TableError> {
    let mut resolved = Vec::with_capacity(steps.len());
    for (action_name, event_name) in steps {
        let action = domain
            .action(action_name)
            .ok_or_else(|| TableError::Unknown((*action_name).to_owned()))?;
        let outcome = match event_name {
            None => None,
            Some(e) => Some(
                action
                    .event_by_name(e)
                    .ok_or_else(|| TableError::Unknown(format!("{action_name}:{e}")))?,
            ),
        };
        resolved.push(TraceStep {
            action: action.as_ref(),
            outcome,
        });
    }
    let (table, _) = trace(domain.initial(), &resolved, report_table(domain.vocab())?)?;
    Ok(table)
}

/// Table 2: the semi-private domain along the third leaf of Figure 1.
///
/// # Errors
///
/// As [`knowledge_table`]; none occurs for the domain as built.
pub fn table_2() -> Result<KnowledgeTable, TableError> {
    knowledge_table(&PassThrough::new(Exchange::SemiPrivate), &TABLE_2_STEPS)
}

/// Table 3: the private variant along the second leaf of its policy.
///
/// # Errors
///
/// As [`knowledge_table`]; none occurs for the domain as built.
pub fn table_3() -> Result<KnowledgeTable, TableError> {
    knowledge_table(&PassThrough::new(Exchange::Private), &TABLE_3_STEPS)
}
