//! The reachability kernel: μZ. (T ∨ (S ∧ ◇Z)) solved by a breadth-first search over padded
//! arrays whose layers are exactly the Kleene stages.

use crate::eval::{neighbour, Ctx};
use crate::planes::Planes;
use std::rc::Rc;

/// μZ. (T ∨ (S ∧ ◇Z)) by frontier propagation over padded arrays: stage 1 is T, stage k + 1
/// the cells of S not yet reached next to a cell of stage k. Worlds do not interact through ◇,
/// so each world is solved on its own (its arrays stay in cache), with one flat queue in which
/// the cells of each stage follow those of the stage before. `stages` starts zeroed; only
/// the cells reached are ever written, so the pages of unreachable parts of the floor are
/// never touched. Returns the iteration count, the largest stage over all worlds.
pub(crate) fn reach(
    ctx: &Ctx,
    target: &Planes,
    safe: &Option<Rc<Planes>>,
    region: &mut Planes,
    stages: &mut [u32],
) -> usize {
    let safe: &Planes = safe.as_deref().unwrap_or(&ctx.interior);
    // Whether a move is admitted is predictable on floors of walls and open space and a coin
    // toss on floors of scattered obstacles, where mispredicted branches cost more than the
    // few extra instructions of the branchless loop. Scattered obstacles leave few words of
    // `safe` uniform.
    let branchless = safe.mixed_word_fraction() > 0.5;
    reach_dispatch(ctx, target, safe, region, stages, branchless) as usize
}

/// Runs the kernel loop for the connectivity's number of moves, with or without branches.
fn reach_dispatch(
    ctx: &Ctx,
    target: &Planes,
    safe: &Planes,
    region: &mut Planes,
    stages: &mut [u32],
    branchless: bool,
) -> u32 {
    // A fixed number of moves lets the compiler unroll the innermost loop.
    fn moves<const N: usize>(offsets: &[isize]) -> [isize; N] {
        std::array::from_fn(|i| offsets[i])
    }
    let o = &ctx.offsets;
    match (o.len(), branchless) {
        (4, false) => reach_with::<4, false>(moves(o), ctx, target, safe, region, stages),
        (4, true) => reach_with::<4, true>(moves(o), ctx, target, safe, region, stages),
        (_, false) => reach_with::<8, false>(moves(o), ctx, target, safe, region, stages),
        (_, true) => reach_with::<8, true>(moves(o), ctx, target, safe, region, stages),
    }
}

fn reach_with<const MOVES: usize, const BRANCHLESS: bool>(
    offsets: [isize; MOVES],
    ctx: &Ctx,
    target: &Planes,
    safe: &Planes,
    region: &mut Planes,
    stages: &mut [u32],
) -> u32 {
    let plane = ctx.layout.plane_bits as u32;
    let targets: Vec<u32> = target.ones().collect();
    // A world has fewer cells than `plane` bits, so the queue never overflows; the one extra
    // slot takes the speculative write of the last move.
    let mut queue = vec![0u32; ctx.layout.plane_bits + 1];
    let mut deepest = 0;
    for world in 0..ctx.layout.num_worlds as u32 {
        let mut tail = 0;
        for &g in targets.iter().filter(|&&g| g / plane == world) {
            stages[g as usize] = 1;
            region.insert(g);
            queue[tail] = g;
            tail += 1;
        }
        let mut head = 0;
        while head < tail {
            let g = queue[head];
            head += 1;
            let next = stages[g as usize] + 1;
            for o in offsets {
                let h = neighbour(g, o);
                // The border of `safe` is zero, so no move leaves the grid.
                if BRANCHLESS {
                    let fresh = (stages[h as usize] == 0) & safe.contains(h);
                    stages[h as usize] |= next & 0u32.wrapping_sub(u32::from(fresh));
                    region.insert_if(h, fresh);
                    queue[tail] = h;
                    tail += usize::from(fresh);
                } else if stages[h as usize] == 0 && safe.contains(h) {
                    stages[h as usize] = next;
                    region.insert(h);
                    queue[tail] = h;
                    tail += 1;
                }
            }
        }
        if tail > 0 {
            deepest = deepest.max(stages[queue[tail - 1] as usize]);
        }
    }
    deepest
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
                let mut stages = vec![0u32; layout.total_bits()];
                let mut region = Planes::empty(&layout);
                let deepest =
                    reach_dispatch(&ctx, &target, &safe, &mut region, &mut stages, branchless);
                (deepest, stages, region)
            };
            let (branchy, branchless) = (run(false), run(true));
            assert_eq!(branchy, branchless, "round {round}");
            assert_eq!(
                branchy.2.count(),
                branchy.1.iter().filter(|&&s| s != 0).count()
            );
        }
    }
}
