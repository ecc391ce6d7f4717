//! The reachability kernel: μZ. (T ∨ (S ∧ ◇Z)) solved by a breadth-first search whose
//! layers are exactly the Kleene stages, writing the result's arrays as it goes.

use crate::eval::{neighbour, Ctx};
use crate::planes::Planes;
use std::rc::Rc;

/// The arrays the kernel fills, in the unpadded order and the final encoding of a result
/// (`world · width · height + y · width + x`): they become the result's arrays as they are.
pub(crate) struct ReachOut<'a> {
    /// The cells reached (starts all false).
    pub region: &'a mut [bool],
    /// Each reached cell's stage (starts all −1, the encoding of "no stage").
    pub stages: &'a mut [i32],
}

/// μZ. (T ∨ (S ∧ ◇Z)) by frontier propagation: stage 1 is T, stage k + 1 the cells of S not
/// yet reached next to a cell of stage k. Worlds do not interact through ◇, so each world is
/// solved on its own (its arrays stay in cache), with one flat queue in which the cells of
/// each stage follow those of the stage before. Which cells were reached is kept in
/// `visited`, padded bit planes, so that a move needs no bounds check; the queue carries each
/// cell's padded index (for its moves) beside its unpadded one (for the arrays of `out`,
/// written once per reached cell, when it leaves the queue). Returns the iteration count,
/// the largest stage over all worlds.
pub(crate) fn reach(
    ctx: &Ctx,
    target: &Planes,
    safe: &Option<Rc<Planes>>,
    visited: &mut Planes,
    out: ReachOut<'_>,
) -> usize {
    let safe: &Planes = safe.as_deref().unwrap_or(&ctx.interior);
    // Whether a move is admitted is predictable on floors of walls and open space and a coin
    // toss on floors of scattered obstacles, where mispredicted branches cost more than the
    // few extra instructions of the branchless loop. Scattered obstacles leave few words of
    // `safe` uniform.
    let branchless = safe.mixed_word_fraction() > 0.5;
    reach_dispatch(ctx, target, safe, visited, out, branchless) as usize
}

/// Runs the kernel loop for the connectivity's number of moves, with or without branches.
fn reach_dispatch(
    ctx: &Ctx,
    target: &Planes,
    safe: &Planes,
    visited: &mut Planes,
    out: ReachOut<'_>,
    branchless: bool,
) -> u32 {
    // A fixed number of moves lets the compiler unroll the innermost loop.
    fn moves<const N: usize>(offsets: &[isize]) -> [isize; N] {
        std::array::from_fn(|i| offsets[i])
    }
    let (o, u) = (&ctx.offsets, &ctx.unpadded_offsets);
    let k = Kernel {
        ctx,
        target,
        safe,
        visited,
        out,
    };
    match (o.len(), branchless) {
        (4, false) => k.run::<4, false>(moves(o), moves(u)),
        (4, true) => k.run::<4, true>(moves(o), moves(u)),
        (_, false) => k.run::<8, false>(moves(o), moves(u)),
        (_, true) => k.run::<8, true>(moves(o), moves(u)),
    }
}

/// The kernel's operands.
struct Kernel<'a, 'o> {
    ctx: &'a Ctx,
    target: &'a Planes,
    safe: &'a Planes,
    visited: &'a mut Planes,
    out: ReachOut<'o>,
}

impl Kernel<'_, '_> {
    /// The search with `MOVES` moves of padded offsets `offsets` and unpadded offsets
    /// `unpadded` (the same moves in the arrays' order).
    fn run<const MOVES: usize, const BRANCHLESS: bool>(
        self,
        offsets: [isize; MOVES],
        unpadded: [isize; MOVES],
    ) -> u32 {
        let Kernel {
            ctx,
            target,
            safe,
            visited,
            out,
        } = self;
        let layout = &ctx.layout;
        let plane = layout.plane_bits as u32;
        let targets: Vec<u32> = target.ones().collect();
        // (padded, unpadded) per queued cell. A world has width · height cells, each queued
        // at most once; the one extra slot takes the speculative write of the last move.
        let mut queue = vec![(0u32, 0u32); layout.width * layout.height + 1];
        let mut deepest = 0;
        for world in 0..layout.num_worlds as u32 {
            let mut tail = 0;
            for &g in targets.iter().filter(|&&g| g / plane == world) {
                visited.insert(g);
                queue[tail] = (g, layout.unpadded(g));
                tail += 1;
            }
            // The cells of stage k are queue[layer_start .. layer_end] for the current k.
            let (mut head, mut layer_end, mut stage) = (0, 0, 0);
            while head < tail {
                if head == layer_end {
                    stage += 1;
                    layer_end = tail;
                }
                let (g, u) = queue[head];
                head += 1;
                out.stages[u as usize] = stage;
                out.region[u as usize] = true;
                for (o, du) in offsets.into_iter().zip(unpadded) {
                    let h = neighbour(g, o);
                    // The border of `safe` is zero, so no move leaves the grid, and a cell
                    // outside it (whose unpadded index means nothing) is never queued.
                    if BRANCHLESS {
                        let fresh = !visited.contains(h) & safe.contains(h);
                        visited.insert_if(h, fresh);
                        queue[tail] = (h, u.wrapping_add_signed(du as i32));
                        tail += usize::from(fresh);
                    } else if !visited.contains(h) && safe.contains(h) {
                        visited.insert(h);
                        queue[tail] = (h, u.wrapping_add_signed(du as i32));
                        tail += 1;
                    }
                }
            }
            deepest = deepest.max(stage);
        }
        deepest as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Connectivity, GridLayer};
    use crate::planes::Layout;

    /// Both loops of the reachability kernel, on floors of every density, give the same
    /// stages and region (whichever one the heuristic picks, the result is the same).
    #[test]
    fn branchy_and_branchless_kernels_agree() {
        let mut state = 0x1234_5678_9ABC_DEF1u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for round in 0..24 {
            let (w, h) = (5 + (next() % 90) as usize, 3 + (next() % 40) as usize);
            let layout = Layout::new(w, h, 2);
            let interior = Rc::new(Planes::interior(&layout));
            let connectivity = if round % 2 == 0 {
                Connectivity::Four
            } else {
                Connectivity::Eight
            };
            let ctx = Ctx::new(layout, interior, connectivity, Vec::new());
            let percent = next() % 100;
            let safe = Planes::from_layer(
                &layout,
                &GridLayer::from_fn(w, h, |_, _| next() % 100 >= percent),
            );
            let target =
                Planes::from_layer(&layout, &GridLayer::from_fn(w, h, |_, _| next() % 100 < 3));
            let run = |branchless: bool| {
                let mut stages = vec![-1; layout.cells()];
                let mut region = vec![false; layout.cells()];
                let mut visited = Planes::empty(&layout);
                let out = ReachOut {
                    region: &mut region,
                    stages: &mut stages,
                };
                let deepest = reach_dispatch(&ctx, &target, &safe, &mut visited, out, branchless);
                (deepest, stages, region, visited)
            };
            let (branchy, branchless) = (run(false), run(true));
            assert_eq!(branchy, branchless, "round {round}");
            // The arrays say the same as the padded planes, cell by cell.
            assert_eq!(branchy.3.to_bools(&layout), branchy.2, "round {round}");
            assert_eq!(
                branchy.2,
                branchy.1.iter().map(|&s| s >= 1).collect::<Vec<_>>()
            );
        }
    }
}
