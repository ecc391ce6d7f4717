//! `delkit.grid`: occupancy grids (ROS values, row 0 at the origin), map files, inflation,
//! region readings, and knowledge maps that keep each source apart.

use crate::arrays::{self, Checked};
use crate::error::{Error, Result};
use crate::guard::detached;
use crate::numbers;
use crate::steps::type_name;
use del_grid::inflate::inflate;
use del_grid::mapfile::{load_map, save_map, ImageFormat, MapMode, SaveOptions};
use del_grid::{
    render, GridGeometry, KnowledgeMap as RustKnowledgeMap, OccupancyGrid as RustGrid, Pose2,
    Region, RegionReading, SourceId, Thresholds, Verdict,
};
use fixedbitset::FixedBitSet;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use std::path::PathBuf;

/// `(x, y)` or `(x, y, yaw)`, metres and radians.
fn origin(value: &Bound<'_, PyAny>) -> Result<Pose2> {
    if let Ok((x, y, yaw)) = value.extract::<(f64, f64, f64)>() {
        return Ok(Pose2::new(x, y, yaw));
    }
    if let Ok((x, y)) = value.extract::<(f64, f64)>() {
        return Ok(Pose2::new(x, y, 0.0));
    }
    Err(Error::Type(format!(
        "origin: expected (x, y) or (x, y, yaw) in metres and radians, got {}",
        type_name(value)
    )))
}

/// A cell `(x, y)`: two non-negative integers.
fn cell(value: &Bound<'_, PyAny>) -> Result<(usize, usize)> {
    let expected = || {
        Error::Type(format!(
            "cell: expected (x, y), two ints >= 0, got {}",
            type_name(value)
        ))
    };
    let items: Vec<Bound<'_, PyAny>> = match value.cast::<pyo3::types::PyTuple>() {
        Ok(t) => t.iter().collect(),
        Err(_) => match value.cast::<PyList>() {
            Ok(l) => l.iter().collect(),
            Err(_) => return Err(expected()),
        },
    };
    match items.as_slice() {
        [x, y] => Ok((
            numbers::natural(x, "cell x")?,
            numbers::natural(y, "cell y")?,
        )),
        _ => Err(Error::Value(format!(
            "cell: expected (x, y), got {} values",
            items.len()
        ))),
    }
}

fn geometry_repr(g: &GridGeometry) -> String {
    let o = g.origin();
    format!(
        "width={}, height={}, resolution={}, origin=({}, {}, {})",
        g.width(),
        g.height(),
        g.resolution(),
        o.x,
        o.y,
        o.yaw
    )
}

/// A bool mask of shape (height, width) as a region of `geometry`.
fn region(geometry: GridGeometry, mask: &Bound<'_, PyAny>, what: &str) -> Result<Region> {
    let Checked { shape, values } = arrays::read::<bool>(mask, what, "bool", &[2])?;
    if shape != [geometry.height(), geometry.width()] {
        return Err(Error::Value(format!(
            "{what}: expected shape ({}, {}) (height, width) like the grid, got {}",
            geometry.height(),
            geometry.width(),
            arrays::python_shape(&shape)
        )));
    }
    let mut bits = FixedBitSet::with_capacity(values.len());
    for (i, _) in values.iter().enumerate().filter(|(_, &v)| v) {
        bits.insert(i);
    }
    Ok(Region::from_mask(geometry, bits)?)
}

fn mask_array<'py>(py: Python<'py>, region: &Region) -> Result<Bound<'py, PyAny>> {
    let g = region.geometry();
    let mut values = vec![false; g.cell_count()];
    for i in region.indices() {
        values[i] = true;
    }
    arrays::to_numpy_owned(py, values, &[g.height(), g.width()])
}

fn png(image: &render::RgbImage) -> Result<Vec<u8>> {
    Ok(image.encode_png()?)
}

/// An occupancy grid in ROS's convention: int8 values −1 (unknown) or 0..100, row 0 at the
/// origin (the bottom row of the map image), `resolution` metres per cell.
#[pyclass(module = "delkit.grid", frozen)]
#[derive(Debug, Clone)]
pub struct OccupancyGrid {
    pub(crate) inner: RustGrid,
}

