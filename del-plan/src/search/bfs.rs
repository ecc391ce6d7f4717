//! Breadth-first search for a shortest action sequence.

use super::space::{Applied, Budget, Expansion, StateSpace};
use super::{Outcome, PlannerConfig, SearchError, SearchProgress, Sequence, Stats};
use crate::ground_task::GroundTask;
use del_core::PackedCache;
use std::collections::VecDeque;
use std::sync::Arc;

/// How many queued states each thread expands before their results are interned: enough to
/// make a thread worth starting, few enough that the results are still in cache when they are
/// interned.
const STATES_PER_THREAD: usize = 64;

/// Breadth-first search over canonical states, testing the goal when a state is first
/// generated (with unit costs the first goal generated is at least depth).
///
/// States are taken from the queue a chunk at a time; their successors are computed on
/// [`PlannerConfig::threads`] threads (computing reads the state table only), then interned
/// and goal-tested in queue order on this one. That is the order of a one-state-at-a-time
/// search, so the plan and the statistics do not depend on the number of threads.
///
/// # Complexity
///
/// One product update, contraction and canonicalisation per (state, applicable action) pair,
/// over the states within the plan's depth; one stored canonical state per distinct state.
pub(super) fn search(
    task: &GroundTask,
    config: PlannerConfig,
    progress: Option<Arc<SearchProgress>>,
) -> Result<(Outcome<Sequence>, Stats), SearchError> {
    let mut space = StateSpace::new(task, config)
        .with_move_pruning()
        .with_progress(progress);
    // The initial contraction (and, with a clock start, grounding) counts in the time limit.
    if let Some(reason) = space.exceeded() {
        return Ok((Outcome::Stopped(reason), space.finish()));
    }
    if space.is_goal(0)? {
        return Ok((Outcome::Solved(sequence(&space, &[], 0)), space.finish()));
    }
    if space.dead_end(false) {
        return Ok((Outcome::Unsolvable, space.finish()));
    }
    // parent[t] = (state it was first reached from, action that reached it).
    let mut parent: Vec<(usize, usize)> = vec![(usize::MAX, usize::MAX)];
    let mut queue = VecDeque::from([0usize]);
    let mut workers = Workers::new(config.threads());
    let mut expansions: Vec<Expansion> = Vec::new();
    while !queue.is_empty() {
        let take = workers.chunk_size(queue.len());
        let chunk: Vec<usize> = queue.drain(..queue.len().min(take)).collect();
        workers.compute(&space, &chunk, &parent, &mut expansions)?;
        for (&state, expansion) in chunk.iter().zip(&expansions) {
            if let Some(reason) = space.exceeded() {
                return Ok((Outcome::Stopped(reason), space.finish()));
            }
            space.stats.expansions += 1;
            let mut found = None;
            space.intern_expansion(expansion, |space, applied| {
                record_new(
                    space,
                    state,
                    &applied,
                    &mut parent,
                    &mut found,
                    |space, next| {
                        if space.is_goal(next)? {
                            return Ok(true);
                        }
                        queue.push_back(next);
                        Ok(false)
                    },
                )
            })?;
            if let Some(goal) = found {
                return Ok((
                    Outcome::Solved(sequence(&space, &parent, goal)),
                    space.finish(),
                ));
            }
            if let Some(reason) = space.exceeded() {
                return Ok((Outcome::Stopped(reason), space.finish()));
            }
            space.report(|| depth(&parent, state));
        }
    }
    Ok((Outcome::Unsolvable, space.finish()))
}

/// The threads a breadth-first search computes successors on: the search's own until the
/// queue holds enough states to share out (most searches end sooner, and a pool costs a
/// thread start per worker), then a pool of the configured size.
struct Workers {
    threads: usize,
    pool: Option<Pool>,
    /// Whether the pool was asked for (a pool the system refuses is not asked for again).
    asked: bool,
    /// One scratch cache per worker.
    caches: Vec<PackedCache>,
}

impl Workers {
    fn new(threads: usize) -> Self {
        Self {
            threads,
            pool: None,
            asked: false,
            caches: vec![PackedCache::new()],
        }
    }

    /// How many states to take from a queue of `queued`: one at a time on one thread (its
    /// results never leave the cache), a share per worker on several.
    fn chunk_size(&mut self, queued: usize) -> usize {
        if !self.asked && self.threads > 1 && queued >= 2 * STATES_PER_THREAD * self.threads {
            self.asked = true;
            self.pool = new_pool(self.threads);
            if let Some(pool) = &self.pool {
                self.caches
                    .resize_with(pool_threads(pool), PackedCache::new);
            }
        }
        if self.caches.len() > 1 {
            STATES_PER_THREAD * self.caches.len()
        } else {
            1
        }
    }

