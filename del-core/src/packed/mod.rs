//! Small epistemic states in canonical form packed into one array of words, and the product
//! update that goes from a prepared model straight to the packed canonical form of its result.
//!
//! A planner meets hundreds of thousands of states of a few worlds each. Building every
//! successor as a [`KripkeModel`] (valuations, one relation per agent, a designated set) and
//! then its contraction (as many allocations again) costs far more than the logic does. Here a
//! state of at most [`PACKED_MAX_WORLDS`] worlds is one boxed slice: a header, the designated
//! worlds, the valuations and one successor word per agent and world. [`PreparedModel::
//! packed_update`] builds the product, contracts it and orders it canonically in the reusable
//! buffers of a [`PackedCache`], so a successor the planner has already met costs no
//! allocation at all.
//!
//! The packed form of a state is exactly its [`CanonicalState`] written as words: the fast path
//! computes the same partition, the same class numbering and the same quotient as
//! [`KripkeModel::canonical`] (the property tests in `tests/packed.rs` check it against the
//! general path on random models and actions), so two states are equal packed exactly when
//! they are bisimilar. Like plain contraction, it keeps the truth of every formula except
//! distributed knowledge of groups of two or more agents, which bisimulation does not keep
//! (see [`crate::DistributedGroups`]); an action compiled with [`PackedAction::keeping`]
//! contracts its updates as [`crate::preserving_bisimulation`] does, keeping it.

mod action;
mod contraction;
mod program;
mod rename;
mod state;
mod update;

pub use action::PackedAction;
pub use rename::RenameCache;
pub use state::{PackedRef, PackedState, PreparedPacked};
pub use update::{PackedCache, PackedUpdate};

/// The most worlds a packed state (and the product a packed update builds) may have: one
/// machine word holds any set of them.
pub const PACKED_MAX_WORLDS: usize = 64;

/// Words before the valuations: the header (worlds, stride, agents) and the designated set.
pub(crate) const HEADER: usize = 2;

/// No pair, in the table from (world, event) to product world.
pub(crate) const NO_PAIR: u8 = u8::MAX;

/// No frame: the agent observes nothing at that world.
pub(crate) const NO_FRAME: u32 = u32::MAX;

/// The header word: the number of worlds, the valuation stride and the number of agents.
pub(crate) fn header(num_worlds: usize, stride: usize, num_agents: usize) -> u64 {
    debug_assert!(num_worlds <= PACKED_MAX_WORLDS && stride < 1 << 24);
    num_worlds as u64 | (stride as u64) << 8 | (num_agents as u64) << 32
}

/// The worlds of a word, lowest first.
pub(crate) fn bits(mut word: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (word != 0).then(|| {
            let b = word.trailing_zeros() as usize;
            word &= word - 1;
            b
        })
    })
}

/// A word with the lowest `n` bits set.
pub(crate) fn low_bits(n: usize) -> u64 {
    if n >= 64 {
        u64::MAX
    } else {
        (1u64 << n) - 1
    }
}