#[pymethods]
impl OccupancyGrid {
    /// A grid from an int8 array of shape (height, width), row 0 at the origin; values must be
    /// −1 or 0..=100.
    #[staticmethod]
    #[pyo3(signature = (data, resolution, origin = None))]
    fn from_numpy(
        data: &Bound<'_, PyAny>,
        resolution: &Bound<'_, PyAny>,
        origin: Option<&Bound<'_, PyAny>>,
    ) -> Result<Self> {
        let Checked { shape, values } = arrays::read::<i8>(data, "data", "int8", &[2])?;
        let resolution = numbers::real(resolution, "resolution")?;
        let pose = origin.map(self::origin).transpose()?.unwrap_or_default();
        let geometry = GridGeometry::new(pose, resolution, shape[1], shape[0])?;
        Ok(Self {
            inner: RustGrid::from_data(geometry, values)?,
        })
    }

    /// An all-unknown grid.
    #[staticmethod]
    #[pyo3(signature = (width, height, resolution, origin = None))]
    fn unknown(
        width: &Bound<'_, PyAny>,
        height: &Bound<'_, PyAny>,
        resolution: &Bound<'_, PyAny>,
        origin: Option<&Bound<'_, PyAny>>,
    ) -> Result<Self> {
        let width = numbers::natural(width, "width")?;
        let height = numbers::natural(height, "height")?;
        let resolution = numbers::real(resolution, "resolution")?;
        let pose = origin.map(self::origin).transpose()?.unwrap_or_default();
        Ok(Self {
            inner: RustGrid::unknown(GridGeometry::new(pose, resolution, width, height)?),
        })
    }

    /// Reads a map from its YAML file and the image it names (map_server's formats: PGM or
    /// PNG, trinary, scale or raw). Unknown (grey 205) reads back as −1.
    #[staticmethod]
    fn load(py: Python<'_>, yaml: PathBuf) -> Result<Self> {
        let map = detached(py, move || Ok(load_map(&yaml)?))?;
        Ok(Self { inner: map.grid })
    }

    /// Writes the map as map_saver does: `yaml` and an image beside it (`.pgm` or `.png`),
    /// each written to a temporary file and renamed over its target. `mode` is `trinary`
    /// (0 occupied, 205 unknown, 254 free), `scale` or `raw`.
    #[pyo3(signature = (yaml, mode = "trinary", image_format = "pgm"))]
    fn save(&self, py: Python<'_>, yaml: PathBuf, mode: &str, image_format: &str) -> Result<()> {
        let mode = match mode {
            "trinary" => MapMode::Trinary,
            "scale" => MapMode::Scale,
            "raw" => MapMode::Raw,
            other => {
                return Err(Error::Value(format!(
                    "mode: expected trinary, scale or raw, got {other:?}"
                )))
            }
        };
        let format = match image_format {
            "pgm" => ImageFormat::Pgm,
            "png" => ImageFormat::Png,
            other => {
                return Err(Error::Value(format!(
                    "image_format: expected pgm or png, got {other:?}"
                )))
            }
        };
        let options = SaveOptions {
            mode,
            format,
            ..SaveOptions::default()
        };
        let grid = self.inner.clone();
        detached(py, move || Ok(save_map(&grid, &yaml, &options)?))
    }

    /// The values: a new int8 array of shape (height, width), row 0 at the origin.
    fn to_numpy<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyAny>> {
        let g = self.inner.geometry();
        arrays::to_numpy_owned(py, self.inner.data().to_vec(), &[g.height(), g.width()])
    }