    /// Computes the successors of each state of `chunk` into `out` (one expansion per
    /// state), sharing the chunk out among the workers in contiguous parts; `parent` gives
    /// the action that first reached each state, for move pruning.
    fn compute(
        &mut self,
        space: &StateSpace<'_>,
        chunk: &[usize],
        parent: &[(usize, usize)],
        out: &mut Vec<Expansion>,
    ) -> Result<(), SearchError> {
        out.resize_with(chunk.len(), Expansion::default);
        let all = space.num_actions();
        let work =
            |states: &[usize], outs: &mut [Expansion], cache: &mut PackedCache, budget: Budget| {
                states.iter().zip(outs).try_for_each(|(&state, expansion)| {
                    let after = Some(parent[state].1).filter(|&a| a != usize::MAX);
                    space.compute(state, false, 0..all, after, budget, cache, expansion)
                })
            };
        let outs = &mut out[..chunk.len()];
        let Some(pool) = self.pool.as_ref().filter(|_| chunk.len() > 1) else {
            // One state at a time: it is interned next, against the table it is computed on.
            return work(chunk, outs, &mut self.caches[0], Budget::All);
        };
        share_out(
            pool,
            chunk,
            outs,
            &mut self.caches,
            |states, outs, cache| work(states, outs, cache, Budget::TimeOnly),
        )
    }
}

/// A pool of worker threads: rayon's, with the `parallel` feature.
#[cfg(feature = "parallel")]
type Pool = rayon::ThreadPool;

/// Without the `parallel` feature there is no pool: the type has no value, and breadth-first
/// search computes every successor on its own thread.
#[cfg(not(feature = "parallel"))]
#[derive(Debug)]
enum Pool {}

#[cfg(feature = "parallel")]
fn new_pool(threads: usize) -> Option<Pool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .ok()
}

#[cfg(not(feature = "parallel"))]
fn new_pool(_threads: usize) -> Option<Pool> {
    None
}

#[cfg(feature = "parallel")]
fn pool_threads(pool: &Pool) -> usize {
    pool.current_num_threads()
}

#[cfg(not(feature = "parallel"))]
fn pool_threads(pool: &Pool) -> usize {
    match *pool {}
}

/// Runs `work` on contiguous parts of `chunk`, one part per cache, on the pool's threads.
#[cfg(feature = "parallel")]
fn share_out(
    pool: &Pool,
    chunk: &[usize],
    outs: &mut [Expansion],
    caches: &mut [PackedCache],
    work: impl Fn(&[usize], &mut [Expansion], &mut PackedCache) -> Result<(), SearchError> + Sync,
) -> Result<(), SearchError> {
    let part = chunk.len().div_ceil(caches.len());
    let mut results: Vec<Result<(), SearchError>> = Vec::new();
    results.resize_with(caches.len(), || Ok(()));
    let work = &work;
    pool.scope(|scope| {
        for (((states, outs), cache), result) in chunk
            .chunks(part)
            .zip(outs.chunks_mut(part))
            .zip(caches.iter_mut())
            .zip(results.iter_mut())
        {
            scope.spawn(move |_| *result = work(states, outs, cache));
        }
    });
    results.into_iter().collect()
}

#[cfg(not(feature = "parallel"))]
fn share_out(
    pool: &Pool,
    _chunk: &[usize],
    _outs: &mut [Expansion],
    _caches: &mut [PackedCache],
    _work: impl Fn(&[usize], &mut [Expansion], &mut PackedCache) -> Result<(), SearchError>,
) -> Result<(), SearchError> {
    match *pool {}
}

/// Records the parent link of the whole result of `applied` if it is a state met for the
/// first time, and hands it to `visit`; returns whether `visit` stopped there (and sets
/// `found`).
fn record_new(
    space: &mut StateSpace<'_>,
    state: usize,
    applied: &Applied,
    parent: &mut Vec<(usize, usize)>,
    found: &mut Option<usize>,
    visit: impl FnOnce(&mut StateSpace<'_>, usize) -> Result<bool, SearchError>,
) -> Result<bool, SearchError> {
    let next = applied.whole;
    if next < parent.len() {
        return Ok(false);
    }
    parent.push((state, applied.action));
    if visit(space, next)? {
        *found = Some(next);
        return Ok(true);
    }
    Ok(false)
}

/// Expands `state` for a sequential planner: applies every action in order (the state is
/// prepared once for all of them), interns each whole result, records the parent link of each
/// state met for the first time and hands it to `visit`, which says whether to stop there.
/// Returns the state `visit` stopped at.
pub(super) fn expand_new(
    space: &mut StateSpace<'_>,
    state: usize,
    parent: &mut Vec<(usize, usize)>,
    mut visit: impl FnMut(&mut StateSpace<'_>, usize) -> Result<bool, SearchError>,
) -> Result<Option<usize>, SearchError> {
    space.stats.expansions += 1;
    let mut found = None;
    space.expand(state, false, |space, applied| {
        record_new(space, state, &applied, parent, &mut found, &mut visit)
    })?;
    Ok(found)
}

/// The number of parent links from `state` back to state 0.
pub(super) fn depth(parent: &[(usize, usize)], mut state: usize) -> usize {
    let mut depth = 0;
    while state != 0 {
        state = parent[state].0;
        depth += 1;
    }
    depth
}

/// The actions along the parent links from state 0 to `end`, mapped back to the task's
/// real actions where the states are representatives under symmetry.
pub(super) fn sequence(space: &StateSpace<'_>, parent: &[(usize, usize)], end: usize) -> Sequence {
    let mut steps = Vec::new();
    let mut at = end;
    while at != 0 {
        let (from, action) = parent[at];
        steps.push((from, action));
        at = from;
    }
    steps.reverse();
    let actions = space.real_sequence(&steps);
    let task = space.task();
    Sequence {
        names: actions
            .iter()
            .map(|&a| task.actions[a].name().to_owned())
            .collect(),
        actions,
    }
}
