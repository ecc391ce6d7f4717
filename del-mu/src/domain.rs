//! The domain a formula is evaluated over: a grid size, the worlds of an optional del-core
//! model, and the named atoms (grid layers, per-world layers and epistemic atoms).

use crate::error::{MuError, MuErrorKind};
use crate::grid::GridLayer;
use crate::syntax::is_atom_name;
use del_core::{AgentId, Formula, KripkeModel, WorldId};
use rustc_hash::FxHashMap;

/// The value of a named atom.
#[derive(Clone, Debug)]
pub(crate) enum AtomValue {
    /// One layer, the same in every world.
    Uniform(GridLayer),
    /// One layer per world.
    PerWorld(Vec<GridLayer>),
    /// One bit per world, the same at every cell.
    WorldBits(Vec<bool>),
}

/// A grid of `width × height` cells, the worlds of a model (one world without a model), and
/// the atoms a formula may name.
///
/// Every insertion is checked: a layer of the wrong size, a per-world atom with another
/// number of layers than there are worlds, an epistemic atom without a model, or a duplicate
/// name is a typed error, and nothing is stored.
///
/// # Example
///
/// ```
/// use del_mu::{Domain, GridLayer};
/// let mut d = Domain::new(4, 3).unwrap();
/// d.add_layer("dock", GridLayer::from_fn(4, 3, |x, y| (x, y) == (0, 0))).unwrap();
/// assert_eq!(d.num_worlds(), 1);
/// assert!(d.add_layer("free", GridLayer::new(5, 3)).is_err());
/// ```
#[derive(Clone, Debug)]
pub struct Domain<'m> {
    width: usize,
    height: usize,
    model: Option<&'m KripkeModel>,
    num_worlds: Option<usize>,
    atoms: FxHashMap<String, AtomValue>,
}

/// The largest number of cells (with the one-cell border) times worlds the evaluators index
/// with 32-bit numbers.
const MAX_INDEX: usize = u32::MAX as usize / 2;

impl<'m> Domain<'m> {
    /// A domain of `width × height` cells with no model: one world unless a per-world atom
    /// says otherwise.
    ///
    /// # Errors
    ///
    /// [`MuErrorKind::GridSize`] if the grid has no cell or is too large.
    pub fn new(width: usize, height: usize) -> Result<Self, MuError> {
        if width == 0 || height == 0 || width.saturating_mul(height) > MAX_INDEX / 4 {
            return Err(MuError::new(
                MuErrorKind::GridSize,
                format!("{width} x {height}"),
            ));
        }
        let d = Self {
            width,
            height,
            model: None,
            num_worlds: None,
            atoms: FxHashMap::default(),
        };
        d.check_index_range(1)?;
        Ok(d)
    }

    /// A domain over the worlds of `model`.
    ///
    /// # Errors
    ///
    /// As [`new`](Self::new).
    pub fn with_model(
        width: usize,
        height: usize,
        model: &'m KripkeModel,
    ) -> Result<Self, MuError> {
        let mut d = Self::new(width, height)?;
        d.model = Some(model);
        d.num_worlds = Some(model.num_worlds());
        d.check_index_range(model.num_worlds())?;
        Ok(d)
    }

    fn check_index_range(&self, worlds: usize) -> Result<(), MuError> {
        let padded = (self.width + 2)
            .div_ceil(64)
            .saturating_mul(64)
            .saturating_mul(self.height + 2);
        if padded.saturating_mul(worlds) > MAX_INDEX {
            return Err(MuError::new(
                MuErrorKind::GridSize,
                format!("{} x {} x {worlds} worlds", self.width, self.height),
            ));
        }
        Ok(())
    }

