//! The result of an evaluation: the region per world, the Kleene stage of each cell, the
//! iteration count, witness routes and an independent fixed-point check.

use crate::domain::Domain;
use crate::error::{ResultError, ResultErrorKind};
use crate::eval::Config;
use crate::grid::{Connectivity, GridLayer};
use crate::planes::{Layout, Planes};
use crate::reference;
use crate::syntax::MuFormula;
use del_core::WorldId;

/// Which fixed point stands at the root of the evaluated formula.
#[derive(Copy, Clone, PartialEq, Eq, Hash, Debug)]
#[non_exhaustive]
pub enum FixedPointKind {
    /// μZ. φ: stages say when a cell entered.
    Least,
    /// νZ. φ: stages say when a cell left.
    Greatest,
}

/// The extension of a formula at every (cell, world) pair, with the Kleene stages of the
/// root fixed point.
///
/// # Stage convention
///
/// For a root μZ. φ: Z₀ = ∅ and Z_{k+1} = φ(Z_k); a cell's stage is the least k with the cell
/// in Z_k (so it is at least 1), and cells outside the region have none. For a root νZ. φ:
/// Z₀ = every cell and Z_{k+1} = φ(Z_k); a cell's stage is the least k with the cell not in
/// Z_k, and cells of the region have none. In both cases the iteration count is the least k
/// with Z_k = Z_{k+1}, which equals the largest stage (0 when no cell has one). For
/// μZ. (dock ∨ (safe ∧ ◇Z)) dock cells have stage 1 and every other cell of the region
/// 1 + its distance to a dock through safe cells. Formulas whose root is not a fixed point
/// have no stages and 0 iterations.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct MuResult {
    pub(crate) layout: Layout,
    pub(crate) connectivity: Connectivity,
    pub(crate) region: Planes,
    /// Per global index; 0 means no stage. Empty when the root is not a fixed point.
    pub(crate) stages: Vec<u32>,
    pub(crate) iterations: usize,
    pub(crate) kind: Option<FixedPointKind>,
    pub(crate) designated: Vec<WorldId>,
}

impl MuResult {
    /// The grid width.
    #[must_use]
    pub fn width(&self) -> usize {
        self.layout.width
    }

    /// The grid height.
    #[must_use]
    pub fn height(&self) -> usize {
        self.layout.height
    }

    /// The number of worlds.
    #[must_use]
    pub fn num_worlds(&self) -> usize {
        self.layout.num_worlds
    }

    /// The fixed point at the root, if the root is one.
    #[must_use]
    pub fn kind(&self) -> Option<FixedPointKind> {
        self.kind
    }

    /// The iteration count of the root fixed point (see the stage convention).
    #[must_use]
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    fn in_range(&self, world: usize, x: usize, y: usize) -> bool {
        world < self.layout.num_worlds && x < self.layout.width && y < self.layout.height
    }

    /// Whether the formula holds at cell (x, y) of `world` (false out of range).
    #[must_use]
    pub fn contains(&self, world: usize, x: usize, y: usize) -> bool {
        self.in_range(world, x, y) && self.region.contains(self.layout.index(world, x, y))
    }

    /// The stage of cell (x, y) at `world` (see the stage convention), if it has one.
    #[must_use]
    pub fn stage(&self, world: usize, x: usize, y: usize) -> Option<u32> {
        if !self.in_range(world, x, y) || self.stages.is_empty() {
            return None;
        }
        let s = self.stages[self.layout.index(world, x, y) as usize];
        (s != 0).then_some(s)
    }

    /// The region at `world` as a layer (all false for a world out of range).
    #[must_use]
    pub fn region(&self, world: usize) -> GridLayer {
        GridLayer::from_fn(self.layout.width, self.layout.height, |x, y| {
            self.contains(world, x, y)
        })
    }

