//! `delkit.grid`: occupancy grids (ROS values, row 0 at the origin), map files, inflation,
//! region readings, and knowledge maps that keep each source apart.

use crate::arrays::{self, Checked};
use crate::error::{Error, Result};
use crate::guard::{detached, guarded};
use crate::steps::type_name;
use del_grid::inflate::inflate;
use del_grid::mapfile::{load_map, save_map, ImageFormat, MapMode, SaveOptions};
use del_grid::{
    render, GridGeometry, KnowledgeMap as RustKnowledgeMap, OccupancyGrid as RustGrid, Pose2,
    Region, RegionReading, SourceId, Thresholds,
};
use fixedbitset::FixedBitSet;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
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
        resolution: f64,
        origin: Option<&Bound<'_, PyAny>>,
    ) -> Result<Self> {
        let Checked { shape, values } = arrays::read::<i8>(data, "data", "int8", &[2])?;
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
        width: usize,
        height: usize,
        resolution: f64,
        origin: Option<&Bound<'_, PyAny>>,
    ) -> Result<Self> {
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
    fn inflate<'py>(&self, py: Python<'py>, metres: f64) -> Result<Bound<'py, PyAny>> {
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
    fn read_region(&self, mask: &Bound<'_, PyAny>) -> Result<Reading> {
        let region = region(*self.inner.geometry(), mask, "mask")?;
        let reading = guarded(|| Ok(region.read(&self.inner, &Thresholds::default())?))?;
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
    fn world_to_cell(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        self.inner
            .geometry()
            .world_to_cell(x, y)
            .map(|c| (c.x, c.y))
    }

    /// The centre (x, y) in metres of cell (x, y).
    fn cell_center(&self, cell: (usize, usize)) -> Result<(f64, f64)> {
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
        let bytes = png(&render::grey(&self.inner))?;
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
        if let Ok(index) = source.extract::<usize>() {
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

    /// The fused view coloured by the source each cell came from, as PNG.
    fn _repr_png_<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyBytes>> {
        let bytes = png(&render::provenance(&self.inner))?;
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
