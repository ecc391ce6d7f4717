//! The result of an evaluation: the region per world, the Kleene stage of each cell, the
//! iteration count, witness routes and an independent fixed-point check.

use crate::domain::Domain;
use crate::error::{ResultError, ResultErrorKind};
use crate::eval::Config;
use crate::grid::{Connectivity, GridLayer};
use crate::planes::{encode_stage, Layout};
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
/// The result holds two arrays in the order of a (worlds, height, width) array (index
/// `world · width · height + y · width + x`): the region as booleans and the stages as
/// `i32`, −1 for a cell without a stage. The evaluators make them in that form, so a caller
/// that wants them as they are (the Python bindings hand them to numpy) takes them with
/// [`into_arrays`](Self::into_arrays), without a pass or a copy. `Region` and `Stages` are
/// the arrays' storage: owned vectors by default, anything that reads as the slices
/// otherwise ([`with_arrays`](MuResult::with_arrays)), so that the queries still work on
/// arrays that have been handed on.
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
pub struct MuResult<Region = Vec<bool>, Stages = Vec<i32>> {
    pub(crate) layout: Layout,
    pub(crate) connectivity: Connectivity,
    /// One boolean per cell, unpadded.
    pub(crate) region: Region,
    /// One stage per cell, unpadded; −1 means no stage (everywhere when the root is not a
    /// fixed point).
    pub(crate) stages: Stages,
    pub(crate) iterations: usize,
    pub(crate) kind: Option<FixedPointKind>,
    pub(crate) designated: Vec<WorldId>,
}

impl<Region, Stages> MuResult<Region, Stages> {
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

    /// The designated worlds of the domain (every world without a model).
    #[must_use]
    pub fn designated(&self) -> &[WorldId] {
        &self.designated
    }

    /// The length of each array: worlds · height · width.
    #[must_use]
    pub fn cells(&self) -> usize {
        self.layout.cells()
    }

    /// The two arrays, moved out (the region, then the stages), and the rest of the result;
    /// [`with_arrays`](MuResult::with_arrays) puts arrays back for queries.
    ///
    /// # Example
    ///
    /// ```
    /// use del_mu::{parse, Config, Domain, Evaluator, GridLayer};
    /// let mut d = Domain::new(3, 1).unwrap();
    /// d.add_layer("dock", GridLayer::from_fn(3, 1, |x, _| x == 0)).unwrap();
    /// d.add_layer("safe", GridLayer::from_fn(3, 1, |x, _| x != 1)).unwrap();
    /// let r = Evaluator::new(Config::new())
    ///     .evaluate(&parse("mu Z. dock | safe & <>Z").unwrap(), &d)
    ///     .unwrap();
    /// let (rest, region, stages) = r.into_arrays();
    /// assert_eq!((region, stages.clone()), (vec![true, false, false], vec![1, -1, -1]));
    /// let r = rest.with_arrays(&[true, false, false][..], stages).unwrap();
    /// assert_eq!(r.stage(0, 0, 0), Some(1));
    /// ```
    pub fn into_arrays(self) -> (MuResult<(), ()>, Region, Stages) {
        let MuResult {
            layout,
            connectivity,
            region,
            stages,
            iterations,
            kind,
            designated,
        } = self;
        let rest = MuResult {
            layout,
            connectivity,
            region: (),
            stages: (),
            iterations,
            kind,
            designated,
        };
        (rest, region, stages)
    }
}

impl MuResult<(), ()> {
    /// The result with `region` and `stages` as its arrays, for queries over arrays taken
    /// out by [`into_arrays`](MuResult::into_arrays) (or borrowed back from wherever they
    /// went).
    ///
    /// # Errors
    ///
    /// [`ResultErrorKind::Mismatch`] when an array's length is not
    /// [`cells`](MuResult::cells).
    pub fn with_arrays<Region: AsRef<[bool]>, Stages: AsRef<[i32]>>(
        self,
        region: Region,
        stages: Stages,
    ) -> Result<MuResult<Region, Stages>, ResultError> {
        let cells = self.cells();
        let (r, s) = (region.as_ref().len(), stages.as_ref().len());
        if r != cells || s != cells {
            return Err(ResultError::new(
                ResultErrorKind::Mismatch,
                format!("arrays of {r} and {s} cells for a result of {cells}"),
            ));
        }
        let MuResult {
            layout,
            connectivity,
            iterations,
            kind,
            designated,
            ..
        } = self;
        Ok(MuResult {
            layout,
            connectivity,
            region,
            stages,
            iterations,
            kind,
            designated,
        })
    }
}

