//! Fusion with provenance: a knowledge map keeps one layer per source and a fused view of them.
//!
//! The report's knowledge map merges every map a robot is sent into one grid by one rule, the
//! more confident reading, and so cannot tell what the robot saw from what it was told. Here each
//! source (the robot's own map, each sender) keeps its own layer; the fused view is the same
//! rule applied across the layers, and a cell that one source reads occupied and another free is
//! a *contradiction*, counted overall and per region, instead of silently resolved.
//!
//! The rule: a value's confidence is its distance from 50 (an unknown cell, −1, has none), and
//! the fused value of a cell is the most confident value any layer holds; between two values
//! equally far from 50 the more occupied one wins, since no further observation removes an
//! obstacle. So free (0) and occupied (100) fuse to occupied, 40 and 10 to 10, and anything
//! known beats unknown. This is the maximum of a total order on −1..=100, hence commutative,
//! associative and idempotent, and it never loses a known cell.

use fixedbitset::FixedBitSet;

use crate::error::{Error, ErrorKind};
use crate::geometry::GridGeometry;
use crate::occupancy::{OccupancyGrid, Thresholds, UNKNOWN};
use crate::region::{Region, RegionReading};

/// A source of a knowledge map (the robot's own map, or a robot it hears from).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(transparent)]
pub struct SourceId(u32);

impl SourceId {
    /// The position of the source, in the order sources were added.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// How confident a value is, as a key whose maximum is the fused value: unknown (0) below
/// everything, then twice the distance from 50; of two values equally far from 50 the higher
/// (more occupied) one ranks above, since no further observation removes an obstacle. The key is
/// injective on −1..=100 and computed without branches, so the fusion loops vectorise.
fn confidence(value: i8) -> i16 {
    let v = i16::from(value);
    let known = i16::from(value >= 0);
    known * (2 * (v - 50).abs() + i16::from(value > 50) + 1)
}

/// The fusion of two cell values: the more confident one (the rule of the module documentation).
///
/// The key is injective, so this is the maximum of a total order: commutative, associative and
/// idempotent, and a known value never yields to unknown.
pub fn fuse_values(a: i8, b: i8) -> i8 {
    if confidence(b) > confidence(a) {
        b
    } else {
        a
    }
}

/// The cell-wise fusion of two grids.
///
/// # Errors
/// [`ErrorKind::GeometryMismatch`] naming both geometries.
pub fn fuse(a: &OccupancyGrid, b: &OccupancyGrid) -> Result<OccupancyGrid, Error> {
    a.geometry().check_same(b.geometry())?;
    let data = a
        .data()
        .iter()
        .zip(b.data())
        .map(|(&x, &y)| fuse_values(x, y))
        .collect();
    OccupancyGrid::from_data(*a.geometry(), data)
}

/// A bit set from one bool per cell, packed a block of bits at a time.
fn pack_bits(len: usize, bits: impl IntoIterator<Item = bool>) -> FixedBitSet {
    let block_bits = usize::BITS as usize;
    let mut bits = bits.into_iter();
    let blocks = (0..len.div_ceil(block_bits)).map(|_| {
        bits.by_ref()
            .take(block_bits)
            .enumerate()
            .fold(0, |block, (k, bit)| block | (usize::from(bit) << k))
    });
    FixedBitSet::with_capacity_and_blocks(len, blocks)
}

/// Cells some sources read occupied and others free.
#[derive(Clone, Debug, PartialEq)]
pub struct Contradictions {
    /// The contradictory cells.
    pub cells: Region,
    /// How many of them lie in each region of the knowledge map, in the order regions were added.
    pub per_region: Vec<usize>,
}

impl Contradictions {
    /// The number of contradictory cells.
    pub fn count(&self) -> usize {
        self.cells.len()
    }
}

/// What merging a map into a knowledge map changed.
#[derive(Clone, Debug, PartialEq)]
pub struct FusionReport {
    /// The source whose layer received the map.
    pub source: SourceId,
    /// Cells unknown in the fused view before and known (not −1) after.
    pub newly_known: usize,
    /// The same, per region of the knowledge map, in the order regions were added.
    pub newly_known_per_region: Vec<usize>,
    /// Cells whose fused value changed (newly known ones included).
    pub changed: usize,
    /// Every contradiction between sources after the merge.
    pub contradictions: Contradictions,
    /// Contradictions that were not there before the merge.
    pub new_contradictions: usize,
}

/// A robot's knowledge map: one layer per source, and their fused view.
///
/// # Example
/// ```
/// use del_grid::{GridGeometry, KnowledgeMap, OccupancyGrid, Pose2, Region, Thresholds};
/// let geometry = GridGeometry::new(Pose2::default(), 0.1, 3, 1)?;
/// let mut knowledge = KnowledgeMap::new(geometry, Thresholds::default());
/// let own = knowledge.add_source("carrier");
/// let west = knowledge.add_source("west");
/// knowledge.add_region("t2", Region::from_cell_box(geometry, 1..3, 0..1))?;
/// knowledge.merge(own, &OccupancyGrid::from_data(geometry, vec![0, 100, -1])?)?;
/// let report = knowledge.merge(west, &OccupancyGrid::from_data(geometry, vec![0, 0, 0])?)?;
/// assert_eq!(report.newly_known, 1);
/// assert_eq!(report.newly_known_per_region, vec![1]);
/// assert_eq!(report.contradictions.count(), 1); // cell 1: the carrier saw it occupied, west free
/// assert_eq!(report.contradictions.per_region, vec![1]);
/// assert_eq!(knowledge.fused().data(), &[0, 100, 0]);
/// # Ok::<(), del_grid::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct KnowledgeMap {
    geometry: GridGeometry,
    thresholds: Thresholds,
    names: Vec<String>,
    layers: Vec<Layer>,
    fused: OccupancyGrid,
    regions: Vec<(String, Region)>,
    /// The cells some layer reads free and another occupied, kept current by every update.
    contradictions: FixedBitSet,
}