    /// The number of columns.
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// The number of rows.
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }

    /// The number of worlds: the model's, else the per-world atoms', else one.
    #[must_use]
    pub fn num_worlds(&self) -> usize {
        self.num_worlds.unwrap_or(1)
    }

    /// The model, if there is one.
    #[must_use]
    pub fn model(&self) -> Option<&'m KripkeModel> {
        self.model
    }

    /// The designated worlds: the model's, or every world without a model.
    #[must_use]
    pub fn designated(&self) -> Vec<WorldId> {
        match self.model {
            Some(m) => m.designated().iter().collect(),
            None => (0..self.num_worlds()).map(WorldId::new).collect(),
        }
    }

    fn insert(&mut self, name: &str, value: AtomValue) -> Result<&mut Self, MuError> {
        if !is_atom_name(name) {
            return Err(MuError::new(
                MuErrorKind::InvalidName,
                format!("atom `{name}`"),
            ));
        }
        if self.atoms.contains_key(name) {
            return Err(MuError::new(MuErrorKind::DuplicateAtom, name));
        }
        self.atoms.insert(name.to_owned(), value);
        Ok(self)
    }

    fn check_size(&self, name: &str, layer: &GridLayer) -> Result<(), MuError> {
        if (layer.width(), layer.height()) != (self.width, self.height) {
            return Err(MuError::new(
                MuErrorKind::WrongLayerSize,
                format!(
                    "atom `{name}` is {} x {}, the grid {} x {}",
                    layer.width(),
                    layer.height(),
                    self.width,
                    self.height
                ),
            ));
        }
        Ok(())
    }

    /// Adds an atom that reads `layer` in every world.
    ///
    /// # Errors
    ///
    /// [`MuErrorKind::WrongLayerSize`], [`MuErrorKind::InvalidName`] or
    /// [`MuErrorKind::DuplicateAtom`].
    pub fn add_layer(&mut self, name: &str, layer: GridLayer) -> Result<&mut Self, MuError> {
        self.check_size(name, &layer)?;
        self.insert(name, AtomValue::Uniform(layer))
    }

    /// Adds an atom with one layer per world (`layers[w]` at world `w`).
    ///
    /// # Errors
    ///
    /// [`MuErrorKind::WorldCountMismatch`] if the number of layers is not the domain's number
    /// of worlds (the model's, or that of an earlier per-world atom), and the errors of
    /// [`add_layer`](Self::add_layer).
    pub fn add_per_world(
        &mut self,
        name: &str,
        layers: Vec<GridLayer>,
    ) -> Result<&mut Self, MuError> {
        for layer in &layers {
            self.check_size(name, layer)?;
        }
        let expected = self.num_worlds.unwrap_or(layers.len());
        if layers.len() != expected || layers.is_empty() {
            return Err(MuError::new(
                MuErrorKind::WorldCountMismatch,
                format!(
                    "atom `{name}` has {} layers for {expected} worlds",
                    layers.len()
                ),
            ));
        }
        self.check_index_range(layers.len())?;
        self.num_worlds = Some(expected);
        self.insert(name, AtomValue::PerWorld(layers))
    }

    /// Adds an epistemic atom: true at every cell of the worlds where the del-core `formula`
    /// holds in the model (for instance K_carrier open(t2)).
    ///
    /// # Errors
    ///
    /// [`MuErrorKind::NoModel`] without a model, [`MuErrorKind::EpistemicAtom`] if the model
    /// checker rejects the formula, and the naming errors of [`add_layer`](Self::add_layer).
    pub fn add_epistemic(&mut self, name: &str, formula: &Formula) -> Result<&mut Self, MuError> {
        let model = self.model.ok_or_else(|| {
            MuError::new(MuErrorKind::NoModel, format!("epistemic atom `{name}`"))
        })?;
        let extension = model
            .extension(formula)
            .map_err(|e| MuError::new(MuErrorKind::EpistemicAtom, format!("atom `{name}`: {e}")))?;
        let bits = model.worlds().map(|w| extension.contains(w)).collect();
        self.insert(name, AtomValue::WorldBits(bits))
    }

    /// Adds an atom true at every cell of the listed worlds and nowhere else.
    ///
    /// # Errors
    ///
    /// [`MuErrorKind::WorldCountMismatch`] if `bits` has not one entry per world, and the
    /// naming errors of [`add_layer`](Self::add_layer).
    pub fn add_world_bits(&mut self, name: &str, bits: Vec<bool>) -> Result<&mut Self, MuError> {
        let expected = self.num_worlds.unwrap_or(bits.len());
        if bits.len() != expected || bits.is_empty() {
            return Err(MuError::new(
                MuErrorKind::WorldCountMismatch,
                format!(
                    "atom `{name}` has {} bits for {expected} worlds",
                    bits.len()
                ),
            ));
        }
        self.check_index_range(bits.len())?;
        self.num_worlds = Some(expected);
        self.insert(name, AtomValue::WorldBits(bits))
    }

    pub(crate) fn atom(&self, name: &str) -> Result<&AtomValue, MuError> {
        self.atoms
            .get(name)
            .ok_or_else(|| MuError::new(MuErrorKind::UnknownAtom, name))
    }

    /// The value of atom `name` at cell `(x, y)` of world `w` (for the reference evaluator).
    pub(crate) fn atom_at(value: &AtomValue, world: usize, x: usize, y: usize) -> bool {
        match value {
            AtomValue::Uniform(layer) => layer.get(x, y),
            AtomValue::PerWorld(layers) => layers[world].get(x, y),
            AtomValue::WorldBits(bits) => bits[world],
        }
    }

    /// The successor lists, per world, of the relation of `K[agent]` (one name) or `D[group]`
    /// (the intersection of the members' relations).
    pub(crate) fn relation(&self, agents: &[String]) -> Result<Vec<Vec<u32>>, MuError> {
        let model = self.model.ok_or_else(|| {
            MuError::new(
                MuErrorKind::NoModel,
                format!("modality of {}", agents.join(",")),
            )
        })?;
        if agents.is_empty() {
            return Err(MuError::new(MuErrorKind::EmptyGroup, "D[]"));
        }
        let ids: Vec<AgentId> = agents
            .iter()
            .map(|a| {
                model
                    .vocab()
                    .agent(a)
                    .ok_or_else(|| MuError::new(MuErrorKind::UnknownAgent, a.clone()))
            })
            .collect::<Result<_, _>>()?;
        Ok(model
            .worlds()
            .map(|w| {
                model
                    .joint_successors(&ids, w)
                    .into_iter()
                    .map(|v| v.as_u32())
                    .collect()
            })
            .collect())
    }
}