impl<Region: AsRef<[bool]>, Stages: AsRef<[i32]>> MuResult<Region, Stages> {
    fn in_range(&self, world: usize, x: usize, y: usize) -> bool {
        world < self.layout.num_worlds && x < self.layout.width && y < self.layout.height
    }

    /// The arrays' index of an in-range cell.
    fn cell(&self, world: usize, x: usize, y: usize) -> usize {
        (world * self.layout.height + y) * self.layout.width + x
    }

    /// Whether the formula holds at cell (x, y) of `world` (false out of range).
    #[must_use]
    pub fn contains(&self, world: usize, x: usize, y: usize) -> bool {
        self.in_range(world, x, y) && self.region.as_ref()[self.cell(world, x, y)]
    }

    /// The stage of cell (x, y) at `world` (see the stage convention), if it has one.
    #[must_use]
    pub fn stage(&self, world: usize, x: usize, y: usize) -> Option<u32> {
        if !self.in_range(world, x, y) {
            return None;
        }
        u32::try_from(self.stages.as_ref()[self.cell(world, x, y)])
            .ok()
            .filter(|&s| s != 0)
    }

    /// The region as booleans indexed `world · width · height + y · width + x`: every world's
    /// rows in order, as a (worlds, height, width) array holds them.
    #[must_use]
    pub fn region_cells(&self) -> &[bool] {
        self.region.as_ref()
    }

    /// The stages indexed like [`region_cells`](Self::region_cells), −1 for a cell without
    /// a stage (everywhere when the root is not a fixed point).
    #[must_use]
    pub fn stage_cells(&self) -> &[i32] {
        self.stages.as_ref()
    }

    /// The region of `world` as a slice of height · width booleans, row by row (empty for a
    /// world out of range).
    fn world_cells(&self, world: usize) -> &[bool] {
        let plane = self.layout.width * self.layout.height;
        self.region
            .as_ref()
            .get(world * plane..(world + 1) * plane)
            .unwrap_or(&[])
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
        self.world_cells(world).iter().filter(|&&c| c).count()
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
    /// other root, that the region is the reference's and that no cell has a stage.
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
        let region = self.region_cells();
        let stages = self.stage_cells();
        let (least, var, body) = match formula {
            MuFormula::Mu(z, body) => (true, z, body),
            MuFormula::Nu(z, body) => (false, z, body),
            _ => {
                let fresh = reference::evaluate(formula, domain, config)
                    .map_err(|e| mismatch(e.to_string()))?;
                if fresh.region_cells() != region {
                    return Err(ResultError::new(
                        ResultErrorKind::NotFixedPoint,
                        "region differs from the reference",
                    ));
                }
                return match stages.iter().position(|&s| s != -1) {
                    Some(i) => Err(ResultError::new(
                        ResultErrorKind::InconsistentStages,
                        format!("a stage at index {i} of a formula that is no fixed point"),
                    )),
                    None => Ok(()),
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
        if let Some(i) = first_difference(&image(region)?, region) {
            return Err(ResultError::new(ResultErrorKind::NotFixedPoint, name(i)));
        }
        let start = vec![!least; region.len()];
        let first = image(&start)?;
        let mut max_stage = 0;
        for (i, &s) in stages.iter().enumerate() {
            max_stage = max_stage.max(s);
            let stage_one_expected = if least { first[i] } else { !first[i] };
            let has_stage_expected = region[i] == least;
            if s == 0 || s < -1 || (s == 1) != stage_one_expected || (s != -1) != has_stage_expected
            {
                return Err(ResultError::new(
                    ResultErrorKind::InconsistentStages,
                    name(i),
                ));
            }
        }
        if max_stage.max(0) as usize != self.iterations {
            return Err(ResultError::new(
                ResultErrorKind::InconsistentStages,
                format!("{} iterations, largest stage {max_stage}", self.iterations),
            ));
        }
        Ok(())
    }
}

impl MuResult {
    /// Builds a result from unpadded booleans and stages with 0 for none (the reference
    /// evaluator's form).
    pub(crate) fn from_unpadded(
        layout: Layout,
        connectivity: Connectivity,
        region: Vec<bool>,
        stages: Option<&[u32]>,
        iterations: usize,
        kind: Option<FixedPointKind>,
        designated: Vec<WorldId>,
    ) -> Self {
        let stages = match stages {
            Some(stages) => stages.iter().map(|&s| encode_stage(s)).collect(),
            None => vec![-1; region.len()],
        };
        Self {
            layout,
            connectivity,
            region,
            stages,
            iterations,
            kind,
            designated,
        }
    }
}

fn first_difference(a: &[bool], b: &[bool]) -> Option<usize> {
    a.iter().zip(b).position(|(x, y)| x != y)
}