/// One source's grid and where it reads free and occupied.
#[derive(Clone, Debug)]
struct Layer {
    grid: OccupancyGrid,
    free: FixedBitSet,
    occupied: FixedBitSet,
}

impl Layer {
    fn new(grid: OccupancyGrid, thresholds: &Thresholds) -> Layer {
        let (free, occupied) = (thresholds.free_value(), thresholds.occupied_value());
        let cells = grid.data().len();
        Layer {
            free: pack_bits(cells, grid.data().iter().map(|v| (0..=free).contains(v))),
            occupied: pack_bits(cells, grid.data().iter().map(|&v| v >= occupied)),
            grid,
        }
    }
}

impl KnowledgeMap {
    /// A knowledge map with no source and no region.
    pub fn new(geometry: GridGeometry, thresholds: Thresholds) -> KnowledgeMap {
        KnowledgeMap {
            geometry,
            thresholds,
            names: Vec::new(),
            layers: Vec::new(),
            fused: OccupancyGrid::unknown(geometry),
            regions: Vec::new(),
            contradictions: FixedBitSet::with_capacity(geometry.cell_count()),
        }
    }

    /// Add a source with an empty (unknown) layer. Adding a name twice returns its existing id.
    pub fn add_source(&mut self, name: impl Into<String>) -> SourceId {
        let name = name.into();
        if let Some(id) = self.source_id(&name) {
            return id;
        }
        // Each source holds a layer of at least one byte per cell and a name, so memory runs out
        // long before 2^32 sources.
        let id = SourceId(u32::try_from(self.names.len()).expect("fewer than 2^32 sources"));
        self.names.push(name);
        self.layers.push(Layer::new(
            OccupancyGrid::unknown(self.geometry),
            &self.thresholds,
        ));
        id
    }