    /// The number of cells of the region at `world`.
    #[must_use]
    pub fn count(&self, world: usize) -> usize {
        if world >= self.layout.num_worlds {
            return 0;
        }
        self.layout
            .world_cells(world)
            .filter(|&g| self.region.contains(g))
            .count()
    }

    /// The designated worlds of the domain (every world without a model).
    #[must_use]
    pub fn designated(&self) -> &[WorldId] {
        &self.designated
    }

    /// The restriction to the designated worlds: the cells where the formula holds at every
    /// designated world (as a del-core model satisfies a formula when every designated world
    /// does).
    #[must_use]
    pub fn designated_region(&self) -> GridLayer {
        GridLayer::from_fn(self.layout.width, self.layout.height, |x, y| {
            self.designated
                .iter()
                .all(|w| self.contains(w.index(), x, y))
        })
    }

    /// A witness route from cell (x, y) of `world` by decreasing stage: each step is a grid
    /// move to a cell whose stage is one less, ending at a cell of stage 1. Returns the cells
    /// visited, the start first. For the reachability formula μZ. (target ∨ (safe ∧ ◇Z)) the
    /// route ends on the target and is a shortest path through safe cells.
    ///
    /// # Complexity
    ///
    /// O(s · m) for a cell of stage s and m moves per step.
    ///
    /// # Errors
    ///
    /// [`ResultErrorKind::OutOfRange`], [`ResultErrorKind::NotLeastFixedPoint`] if the root
    /// is not a μ, [`ResultErrorKind::NotInRegion`], and
    /// [`ResultErrorKind::NoDecreasingNeighbour`] when a stage is reached that no grid move
    /// decreases (the formula is not a reachability through ◇).
    pub fn route(
        &self,
        world: usize,
        x: usize,
        y: usize,
    ) -> Result<Vec<(usize, usize)>, ResultError> {
        crate::route::route(self, world, x, y)
    }

    /// Checks, with the reference evaluator and independently of how the result was computed,
    /// that it belongs to `formula` on `domain`: for a root fixed point σZ. φ, that the region
    /// R satisfies φ(R) = R, that the cells of stage 1 are φ(∅) (μ) or the complement of
    /// φ(all) (ν), and that stages agree with the region and the iteration count; for any
    /// other root, that the region is the reference's.
    ///
    /// # Errors
    ///
    /// [`ResultErrorKind::Mismatch`], [`ResultErrorKind::NotFixedPoint`] or
    /// [`ResultErrorKind::InconsistentStages`], naming the first offending cell.
    pub fn verify(
        &self,
        formula: &MuFormula,
        domain: &Domain<'_>,
        config: &Config,
    ) -> Result<(), ResultError> {
        let mismatch = |what: String| ResultError::new(ResultErrorKind::Mismatch, what);
        if self.layout != Layout::new(domain.width(), domain.height(), domain.num_worlds())
            || self.connectivity != config.get_connectivity()
        {
            return Err(mismatch("grid, worlds or connectivity".into()));
        }
        let region = self.to_bools();
        let (least, var, body) = match formula {
            MuFormula::Mu(z, body) => (true, z, body),
            MuFormula::Nu(z, body) => (false, z, body),
            _ => {
                let fresh = reference::evaluate(formula, domain, config)
                    .map_err(|e| mismatch(e.to_string()))?;
                return if fresh.region == self.region {
                    Ok(())
                } else {
                    Err(ResultError::new(
                        ResultErrorKind::NotFixedPoint,
                        "region differs from the reference",
                    ))
                };
            }
        };
        let image = |value: &[bool]| {
            reference::image(body, var, value, domain, config).map_err(|e| mismatch(e.to_string()))
        };
        let name = |i: usize| {
            let cells = self.layout.width * self.layout.height;
            let (w, c) = (i / cells, i % cells);
            format!(
                "cell ({}, {}) of world {w}",
                c % self.layout.width,
                c / self.layout.width
            )
        };
        if let Some(i) = first_difference(&image(&region)?, &region) {
            return Err(ResultError::new(ResultErrorKind::NotFixedPoint, name(i)));
        }
        let start = vec![!least; region.len()];
        let first = image(&start)?;
        let stages = self.stages_unpadded();
        let mut max_stage = 0;
        for (i, &s) in stages.iter().enumerate() {
            max_stage = max_stage.max(s);
            let stage_one_expected = if least { first[i] } else { !first[i] };
            let has_stage_expected = region[i] == least;
            if (s == 1) != stage_one_expected || (s != 0) != has_stage_expected {
                return Err(ResultError::new(
                    ResultErrorKind::InconsistentStages,
                    name(i),
                ));
            }
        }
        if max_stage as usize != self.iterations {
            return Err(ResultError::new(
                ResultErrorKind::InconsistentStages,
                format!("{} iterations, largest stage {max_stage}", self.iterations),
            ));
        }
        Ok(())
    }

