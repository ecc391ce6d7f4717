//! An action's events as comparable rows, for tests that set a ground action beside its twin.

/// Each event of `m` as (name, precondition as `vocab` prints it, designated).
pub fn events(
    m: &del_core::EventModel,
    vocab: &del_core::Vocabulary,
) -> Vec<(String, String, bool)> {
    m.event_ids()
        .map(|e| {
            let event = m.event(e);
            (
                event.name().to_owned(),
                event.precondition().display(vocab).to_string(),
                m.designated().contains(e),
            )
        })
        .collect()
}
