//! The switches of the search's pruning techniques (`--no-relaxation` and the like): each is
//! on by default, and each can be turned off alone to measure what it does.

use clap::Args;
use del_plan::search::PlannerConfig;

/// The techniques `plan` can switch off.
#[derive(Args, Debug, Clone, Copy, Default)]
pub struct Techniques {
    /// Do not try to prove the goal out of reach by the relaxation before searching (the
    /// designated worlds no event tells apart, the atoms no usable action changes).
    #[arg(long)]
    pub no_relaxation: bool,
    /// AO* keeps no memo of the states it has proved unsolvable.
    #[arg(long)]
    pub no_unsolvable_memo: bool,
    /// AO*'s size phase searches without lower bounds on sizes (the same policy, for
    /// measuring what they save).
    #[arg(long)]
    pub no_size_bounds: bool,
    /// bfs does not skip, at a state first reached by an action, the earlier actions that
    /// commute with it on every state, and aostar does not look their results up (the plan
    /// and the states met are the same; for measuring what it saves).
    #[arg(long)]
    pub no_commutation: bool,
    /// AO* starts every value at 1 instead of the depth bound (the layers of actions that
    /// must still act before the goal can hold; the policy is the same).
    #[arg(long)]
    pub no_depth_bound: bool,
    /// No symmetry reduction: every state is its own representative (the outcome and the
    /// plan's length, depth and size are the same, the plan may be another one's image
    /// under a symmetry of the task; for measuring what it saves).
    #[arg(long, conflicts_with = "symmetry")]
    pub no_symmetry: bool,
    /// Symmetry reduction (the default for every strategy; kept so that scripts written
    /// when aostar had it off still run).
    #[arg(long)]
    pub symmetry: bool,
}

impl Techniques {
    /// `config` with these switches.
    pub fn apply(self, config: PlannerConfig) -> PlannerConfig {
        let config = config
            .with_relaxation(!self.no_relaxation)
            .with_unsolvable_memo(!self.no_unsolvable_memo)
            .with_size_bounds(!self.no_size_bounds)
            .with_commutation(!self.no_commutation)
            .with_depth_bound(!self.no_depth_bound);
        if self.symmetry || self.no_symmetry {
            config.with_symmetry(self.symmetry)
        } else {
            config
        }
    }
}