    /// The region as booleans indexed `world · width · height + y · width + x`: every world's
    /// rows in order, as a (worlds, height, width) array holds them.
    ///
    /// # Complexity
    ///
    /// O(worlds · width · height).
    #[must_use]
    pub fn to_bools(&self) -> Vec<bool> {
        let l = &self.layout;
        let mut out = Vec::with_capacity(l.num_worlds * l.height * l.width);
        for w in 0..l.num_worlds {
            for y in 0..l.height {
                self.region
                    .append_bools(l.index(w, 0, y), l.width, &mut out);
            }
        }
        out
    }

    /// The stages indexed like [`to_bools`](Self::to_bools), 0 for a cell without a stage
    /// (all 0 when the root is not a fixed point).
    #[must_use]
    pub fn stages_unpadded(&self) -> Vec<u32> {
        self.stages_with(|s| s)
    }

    /// The stages through `map`, indexed like [`to_bools`](Self::to_bools) (`map(0)` for a
    /// cell without a stage, everywhere when the root is not a fixed point), made in one pass
    /// into a vector of their final type: for a caller whose array wants another encoding
    /// (the Python bindings' int32 with −1 for no stage) without a second pass or a copy.
    ///
    /// # Complexity
    ///
    /// O(worlds · width · height).
    pub fn stages_with<T>(&self, map: impl Fn(u32) -> T) -> Vec<T> {
        let l = &self.layout;
        let cells = l.num_worlds * l.height * l.width;
        if self.stages.is_empty() {
            return (0..cells).map(|_| map(0)).collect();
        }
        let mut out = Vec::with_capacity(cells);
        for w in 0..l.num_worlds {
            for y in 0..l.height {
                let start = l.index(w, 0, y) as usize;
                out.extend(self.stages[start..start + l.width].iter().map(|&s| map(s)));
            }
        }
        out
    }

    /// Builds a result from unpadded booleans and stages (the reference evaluator's form).
    pub(crate) fn from_unpadded(
        layout: Layout,
        connectivity: Connectivity,
        region: &[bool],
        stages: Option<&[u32]>,
        iterations: usize,
        kind: Option<FixedPointKind>,
        designated: Vec<WorldId>,
    ) -> Self {
        let mut planes = Planes::empty(&layout);
        let mut padded = if stages.is_some() {
            vec![0; layout.total_bits()]
        } else {
            Vec::new()
        };
        let cells = layout.width * layout.height;
        for (i, &inside) in region.iter().enumerate() {
            let (w, c) = (i / cells, i % cells);
            let g = layout.index(w, c % layout.width, c / layout.width);
            if inside {
                planes.insert(g);
            }
            if let Some(stages) = stages {
                padded[g as usize] = stages[i];
            }
        }
        Self {
            layout,
            connectivity,
            region: planes,
            stages: padded,
            iterations,
            kind,
            designated,
        }
    }
}

fn first_difference(a: &[bool], b: &[bool]) -> Option<usize> {
    a.iter().zip(b).position(|(x, y)| x != y)
}