    /// The cells within `metres` of an occupied cell (occupied cells included): a bool array
    /// of shape (height, width), what a planner must keep out of.
    fn inflate<'py>(
        &self,
        py: Python<'py>,
        metres: &Bound<'py, PyAny>,
    ) -> Result<Bound<'py, PyAny>> {
        let metres = numbers::real(metres, "metres")?;
        if !(metres.is_finite() && metres >= 0.0) {
            return Err(Error::Value(format!(
                "metres: expected a finite distance >= 0, got {metres}"
            )));
        }
        let grid = self.inner.clone();
        let inflated = detached(py, move || {
            Ok(inflate(&grid, &Thresholds::default(), metres)?)
        })?;
        mask_array(py, &inflated)
    }

    /// The reading of the cells of `mask` (bool, shape (height, width)): blocked if one is
    /// occupied, clear if all are observed free, undecided otherwise.
    fn read_region(&self, py: Python<'_>, mask: &Bound<'_, PyAny>) -> Result<Reading> {
        let region = region(*self.inner.geometry(), mask, "mask")?;
        let grid = &self.inner;
        let reading = detached(py, move || Ok(region.read(grid, &Thresholds::default())?))?;
        Ok(Reading { inner: reading })
    }

    /// The number of columns.
    #[getter]
    fn width(&self) -> usize {
        self.inner.geometry().width()
    }

    /// The number of rows.
    #[getter]
    fn height(&self) -> usize {
        self.inner.geometry().height()
    }

    /// (height, width), as numpy orders them.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.height(), self.width())
    }

    /// Metres per cell.
    #[getter]
    fn resolution(&self) -> f64 {
        self.inner.geometry().resolution()
    }

    /// The pose (x, y, yaw) of the outer corner of cell (0, 0).
    #[getter]
    fn origin(&self) -> (f64, f64, f64) {
        let o = self.inner.geometry().origin();
        (o.x, o.y, o.yaw)
    }

    /// The number of cells that are not unknown.
    #[getter]
    fn known(&self) -> usize {
        self.inner.known_count()
    }

    /// The cell (x, y) containing the point, or None outside the grid.
    fn world_to_cell(
        &self,
        x: &Bound<'_, PyAny>,
        y: &Bound<'_, PyAny>,
    ) -> Result<Option<(usize, usize)>> {
        let (x, y) = (numbers::real(x, "x")?, numbers::real(y, "y")?);
        Ok(self
            .inner
            .geometry()
            .world_to_cell(x, y)
            .map(|c| (c.x, c.y)))
    }

    /// The centre (x, y) in metres of cell (x, y).
    fn cell_center(&self, cell: &Bound<'_, PyAny>) -> Result<(f64, f64)> {
        let cell = self::cell(cell)?;
        let g = self.inner.geometry();
        if cell.0 >= g.width() || cell.1 >= g.height() {
            return Err(Error::Value(format!(
                "cell: {cell:?} is outside the {} x {} grid",
                g.width(),
                g.height()
            )));
        }
        Ok(g.cell_center(del_grid::Cell::new(cell.0, cell.1)))
    }

    /// The grey map as PNG, for notebooks.
    fn _repr_png_<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyBytes>> {
        let grid = &self.inner;
        let bytes = detached(py, move || png(&render::grey(grid)))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Equal geometry (within float32 rounding) and equal values.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<OccupancyGrid>() {
            Ok(other) => {
                let other = &other.get().inner;
                self.inner.geometry().is_same(other.geometry()) && self.inner.data() == other.data()
            }
            Err(_) => false,
        }
    }

    /// Pickling as `OccupancyGrid.from_numpy(values, resolution, origin)`.
    fn __reduce__<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyAny>> {
        let rebuild = py
            .import("delkit._lib")?
            .getattr("grid")?
            .getattr("OccupancyGrid")?
            .getattr("from_numpy")?;
        let args = (self.to_numpy(py)?, self.resolution(), self.origin());
        Ok((rebuild, args).into_pyobject(py)?.into_any())
    }

    /// Grids are immutable: a copy is the grid itself.
    fn __copy__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    /// Grids are immutable: a deep copy is the grid itself.
    fn __deepcopy__(slf: Py<Self>, _memo: &Bound<'_, PyAny>) -> Py<Self> {
        slf
    }

    fn __repr__(&self) -> String {
        format!(
            "OccupancyGrid({}, known={})",
            geometry_repr(self.inner.geometry()),
            self.inner.known_count()
        )
    }
}

/// The reading of a region: `verdict` (`blocked`, `clear` or `undecided`) and the counts it
/// rests on.
#[pyclass(module = "delkit.grid", frozen)]
#[derive(Debug)]
pub struct Reading {
    inner: RegionReading,
}

#[pymethods]
impl Reading {
    /// `blocked` (a cell is occupied), `clear` (every cell observed free) or `undecided`.
    #[getter]
    fn verdict(&self) -> String {
        self.inner.verdict.to_string()
    }

    /// The cells of the region.
    #[getter]
    fn cells(&self) -> usize {
        self.inner.cells
    }

    /// The cells observed (free or occupied).
    #[getter]
    fn observed(&self) -> usize {
        self.inner.observed
    }

    /// The cells occupied.
    #[getter]
    fn occupied(&self) -> usize {
        self.inner.occupied
    }

    fn __str__(&self) -> String {
        self.inner.to_string()
    }