    /// The id of a named source.
    pub fn source_id(&self, name: &str) -> Option<SourceId> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| SourceId(i as u32))
    }

    /// The name of a source.
    ///
    /// # Errors
    /// [`ErrorKind::UnknownSource`].
    pub fn source_name(&self, source: SourceId) -> Result<&str, Error> {
        self.check_source(source)?;
        Ok(&self.names[source.index()])
    }

    /// The sources, in the order they were added.
    pub fn sources(&self) -> impl Iterator<Item = (SourceId, &str)> + '_ {
        self.names
            .iter()
            .enumerate()
            .map(|(i, n)| (SourceId(i as u32), n.as_str()))
    }

    /// Add a named region in which fusions count newly known cells and contradictions; returns
    /// its position in the per-region vectors.
    ///
    /// # Errors
    /// [`ErrorKind::GeometryMismatch`] if the region lies on another grid.
    pub fn add_region(&mut self, name: impl Into<String>, region: Region) -> Result<usize, Error> {
        self.geometry.check_same(region.geometry())?;
        self.regions.push((name.into(), region));
        Ok(self.regions.len() - 1)
    }

    /// The regions, in the order they were added.
    pub fn regions(&self) -> &[(String, Region)] {
        &self.regions
    }

    /// How a region (by its position from [`KnowledgeMap::add_region`]) reads in the fused view.
    ///
    /// # Errors
    /// [`ErrorKind::OutOfRange`] naming `region` for a position past the last region.
    pub fn read(&self, region: usize) -> Result<RegionReading, Error> {
        self.region(region)?.read(&self.fused, &self.thresholds)
    }

    /// How a region reads in one source's layer alone: what that source saw, or was told.
    ///
    /// # Errors
    /// As [`KnowledgeMap::read`], or [`ErrorKind::UnknownSource`].
    pub fn read_layer(&self, source: SourceId, region: usize) -> Result<RegionReading, Error> {
        let layer = self.layer(source)?;
        self.region(region)?.read(layer, &self.thresholds)
    }

    fn region(&self, region: usize) -> Result<&Region, Error> {
        self.regions
            .get(region)
            .map(|(_, r)| r)
            .ok_or_else(|| Error::out_of_range("region", region, "a position from add_region"))
    }

    /// The geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The thresholds contradictions are read with.
    pub fn thresholds(&self) -> &Thresholds {
        &self.thresholds
    }

    /// The fused view: per cell, the most confident value of any layer.
    pub fn fused(&self) -> &OccupancyGrid {
        &self.fused
    }

    /// The layer of one source.
    ///
    /// # Errors
    /// [`ErrorKind::UnknownSource`].
    pub fn layer(&self, source: SourceId) -> Result<&OccupancyGrid, Error> {
        self.check_source(source)?;
        Ok(&self.layers[source.index()].grid)
    }

    fn check_source(&self, source: SourceId) -> Result<(), Error> {
        if source.index() < self.layers.len() {
            Ok(())
        } else {
            Err(Error::new(ErrorKind::UnknownSource {
                id: source.0,
                sources: self.layers.len(),
            }))
        }
    }

    /// Merge a map into a source's layer (cell by cell, the more confident reading), as when a
    /// robot is sent another's map: every cell the sender holds is carried, and nothing the layer
    /// held is lost.
    ///
    /// # Errors
    /// [`ErrorKind::UnknownSource`], or [`ErrorKind::GeometryMismatch`] naming both geometries
    /// (resample the map first with [`crate::resample::resample`]). On error nothing changes.
    ///
    /// # Complexity
    /// O(cells), plus O(cells / 64 × (sources + regions)) word operations for the contradictions
    /// and the per-region counts.
    pub fn merge(&mut self, source: SourceId, grid: &OccupancyGrid) -> Result<FusionReport, Error> {
        self.check_source(source)?;
        self.geometry.check_same(grid.geometry())?;
        let layer: Vec<i8> = self.layers[source.index()]
            .grid
            .data()
            .iter()
            .zip(grid.data())
            .map(|(&old, &incoming)| fuse_values(old, incoming))
            .collect();
        // Merging only raises a layer in the order of confidence, so the fused view (the maximum
        // over the layers) is the maximum of the old view and the new layer. Two separate passes
        // vectorise; one pass pushing into both vectors measured slower.
        let fused: Vec<i8> = self
            .fused
            .data()
            .iter()
            .zip(&layer)
            .map(|(&f, &l)| fuse_values(f, l))
            .collect();
        Ok(self.install(source, layer, fused))
    }

    /// Replace a source's layer, as when the robot's own SLAM map is revised: cells the new map
    /// no longer holds are dropped from this layer (the fused view keeps them only if another
    /// layer holds them).
    ///
    /// # Errors
    /// As [`KnowledgeMap::merge`].
    ///
    /// # Complexity
    /// O(cells × sources).
    pub fn replace(
        &mut self,
        source: SourceId,
        grid: &OccupancyGrid,
    ) -> Result<FusionReport, Error> {
        self.check_source(source)?;
        self.geometry.check_same(grid.geometry())?;
        let layer = grid.data().to_vec();
        let mut fused = vec![UNKNOWN; self.geometry.cell_count()];
        for (k, other) in self.layers.iter().enumerate() {
            let values = if k == source.index() {
                &layer[..]
            } else {
                other.grid.data()
            };
            for (f, &v) in fused.iter_mut().zip(values) {
                *f = fuse_values(*f, v);
            }
        }
        Ok(self.install(source, layer, fused))
    }

    /// Install a source's new layer and the new fused view, and report what changed.
    fn install(&mut self, source: SourceId, layer: Vec<i8>, fused: Vec<i8>) -> FusionReport {
        let before = self.fused.data();
        let newly_known = pack_bits(
            fused.len(),
            before
                .iter()
                .zip(&fused)
                .map(|(&old, &new)| old == UNKNOWN && new != UNKNOWN),
        );
        let changed = before.iter().zip(&fused).filter(|(a, b)| a != b).count();
        // Fused values are values of valid grids, so they need no second validation.
        let layer = OccupancyGrid::from_valid_data(self.geometry, layer);
        self.layers[source.index()] = Layer::new(layer, &self.thresholds);
        self.fused = OccupancyGrid::from_valid_data(self.geometry, fused);
        let contradictions = self.contradiction_mask(0..self.layers.len());
        let mut new_contradictions = contradictions.clone();
        new_contradictions.difference_with(&self.contradictions);
        self.contradictions = contradictions.clone();
        FusionReport {
            source,
            newly_known: newly_known.count_ones(..),
            newly_known_per_region: self.per_region(&newly_known),
            changed,
            contradictions: self.report(contradictions),
            new_contradictions: new_contradictions.count_ones(..),
        }
    }

    fn per_region(&self, mask: &FixedBitSet) -> Vec<usize> {
        self.regions
            .iter()
            .map(|(_, region)| region.mask().intersection_count(mask))
            .collect()
    }

    /// The cells that some of the given layers read free and others occupied. A single value is
    /// never both, so this is the cells some layer reads free and some layer reads occupied.
    fn contradiction_mask(&self, layers: impl IntoIterator<Item = usize> + Clone) -> FixedBitSet {
        let cells = self.geometry.cell_count();
        let mut any_free = FixedBitSet::with_capacity(cells);
        let mut any_occupied = FixedBitSet::with_capacity(cells);
        for k in layers {
            any_free.union_with(&self.layers[k].free);
            any_occupied.union_with(&self.layers[k].occupied);
        }
        any_free.intersect_with(&any_occupied);
        any_free
    }

    fn report(&self, mask: FixedBitSet) -> Contradictions {
        let per_region = self.per_region(&mask);
        Contradictions {
            cells: Region::from_mask(self.geometry, mask).expect("one bit per cell"),
            per_region,
        }
    }

    /// Every cell that some source reads occupied and another free.
    pub fn contradictions(&self) -> Contradictions {
        self.report(self.contradictions.clone())
    }

    /// The cells on which two sources disagree (one occupied, the other free): for the robot's own
    /// source and a sender, what it saw against what it was told.
    ///
    /// # Errors
    /// [`ErrorKind::UnknownSource`].
    pub fn contradictions_between(
        &self,
        a: SourceId,
        b: SourceId,
    ) -> Result<Contradictions, Error> {
        self.check_source(a)?;
        self.check_source(b)?;
        Ok(self.report(self.contradiction_mask([a.index(), b.index()])))
    }

    /// Per cell, the source whose reading the fused view shows (the first in source order, on a
    /// tie), or `None` where every layer is unknown.
    pub fn provenance(&self) -> Vec<Option<SourceId>> {
        self.fused
            .data()
            .iter()
            .enumerate()
            .map(|(i, &fused)| {
                if fused == UNKNOWN {
                    return None;
                }
                self.layers
                    .iter()
                    .position(|l| l.grid.data()[i] == fused)
                    .map(|s| SourceId(s as u32))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose2;

    #[test]
    fn confidence_is_injective_and_orders_as_documented() {
        let keys: std::collections::BTreeSet<i16> = (-1..=100).map(confidence).collect();
        assert_eq!(keys.len(), 102);
        assert_eq!(confidence(-1), 0);
        assert!(confidence(100) > confidence(0) && confidence(0) > confidence(99));
        assert!(confidence(60) > confidence(40) && confidence(40) > confidence(50));
    }

    #[test]
    fn the_more_confident_reading_wins_and_occupied_breaks_ties() {
        assert_eq!(fuse_values(-1, 40), 40);
        assert_eq!(fuse_values(40, 10), 10);
        assert_eq!(fuse_values(0, 100), 100);
        assert_eq!(fuse_values(100, 0), 100);
        assert_eq!(fuse_values(30, 70), 70);
    }

    #[test]
    fn replace_drops_what_the_source_no_longer_holds() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 2, 1).unwrap();
        let mut k = KnowledgeMap::new(g, Thresholds::default());
        let own = k.add_source("own");
        k.merge(own, &OccupancyGrid::from_data(g, vec![0, 100]).unwrap())
            .unwrap();
        let report = k
            .replace(own, &OccupancyGrid::from_data(g, vec![0, -1]).unwrap())
            .unwrap();
        assert_eq!(report.changed, 1);
        assert_eq!(k.fused().data(), &[0, -1]);
        assert_eq!(k.provenance(), vec![Some(own), None]);
    }

    #[test]
    fn errors_leave_the_map_unchanged() {
        let g = GridGeometry::new(Pose2::default(), 1.0, 2, 1).unwrap();
        let other = GridGeometry::new(Pose2::default(), 0.5, 2, 1).unwrap();
        let mut k = KnowledgeMap::new(g, Thresholds::default());
        let own = k.add_source("own");
        let e = k.merge(own, &OccupancyGrid::free(other)).unwrap_err();
        assert!(e.to_string().contains("resolution"), "{e}");
        let e = k.merge(SourceId(7), &OccupancyGrid::free(g)).unwrap_err();
        assert!(e.to_string().contains("source #7"), "{e}");
        assert_eq!(k.fused().data(), &[-1, -1]);
        assert_eq!(k.add_source("own"), own);
    }
}
