//! Oracle test of renaming a packed state ([`PackedRef::renamed_into`]): the words are those
//! of the canonical form of the renamed model, with and without distributed knowledge kept.

mod common;

use common::*;
use del_core::{AgentId, AtomId, DistributedGroups, PackedRef, PackedState, RenameCache};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn a_renamed_packed_state_is_the_canonical_form_of_the_renamed_model(
        m in arb_model(20),
        atoms in Just((0..ATOMS).map(AtomId::new).collect::<Vec<_>>()).prop_shuffle(),
        agents in Just((0..AGENTS).map(AgentId::new).collect::<Vec<_>>()).prop_shuffle(),
        keep in any::<bool>(),
    ) {
        let groups = if keep { every_group() } else { DistributedGroups::new() };
        let Some(packed) = PackedState::from_canonical(&m.canonical_preserving(&groups)) else {
            return Ok(());
        };
        let state: PackedRef<'_> = packed.as_packed_ref();
        let mut out = Vec::new();
        let mut cache = RenameCache::new();
        state.renamed_into(&atoms, &agents, &groups, &mut cache, &mut out).unwrap();
        let renamed = state.to_model(m.vocab()).unwrap().renamed(&atoms, &agents).unwrap();
        let expected = PackedState::from_canonical(&renamed.canonical_preserving(&groups)).unwrap();
        prop_assert_eq!(&out[..], expected.as_packed_ref().words());
        // The reads agree with the model's.
        let model = state.to_model(m.vocab()).unwrap();
        for w in model.worlds() {
            prop_assert_eq!(state.valuation(w.index()), model.valuations().world(w));
            for a in model.vocab().agents() {
                let word = model.successors(a, w).iter().fold(0u64, |acc, v| acc | 1 << v.index());
                prop_assert_eq!(state.successor_word(a, w.index()), word);
                prop_assert_eq!(state.successor_row(a)[w.index()], word);
            }
        }
    }
}