    /// The same verdict on the same counts.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Reading>()
            .is_ok_and(|other| other.get().inner == self.inner)
    }

    /// A hash consistent with `==`.
    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        self.inner.hash(&mut hasher);
        hasher.finish()
    }

    /// Pickling as `Reading._from_pickle(verdict, cells, observed, occupied)`.
    fn __reduce__<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyAny>> {
        let rebuild = py
            .import("delkit._lib")?
            .getattr("grid")?
            .getattr("Reading")?
            .getattr("_from_pickle")?;
        let r = &self.inner;
        let args = (r.verdict.to_string(), r.cells, r.observed, r.occupied);
        Ok((rebuild, args).into_pyobject(py)?.into_any())
    }

    /// The inverse of `__reduce__`.
    #[staticmethod]
    fn _from_pickle(verdict: &str, cells: usize, observed: usize, occupied: usize) -> Result<Self> {
        let verdict = [Verdict::Blocked, Verdict::Clear, Verdict::Undecided]
            .into_iter()
            .find(|v| v.to_string() == verdict)
            .ok_or_else(|| {
                Error::Value(format!(
                    "verdict: expected blocked, clear or undecided, got {verdict:?}"
                ))
            })?;
        Ok(Reading {
            inner: RegionReading {
                verdict,
                cells,
                observed,
                occupied,
            },
        })
    }

    /// Readings are immutable: a copy is the reading itself.
    fn __copy__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    /// Readings are immutable: a deep copy is the reading itself.
    fn __deepcopy__(slf: Py<Self>, _memo: &Bound<'_, PyAny>) -> Py<Self> {
        slf
    }

    fn __repr__(&self) -> String {
        format!(
            "Reading(verdict={:?}, cells={}, observed={}, occupied={})",
            self.inner.verdict.to_string(),
            self.inner.cells,
            self.inner.observed,
            self.inner.occupied
        )
    }
}

/// A robot's knowledge map: one layer per source (its own map, each map it was sent), their
/// fused view, named regions, and the cells where sources contradict each other.
#[pyclass(module = "delkit.grid")]
#[derive(Debug)]
pub struct KnowledgeMap {
    inner: RustKnowledgeMap,
}

impl KnowledgeMap {
    /// A copy of a Rust knowledge map (a mission robot's), for Python to read and change.
    pub(crate) fn from_rust(inner: RustKnowledgeMap) -> Self {
        Self { inner }
    }

    fn source(&self, source: &Bound<'_, PyAny>) -> Result<SourceId> {
        if let Ok(name) = source.extract::<String>() {
            return self.inner.source_id(&name).ok_or_else(|| {
                let names: Vec<&str> = self.inner.sources().map(|(_, n)| n).collect();
                Error::UnknownName(format!(
                    "unknown source `{name}` (the sources are: {})",
                    names.join(", ")
                ))
            });
        }
        if source.is_instance_of::<pyo3::types::PyInt>() || source.hasattr("__index__")? {
            let index = numbers::natural(source, "source")?;
            return self
                .inner
                .sources()
                .map(|(id, _)| id)
                .find(|id| id.index() == index)
                .ok_or_else(|| {
                    Error::UnknownName(format!(
                        "unknown source {index} (the map has {} sources)",
                        self.inner.sources().count()
                    ))
                });
        }
        Err(Error::Type(format!(
            "source: expected a source name or index, got {}",
            type_name(source)
        )))
    }

    fn region_index(&self, region: &Bound<'_, PyAny>) -> Result<usize> {
        let regions = self.inner.regions();
        if let Ok(name) = region.extract::<String>() {
            return regions.iter().position(|(n, _)| *n == name).ok_or_else(|| {
                let names: Vec<&str> = regions.iter().map(|(n, _)| n.as_str()).collect();
                Error::UnknownName(format!(
                    "unknown region `{name}` (the regions are: {})",
                    names.join(", ")
                ))
            });
        }
        Err(Error::Type(format!(
            "region: expected a region name, got {}",
            type_name(region)
        )))
    }

    fn per_region<'py>(&self, py: Python<'py>, counts: &[usize]) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for ((name, _), n) in self.inner.regions().iter().zip(counts) {
            dict.set_item(name, n)?;
        }
        Ok(dict)
    }
}

/// A name that says something: not empty, not only spaces (it names a layer or a region in
/// every report and picture).
fn non_empty(name: &str, what: &str) -> Result<()> {
    if name.trim().is_empty() {
        return Err(Error::Value(format!(
            "name: expected a {what} name, got {name:?}"
        )));
    }
    Ok(())
}

