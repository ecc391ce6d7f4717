//! The reachability kernel: μZ. (T ∨ (S ∧ ◇Z)) solved by a breadth-first search whose
//! layers are exactly the Kleene stages, each world's stages copied into the result's arrays
//! while they are still in cache.

use crate::eval::{neighbour, Ctx};
use crate::planes::{encode_stage, Planes};
use std::rc::Rc;

/// A result's arrays, in its order (`world · width · height + y · width + x`) and encoding
/// (−1: no stage), with the iteration count.
pub(crate) struct Reached {
    pub region: Vec<bool>,
    pub stages: Vec<i32>,
    pub iterations: usize,
}

/// μZ. (T ∨ (S ∧ ◇Z)) by frontier propagation: stage 1 is T, stage k + 1 the cells of S not
/// yet reached next to a cell of stage k. Worlds do not interact through ◇, so each world is
/// solved on its own, layer by layer, over a padded scratch array of one world's stages (0:
/// not reached), so that a move needs no bounds check and a visit test is one load. After
/// each world its stages are appended to the result's arrays, row by row, while the scratch
/// is still in cache, and the scratch is zeroed by the same reads for the next world: the
/// arrays are written once, in order, and besides them the kernel holds one world's scratch
/// and two layers.
///
/// (Writing the unpadded arrays from inside the search instead, with the queue carrying both
/// indices, was measured 1.5 times slower on the 310 × 510 × 3 benchmark: the loop runs out
/// of registers and the writes scatter over two more arrays. A whole-world queue instead of
/// two layers made the allocator hand the memory back to the system after each call, so
/// that every call page-faulted its arrays in afresh.)
pub(crate) fn reach(ctx: &Ctx, target: &Planes, safe: &Option<Rc<Planes>>) -> Reached {
    let safe: &Planes = safe.as_deref().unwrap_or(&ctx.interior);
    // Whether a move is admitted is predictable on floors of walls and open space and a coin
    // toss on floors of scattered obstacles, where mispredicted branches cost more than the
    // few extra instructions of the branchless loop. Scattered obstacles leave few words of
    // `safe` uniform.
    let branchless = safe.mixed_word_fraction() > 0.5;
    reach_dispatch(ctx, target, safe, branchless)
}

/// Runs the kernel loop for the connectivity's number of moves, with or without branches.
fn reach_dispatch(ctx: &Ctx, target: &Planes, safe: &Planes, branchless: bool) -> Reached {
    // A fixed number of moves lets the compiler unroll the innermost loop.
    fn moves<const N: usize>(offsets: &[isize]) -> [isize; N] {
        std::array::from_fn(|i| offsets[i])
    }
    let o = &ctx.offsets;
    let layout = &ctx.layout;
    let plane = layout.plane_bits;
    let targets: Vec<u32> = target.ones().collect();
    let mut out = Reached {
        region: Vec::with_capacity(layout.cells()),
        stages: Vec::with_capacity(layout.cells()),
        iterations: 0,
    };
    let mut scratch = vec![0u32; plane];
    let mut layers = Layers::default();
    for world in 0..layout.num_worlds {
        let base = (world * plane) as u32;
        layers.current.clear();
        layers.current.extend(
            targets
                .iter()
                .filter(|&&g| g / plane as u32 == world as u32)
                .map(|&g| g - base),
        );
        // The planes of `safe` are read at the world's offset: the scratch is one world.
        let safe = |h: u32| safe.contains(base + h);
        let (scratch, layers) = (&mut scratch[..], &mut layers);
        let deepest = match (o.len(), branchless) {
            (4, false) => search::<4, false>(moves(o), safe, scratch, layers),
            (4, true) => search::<4, true>(moves(o), safe, scratch, layers),
            (_, false) => search::<8, false>(moves(o), safe, scratch, layers),
            (_, true) => search::<8, true>(moves(o), safe, scratch, layers),
        };
        out.iterations = out.iterations.max(deepest as usize);
        for y in 0..layout.height {
            let start = layout.index(0, 0, y) as usize;
            let row = &mut scratch[start..start + layout.width];
            out.region.extend(row.iter().map(|&s| s != 0));
            out.stages
                .extend(row.iter_mut().map(|s| encode_stage(std::mem::take(s))));
        }
    }
    out
}

/// The buffers of the current stage's cells and the next one's (their lengths are only
/// capacities: the moves write past the cells kept, see [`search`]).
#[derive(Default)]
struct Layers {
    current: Vec<u32>,
    next: Vec<u32>,
}

/// The search of one world over `stages` (its padded stages, all 0 on entry) from the cells
/// of `layers.current`, with `MOVES` moves of padded offsets `offsets`; `safe` says whether a
/// padded index of the world is admitted (never on the border). Returns the largest stage.
fn search<const MOVES: usize, const BRANCHLESS: bool>(
    offsets: [isize; MOVES],
    safe: impl Fn(u32) -> bool,
    stages: &mut [u32],
    layers: &mut Layers,
) -> u32 {
    let Layers { current, next } = layers;
    let mut len = current.len();
    for &g in &current[..] {
        stages[g as usize] = 1;
    }
    let mut stage = 0;
    while len > 0 {
        stage += 1;
        let next_stage = stage + 1;
        let mut tail = 0;
        for &g in &current[..len] {
            // Room for every move of this cell, so that a move is written before it is known
            // to be kept (the branchless loop keeps it by advancing `tail`). The buffers only
            // grow, to the largest layer.
            if next.len() < tail + MOVES {
                next.resize(2 * (tail + MOVES), 0);
            }
            for o in offsets {
                let h = neighbour(g, o);
                // The border of `safe` is zero, so no move leaves the grid.
                if BRANCHLESS {
                    let fresh = (stages[h as usize] == 0) & safe(h);
                    stages[h as usize] |= next_stage & 0u32.wrapping_sub(u32::from(fresh));
                    next[tail] = h;
                    tail += usize::from(fresh);
                } else if stages[h as usize] == 0 && safe(h) {
                    stages[h as usize] = next_stage;
                    next[tail] = h;
                    tail += 1;
                }
            }
        }
        // The next layer becomes the current one, and the old one's buffer takes the next.
        std::mem::swap(current, next);
        len = tail;
    }
    stage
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
                let r = reach_dispatch(&ctx, &target, &safe, branchless);
                (r.iterations, r.stages, r.region)
            };
            let (branchy, branchless) = (run(false), run(true));
            assert_eq!(branchy, branchless, "round {round}");
            assert_eq!(branchy.1.len(), layout.cells());
            assert_eq!(
                branchy.2,
                branchy.1.iter().map(|&s| s >= 1).collect::<Vec<_>>()
            );
        }
    }
}