fn py_error(e: PyErr) -> Error {
    Error::Value(e.to_string())
}

#[pymethods]
impl KnowledgeMap {
    /// An empty knowledge map on the geometry of `like` (an `OccupancyGrid`): every map merged
    /// into it must have the same geometry (within float32 rounding).
    #[new]
    fn new(like: &Bound<'_, OccupancyGrid>) -> Self {
        Self {
            inner: RustKnowledgeMap::new(*like.get().inner.geometry(), Thresholds::default()),
        }
    }

    /// Adds a source (a robot whose maps this map receives) and returns its index.
    fn add_source(&mut self, name: &str) -> Result<usize> {
        non_empty(name, "source")?;
        if self.inner.source_id(name).is_some() {
            return Err(Error::Value(format!("source `{name}` already exists")));
        }
        Ok(self.inner.add_source(name).index())
    }

    /// The sources' names, in the order they were added.
    #[getter]
    fn sources(&self) -> Vec<String> {
        self.inner.sources().map(|(_, n)| n.to_owned()).collect()
    }

    /// Adds a named region (bool mask, shape (height, width)) whose newly known cells and
    /// contradictions are counted apart; returns its index.
    fn add_region(&mut self, name: &str, mask: &Bound<'_, PyAny>) -> Result<usize> {
        non_empty(name, "region")?;
        if self.inner.regions().iter().any(|(n, _)| n == name) {
            return Err(Error::Value(format!("region `{name}` already exists")));
        }
        let region = region(*self.inner.geometry(), mask, "mask")?;
        Ok(self.inner.add_region(name, region)?)
    }

    /// The regions' names.
    #[getter]
    fn regions(&self) -> Vec<String> {
        self.inner
            .regions()
            .iter()
            .map(|(n, _)| n.clone())
            .collect()
    }

    /// Merges `grid` into the layer of `source` (a name or index), cell by cell (the more
    /// confident reading). Returns a dict: `source`, `newly_known` (cells unknown before in the
    /// fused view and known after), `newly_known_per_region` (by region name), `changed`,
    /// `contradictions` (all, after the merge) and `new_contradictions`.
    fn merge<'py>(
        &mut self,
        py: Python<'py>,
        source: &Bound<'py, PyAny>,
        grid: &Bound<'py, OccupancyGrid>,
    ) -> Result<Bound<'py, PyDict>> {
        let id = self.source(source)?;
        let incoming = grid.get().inner.clone();
        let inner = &mut self.inner;
        let report = detached(py, move || Ok(inner.merge(id, &incoming)?))?;
        let build = || -> PyResult<Bound<'py, PyDict>> {
            let d = PyDict::new(py);
            d.set_item(
                "source",
                self.inner.source_name(report.source).unwrap_or("?"),
            )?;
            d.set_item("newly_known", report.newly_known)?;
            d.set_item(
                "newly_known_per_region",
                self.per_region(py, &report.newly_known_per_region)?,
            )?;
            d.set_item("changed", report.changed)?;
            d.set_item("contradictions", report.contradictions.count())?;
            d.set_item("new_contradictions", report.new_contradictions)?;
            Ok(d)
        };
        build().map_err(py_error)
    }

    /// The fused view: every layer's cells, the more confident reading where they overlap.
    fn fused(&self) -> OccupancyGrid {
        OccupancyGrid {
            inner: self.inner.fused().clone(),
        }
    }

    /// One source's layer.
    fn layer(&self, source: &Bound<'_, PyAny>) -> Result<OccupancyGrid> {
        let id = self.source(source)?;
        Ok(OccupancyGrid {
            inner: self.inner.layer(id)?.clone(),
        })
    }

    /// The cells some source reads occupied and another free: a dict with `count`,
    /// `per_region` (by region name) and `mask` (bool, shape (height, width)).
    fn contradictions<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyDict>> {
        let c = self.inner.contradictions();
        let mask = mask_array(py, &c.cells)?;
        let build = || -> PyResult<Bound<'py, PyDict>> {
            let d = PyDict::new(py);
            d.set_item("count", c.count())?;
            d.set_item("per_region", self.per_region(py, &c.per_region)?)?;
            d.set_item("mask", mask)?;
            Ok(d)
        };
        build().map_err(py_error)
    }

    /// The reading of a region (by name) in the fused view, or in one source's layer.
    #[pyo3(signature = (region, source = None))]
    fn read(
        &self,
        region: &Bound<'_, PyAny>,
        source: Option<&Bound<'_, PyAny>>,
    ) -> Result<Reading> {
        let index = self.region_index(region)?;
        let reading = match source {
            None => self.inner.read(index)?,
            Some(source) => self.inner.read_layer(self.source(source)?, index)?,
        };
        Ok(Reading { inner: reading })
    }

    /// The same map: equal geometry, thresholds, sources (names and layers, in order) and
    /// regions (names and cells).
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        let Ok(other) = other.cast::<KnowledgeMap>() else {
            return false;
        };
        let Ok(other) = other.try_borrow() else {
            // The other map is being changed (by a merge on another thread): not comparable
            // now, and not the same object as this one, which is borrowed for reading.
            return false;
        };
        let (a, b) = (&self.inner, &other.inner);
        let thresholds = |k: &RustKnowledgeMap| (k.thresholds().occupied(), k.thresholds().free());
        let layers = |k: &RustKnowledgeMap| -> Vec<(String, Vec<i8>)> {
            k.sources()
                .map(|(id, name)| {
                    let data = k.layer(id).map(|l| l.data().to_vec()).unwrap_or_default();
                    (name.to_owned(), data)
                })
                .collect()
        };
        let regions = |k: &RustKnowledgeMap| -> Vec<(String, Vec<usize>)> {
            k.regions()
                .iter()
                .map(|(name, r)| (name.clone(), r.indices().collect()))
                .collect()
        };
        a.geometry().is_same(b.geometry())
            && thresholds(a) == thresholds(b)
            && layers(a) == layers(b)
            && regions(a) == regions(b)
    }

    /// Pickling as its geometry (an unknown grid of it), thresholds, sources with their
    /// layers, and regions with their masks; the fused view and the contradictions follow
    /// from the layers.
    fn __reduce__<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyAny>> {
        let rebuild = py
            .import("delkit._lib")?
            .getattr("grid")?
            .getattr("KnowledgeMap")?
            .getattr("_from_pickle")?;
        let k = &self.inner;
        let like = OccupancyGrid {
            inner: RustGrid::unknown(*k.geometry()),
        };
        let thresholds = (k.thresholds().occupied(), k.thresholds().free());
        let mut layers = Vec::new();
        for (id, name) in k.sources() {
            let grid = OccupancyGrid {
                inner: k.layer(id)?.clone(),
            };
            layers.push((name.to_owned(), grid));
        }
        let regions = PyList::empty(py);
        for (name, region) in k.regions() {
            regions.append((name, mask_array(py, region)?))?;
        }
        let args = (like, thresholds, layers, regions);
        Ok((rebuild, args).into_pyobject(py)?.into_any())
    }

    /// The inverse of `__reduce__`.
    #[staticmethod]
    fn _from_pickle(
        like: &Bound<'_, OccupancyGrid>,
        thresholds: (f64, f64),
        layers: Vec<(String, Bound<'_, OccupancyGrid>)>,
        regions: Vec<(String, Bound<'_, PyAny>)>,
    ) -> Result<Self> {
        let thresholds = Thresholds::new(thresholds.0, thresholds.1)?;
        let mut inner = RustKnowledgeMap::new(*like.get().inner.geometry(), thresholds);
        for (name, grid) in &layers {
            let id = inner.add_source(name.as_str());
            inner.merge(id, &grid.get().inner)?;
        }
        for (name, mask) in &regions {
            let region = region(*inner.geometry(), mask, "mask")?;
            inner.add_region(name.as_str(), region)?;
        }
        Ok(Self { inner })
    }

    /// A new map with the same sources, layers and regions, changed independently of this one.
    fn __copy__(&self) -> Self {
        Self {
            inner: self.inner.clone(),
        }
    }

    /// A new map with the same sources, layers and regions (it holds no Python objects, so a
    /// deep copy is a copy).
    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.__copy__()
    }

    /// The fused view coloured by the source each cell came from, as PNG.
    fn _repr_png_<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyBytes>> {
        let knowledge = &self.inner;
        let bytes = detached(py, move || png(&render::provenance(knowledge)))?;
        Ok(PyBytes::new(py, &bytes))
    }

    fn __repr__(&self) -> String {
        format!(
            "KnowledgeMap({}, sources={:?}, regions={:?})",
            geometry_repr(self.inner.geometry()),
            self.sources(),
            self.regions()
        )
    }
}
