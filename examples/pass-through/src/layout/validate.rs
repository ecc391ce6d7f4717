//! Checking a layout file and deriving the layout from it: every value against its range, every
//! solid thing against every other, every name against what it names. A refusal names the field
//! and its place in the text.

use std::collections::HashSet;
use std::f64::consts::FRAC_PI_2;
use std::ops::Range;

use del_grid::{GridGeometry, Pose2};
use toml::Spanned;

use super::error::{LayoutError, LayoutErrorKind};
use super::file::{FloorFile, LayoutFile, Number, RobotFile, Text};
use super::plan::FloorPlan;
use super::rect::Rect;
use super::{Bay, BayId, Layout, LidarSpec, LoadSpec, Rack, RobotSpec, Role};

type Result<T> = std::result::Result<T, LayoutError>;

/// How far a derived grid size may be from a whole number of cells (in cells) and still count
/// as whole: decimal metres such as 30.0 + 2 * 0.5 over 0.1 are not exact in binary.
const WHOLE_CELLS_TOLERANCE: f64 = 1e-6;
/// The most beams a scan may have.
const MAX_BEAMS: i64 = 1 << 16;
/// The most rows of shelving a block may have.
const MAX_BLOCK_ROWS: i64 = 1000;
/// The most cells a layout's grid may have (2^26, e.g. 8192 x 8192): every robot holds maps of
/// this size, and the floor checks take fixed points over it.
const MAX_CELLS: usize = 1 << 26;

/// The text being checked, to turn spans into lines.
struct Checker<'t> {
    text: &'t str,
}

/// What a number must be.
#[derive(Clone, Copy)]
enum Rule {
    Finite,
    Positive,
    NonNegative,
}

impl Checker<'_> {
    fn fail(
        &self,
        kind: LayoutErrorKind,
        field: impl Into<String>,
        span: Range<usize>,
        message: impl Into<String>,
    ) -> LayoutError {
        LayoutError::new(kind, field, message).at(self.text, span)
    }

    fn number(&self, field: &str, value: &Number, rule: Rule) -> Result<f64> {
        let v = *value.get_ref();
        let (ok, wanted) = match rule {
            Rule::Finite => (v.is_finite(), "finite"),
            Rule::Positive => (v.is_finite() && v > 0.0, "finite and > 0"),
            Rule::NonNegative => (v.is_finite() && v >= 0.0, "finite and >= 0"),
        };
        if ok {
            Ok(v)
        } else {
            Err(self.fail(
                LayoutErrorKind::OutOfRange,
                field,
                value.span(),
                format!("{v} is out of range: must be {wanted}"),
            ))
        }
    }

    fn integer(&self, field: &str, value: &Spanned<i64>, range: Range<i64>) -> Result<usize> {
        let v = *value.get_ref();
        if range.contains(&v) {
            Ok(v as usize)
        } else {
            Err(self.fail(
                LayoutErrorKind::OutOfRange,
                field,
                value.span(),
                format!(
                    "{v} is out of range: must be {}..={}",
                    range.start,
                    range.end - 1
                ),
            ))
        }
    }

    fn name(&self, field: &str, value: &Text) -> Result<String> {
        let v = value.get_ref();
        if v.is_empty() || v.chars().any(|c| c.is_whitespace() || c.is_control()) {
            return Err(self.fail(
                LayoutErrorKind::OutOfRange,
                field,
                value.span(),
                format!("{v:?} is not a name (non-empty, no spaces)"),
            ));
        }
        Ok(v.clone())
    }

    /// Fails unless `rect` lies inside the hall.
    fn inside_hall(
        &self,
        hall: &Rect,
        rect: &Rect,
        what: &str,
        field: &str,
        span: Range<usize>,
    ) -> Result<()> {
        if hall.encloses(rect) {
            Ok(())
        } else {
            Err(self.fail(
                LayoutErrorKind::OutOfRange,
                field,
                span,
                format!("{what} {rect} is not inside the hall {hall}"),
            ))
        }
    }
}

/// Turns toml's own refusal (syntax, a missing or unknown field, a wrong type) into ours.
fn syntax(text: &str, error: &toml::de::Error) -> LayoutError {
    let message = error.message().trim().to_owned();
    // toml names the field in backquotes ("missing field `width`"); keep it as the field.
    let field = message
        .split('`')
        .nth(1)
        .filter(|_| message.contains('`'))
        .unwrap_or("")
        .to_owned();
    let error_out = LayoutError::new(LayoutErrorKind::Syntax, field, message);
    match error.span() {
        Some(span) => error_out.at(text, span),
        None => error_out,
    }
}

/// A rack with the field that placed it, to name in a refusal.
struct Placed {
    rack: Rack,
    field: String,
    span: Range<usize>,
}

pub(super) fn layout(text: &str) -> Result<Layout> {
    let file: LayoutFile = toml::from_str(text).map_err(|e| syntax(text, &e))?;
    let c = Checker { text };

    // The hall and the grid.
    let hall = file.hall.get_ref();
    let width = c.number("hall.width", &hall.width, Rule::Positive)?;
    let length = c.number("hall.length", &hall.length, Rule::Positive)?;
    let hall = Rect::new(-0.5 * width, -0.5 * length, 0.5 * width, 0.5 * length);
    let grid = file.grid.get_ref();
    let resolution = c.number("grid.resolution", &grid.resolution, Rule::Positive)?;
    let margin = c.number("grid.margin", &grid.margin, Rule::NonNegative)?;
    let inflation = c.number("grid.inflation", &grid.inflation, Rule::NonNegative)?;
    let geometry = grid_geometry(&c, &file, hall, resolution, margin)?;

    // The racking block and its bays.
    let block_file = file.block.get_ref();
    let south = c.number("block.south", &block_file.south, Rule::Finite)?;
    let block_rows = c.integer("block.rows", &block_file.rows, 1..MAX_BLOCK_ROWS + 1)?;
    let row_depth = c.number("block.row_depth", &block_file.row_depth, Rule::Positive)?;
    let block = Rect::new(
        hall.min_x,
        south,
        hall.max_x,
        south + block_rows as f64 * row_depth,
    );
    c.inside_hall(
        &hall,
        &block,
        "the racking block",
        "block.south",
        block_file.south.span(),
    )?;
    let survey = file.survey.get_ref();
    let standoff = c.number("survey.standoff", &survey.standoff, Rule::Positive)?;
    let park_along = c.number("survey.park_along", &survey.park_along, Rule::NonNegative)?;
    let bays = bays(&c, &file, hall, block, standoff)?;
    let load = load(&c, &file, &bays)?;

    // Every rack: the block's rows between the walls and the bays, then the floors' rows.
    let mut placed = block_racks(&bays, hall, block, block_rows, row_depth, &file);
    for (i, floor) in file.floor.iter().enumerate() {
        placed.extend(floor_racks(&c, i, floor, hall)?);
    }
    for (j, later) in placed.iter().enumerate() {
        if let Some(earlier) = placed[..j]
            .iter()
            .find(|p| p.rack.rect.overlaps(&later.rack.rect))
        {
            return Err(c.fail(
                LayoutErrorKind::Overlap,
                later.field.clone(),
                later.span.clone(),
                format!(
                    "rack `{}` {} overlaps rack `{}` {} (placed by {})",
                    later.rack.name,
                    later.rack.rect,
                    earlier.rack.name,
                    earlier.rack.rect,
                    earlier.field
                ),
            ));
        }
    }
    let racks: Vec<Rack> = placed.into_iter().map(|p| p.rack).collect();

    let dock = dock(&c, &file, hall, &racks, &bays)?;
    let lidar = lidar(&c, &file)?;
    let robots = robots(&c, &file, hall, inflation, &bays, park_along)?;
    let (worlds, default_world) = worlds(&c, &file, &bays)?;
    starts_clear(&c, &file, &robots, &racks, &bays, &load)?;

    let interiors: Vec<Rect> = bays.iter().map(|b| b.interior).collect();
    let plan =
        FloorPlan::new(geometry, hall, &racks, &interiors, dock, inflation).map_err(|e| {
            LayoutError::new(
                LayoutErrorKind::OutOfRange,
                "grid",
                format!("the floor plan cannot be drawn: {e}"),
            )
        })?;
    Ok(Layout {
        hall,
        margin,
        inflation,
        block,
        block_rows,
        bays,
        racks,
        load,
        standoff,
        park_along,
        dock,
        lidar,
        robots,
        worlds,
        default_world,
        geometry,
        plan,
    })
}

/// The grid over the hall and its wall band: it must be a whole number of cells each way.
fn grid_geometry(
    c: &Checker<'_>,
    file: &LayoutFile,
    hall: Rect,
    resolution: f64,
    margin: f64,
) -> Result<GridGeometry> {
    let grid = file.grid.get_ref();
    let cells = |side: f64, what: &str| -> Result<usize> {
        let n = (side + 2.0 * margin) / resolution;
        if (n - n.round()).abs() > WHOLE_CELLS_TOLERANCE || n.round() < 1.0 {
            return Err(c.fail(
                LayoutErrorKind::OutOfRange,
                "grid.resolution",
                grid.resolution.span(),
                format!(
                    "the hall's {what} and its margins, {} m, are not a whole number of {resolution} m cells ({n:.4})",
                    side + 2.0 * margin
                ),
            ));
        }
        Ok(n.round() as usize)
    };
    let columns = cells(hall.width(), "width")?;
    let rows = cells(hall.height(), "length")?;
    if columns.saturating_mul(rows) > MAX_CELLS {
        return Err(c.fail(
            LayoutErrorKind::OutOfRange,
            "grid.resolution",
            grid.resolution.span(),
            format!(
                "a grid of {columns} x {rows} cells is more than 2^26 cells: use coarser cells"
            ),
        ));
    }
    let origin = Pose2::new(hall.min_x - margin, hall.min_y - margin, 0.0);
    GridGeometry::new(origin, resolution, columns, rows).map_err(|e| {
        c.fail(
            LayoutErrorKind::OutOfRange,
            "grid",
            file.grid.span(),
            e.to_string(),
        )
    })
}

fn bays(
    c: &Checker<'_>,
    file: &LayoutFile,
    hall: Rect,
    block: Rect,
    standoff: f64,
) -> Result<Vec<Bay>> {
    if file.bay.is_empty() {
        return Err(LayoutError::new(
            LayoutErrorKind::Syntax,
            "bay",
            "the block has no bay ([[bay]] tables)",
        ));
    }
    let mut bays: Vec<Bay> = Vec::new();
    for (i, entry) in file.bay.iter().enumerate() {
        let f = entry.get_ref();
        let field = |name: &str| format!("bay[{i}].{name}");
        let name = c.name(&field("name"), &f.name)?;
        if bays.iter().any(|b| b.name == name) {
            return Err(c.fail(
                LayoutErrorKind::UnknownName,
                field("name"),
                f.name.span(),
                format!("bay `{name}` is named twice"),
            ));
        }
        let x = c.number(&field("x"), &f.x, Rule::Finite)?;
        let width = c.number(&field("width"), &f.width, Rule::Positive)?;
        let interior = Rect::new(x - 0.5 * width, block.min_y, x + 0.5 * width, block.max_y);
        c.inside_hall(
            &hall,
            &interior,
            &format!("bay `{name}`"),
            &field("x"),
            f.x.span(),
        )?;
        if let Some(other) = bays.iter().find(|b| b.interior.overlaps(&interior)) {
            return Err(c.fail(
                LayoutErrorKind::Overlap,
                field("x"),
                f.x.span(),
                format!(
                    "bay `{name}` {interior} overlaps bay `{}` {}",
                    other.name, other.interior
                ),
            ));
        }
        let standoff = Pose2::new(x, block.min_y - standoff, FRAC_PI_2);
        if !hall.contains(standoff.x, standoff.y) {
            return Err(c.fail(
                LayoutErrorKind::OutOfRange,
                "survey.standoff",
                file.survey.get_ref().standoff.span(),
                format!(
                    "the standoff of bay `{name}`, ({:.2}, {:.2}), is outside the hall",
                    standoff.x, standoff.y
                ),
            ));
        }
        bays.push(Bay {
            name,
            x,
            width,
            interior,
            standoff,
        });
    }
    Ok(bays)
}

fn load(c: &Checker<'_>, file: &LayoutFile, bays: &[Bay]) -> Result<LoadSpec> {
    let f = file.load.get_ref();
    let load = LoadSpec {
        width: c.number("load.width", &f.width, Rule::Positive)?,
        depth: c.number("load.depth", &f.depth, Rule::Positive)?,
        from_mouth: c.number("load.from_mouth", &f.from_mouth, Rule::NonNegative)?,
    };
    for bay in bays {
        let rect = load.in_bay(bay);
        if !bay.interior.encloses(&rect) {
            let (field, span) = if load.width > bay.width {
                ("load.width", f.width.span())
            } else if load.depth > bay.interior.height() {
                ("load.depth", f.depth.span())
            } else {
                ("load.from_mouth", f.from_mouth.span())
            };
            return Err(c.fail(
                LayoutErrorKind::OutOfRange,
                field,
                span,
                format!(
                    "the load {rect} does not fit inside bay `{}` {}",
                    bay.name, bay.interior
                ),
            ));
        }
    }
    Ok(load)
}

/// The block's shelving: each row, cut by the bays into stretches from wall to bay, bay to bay,
/// bay to wall.
fn block_racks(
    bays: &[Bay],
    hall: Rect,
    block: Rect,
    rows: usize,
    row_depth: f64,
    file: &LayoutFile,
) -> Vec<Placed> {
    let mut order: Vec<&Bay> = bays.iter().collect();
    order.sort_by(|a, b| a.x.total_cmp(&b.x));
    let mut edges = vec![(hall.min_x, "west wall")];
    for bay in &order {
        edges.push((bay.interior.min_x, bay.name.as_str()));
        edges.push((bay.interior.max_x, bay.name.as_str()));
    }
    edges.push((hall.max_x, "east wall"));
    let mut racks = Vec::new();
    for row in 0..rows {
        let y0 = block.min_y + row as f64 * row_depth;
        for pair in edges.chunks(2) {
            let [(x0, from), (x1, to)] = [pair[0], pair[1]];
            if x1 > x0 {
                racks.push(Placed {
                    rack: Rack {
                        name: format!("block row {}, {from}-{to}", row + 1),
                        rect: Rect::new(x0, y0, x1, y0 + row_depth),
                    },
                    field: "block".to_owned(),
                    span: file.block.span(),
                });
            }
        }
    }
    racks
}

/// A floor's rows: each from the lane's edge to `end_gap` short of the side wall, both sides.
fn floor_racks(
    c: &Checker<'_>,
    i: usize,
    entry: &Spanned<FloorFile>,
    hall: Rect,
) -> Result<Vec<Placed>> {
    let f = entry.get_ref();
    let field = |name: &str| format!("floor[{i}].{name}");
    let name = c.name(&field("name"), &f.name)?;
    let lane_x = c.number(&field("lane_x"), &f.lane_x, Rule::Finite)?;
    let lane_width = c.number(&field("lane_width"), &f.lane_width, Rule::Positive)?;
    let end_gap = c.number(&field("end_gap"), &f.end_gap, Rule::NonNegative)?;
    let depth = c.number(&field("row_depth"), &f.row_depth, Rule::Positive)?;
    let lane = (lane_x - 0.5 * lane_width, lane_x + 0.5 * lane_width);
    let sides = [
        ("west", hall.min_x + end_gap, lane.0),
        ("east", lane.1, hall.max_x - end_gap),
    ];
    for (side, x0, x1) in sides {
        if x1 <= x0 {
            return Err(c.fail(
                LayoutErrorKind::OutOfRange,
                field("end_gap"),
                f.end_gap.span(),
                format!(
                    "floor `{name}` leaves no room for its {side} rows: from {x0:.2} to {x1:.2} (lane {:.2}..{:.2}, end gap {end_gap})",
                    lane.0, lane.1
                ),
            ));
        }
    }
    let mut racks = Vec::new();
    for (k, row) in f.rows.iter().enumerate() {
        let row_field = format!("floor[{i}].rows[{k}]");
        let y = c.number(&row_field, row, Rule::Finite)?;
        for (side, x0, x1) in sides {
            let rect = Rect::new(x0, y - 0.5 * depth, x1, y + 0.5 * depth);
            let rack_name = format!("{name} row y = {y:.2} {side}");
            c.inside_hall(
                &hall,
                &rect,
                &format!("rack `{rack_name}`"),
                &row_field,
                row.span(),
            )?;
            racks.push(Placed {
                rack: Rack {
                    name: rack_name,
                    rect,
                },
                field: row_field.clone(),
                span: row.span(),
            });
        }
    }
    Ok(racks)
}

fn dock(
    c: &Checker<'_>,
    file: &LayoutFile,
    hall: Rect,
    racks: &[Rack],
    bays: &[Bay],
) -> Result<Rect> {
    let f = file.dock.get_ref();
    let [x0, y0] = *f.min.get_ref();
    let [x1, y1] = *f.max.get_ref();
    for (field, v, span) in [
        ("dock.min", x0, f.min.span()),
        ("dock.min", y0, f.min.span()),
        ("dock.max", x1, f.max.span()),
        ("dock.max", y1, f.max.span()),
    ] {
        if !v.is_finite() {
            return Err(c.fail(
                LayoutErrorKind::OutOfRange,
                field,
                span,
                format!("{v} is not finite"),
            ));
        }
    }
    if !(x1 > x0 && y1 > y0) {
        return Err(c.fail(
            LayoutErrorKind::OutOfRange,
            "dock.max",
            f.max.span(),
            format!("[{x1}, {y1}] must lie north-east of dock.min [{x0}, {y0}]"),
        ));
    }
    let dock = Rect::new(x0, y0, x1, y1);
    c.inside_hall(&hall, &dock, "the dock", "dock.min", f.min.span())?;
    let solid = racks
        .iter()
        .map(|r| (r.name.as_str(), r.rect))
        .chain(bays.iter().map(|b| (b.name.as_str(), b.interior)));
    for (what, rect) in solid {
        if rect.overlaps(&dock) {
            return Err(c.fail(
                LayoutErrorKind::Overlap,
                "dock.min",
                f.min.span(),
                format!("the dock {dock} overlaps `{what}` {rect}"),
            ));
        }
    }
    Ok(dock)
}

fn lidar(c: &Checker<'_>, file: &LayoutFile) -> Result<LidarSpec> {
    let f = file.lidar.get_ref();
    let beams = c.integer("lidar.beams", &f.beams, 1..MAX_BEAMS + 1)?;
    let range_min = c.number("lidar.range_min", &f.range_min, Rule::NonNegative)?;
    let range_max = c.number("lidar.range_max", &f.range_max, Rule::Positive)?;
    if range_max <= range_min {
        return Err(c.fail(
            LayoutErrorKind::OutOfRange,
            "lidar.range_max",
            f.range_max.span(),
            format!("{range_max} must exceed lidar.range_min = {range_min}"),
        ));
    }
    let rate_hz = c.number("lidar.rate_hz", &f.rate_hz, Rule::Positive)?;
    Ok(LidarSpec {
        beams,
        range_min,
        range_max,
        rate_hz,
    })
}

fn robots(
    c: &Checker<'_>,
    file: &LayoutFile,
    hall: Rect,
    inflation: f64,
    bays: &[Bay],
    park_along: f64,
) -> Result<Vec<RobotSpec>> {
    if file.robot.is_empty() {
        return Err(LayoutError::new(
            LayoutErrorKind::Syntax,
            "robot",
            "the layout has no robot ([[robot]] tables)",
        ));
    }
    let mut robots: Vec<RobotSpec> = Vec::new();
    for (i, entry) in file.robot.iter().enumerate() {
        let robot = robot(c, i, entry, hall, inflation, bays, park_along)?;
        if robots.iter().any(|r| r.name == robot.name) {
            return Err(c.fail(
                LayoutErrorKind::UnknownName,
                format!("robot[{i}].name"),
                entry.get_ref().name.span(),
                format!("robot `{}` is named twice", robot.name),
            ));
        }
        if robot.role == Role::Carrier && robots.iter().any(|r| r.role == Role::Carrier) {
            return Err(c.fail(
                LayoutErrorKind::OutOfRange,
                format!("robot[{i}].role"),
                entry.get_ref().role.span(),
                "a second carrier: the mission has exactly one",
            ));
        }
        robots.push(robot);
    }
    if !robots.iter().any(|r| r.role == Role::Carrier) {
        return Err(LayoutError::new(
            LayoutErrorKind::OutOfRange,
            "robot",
            "no robot has role = \"carrier\": the mission has exactly one",
        ));
    }
    Ok(robots)
}

fn robot(
    c: &Checker<'_>,
    i: usize,
    entry: &Spanned<RobotFile>,
    hall: Rect,
    inflation: f64,
    bays: &[Bay],
    park_along: f64,
) -> Result<RobotSpec> {
    let f = entry.get_ref();
    let field = |name: &str| format!("robot[{i}].{name}");
    let name = c.name(&field("name"), &f.name)?;
    let start_file = f.start.get_ref();
    for v in [start_file.x, start_file.y, start_file.yaw_deg] {
        if !v.is_finite() {
            return Err(c.fail(
                LayoutErrorKind::OutOfRange,
                field("start"),
                f.start.span(),
                format!("{v} is not finite"),
            ));
        }
    }
    let start = Pose2::new(start_file.x, start_file.y, start_file.yaw_deg.to_radians());
    let radius = c.number(&field("radius"), &f.radius, Rule::Positive)?;
    if radius > inflation {
        return Err(c.fail(
            LayoutErrorKind::OutOfRange,
            field("radius"),
            f.radius.span(),
            format!(
                "{radius} m is more than grid.inflation = {inflation} m: navigation on the inflated plan would drive robot `{name}` into racks"
            ),
        ));
    }
    let wheel_base = c.number(&field("wheel_base"), &f.wheel_base, Rule::Positive)?;
    let max_linear = c.number(&field("max_linear"), &f.max_linear, Rule::Positive)?;
    let max_angular = c.number(&field("max_angular"), &f.max_angular, Rule::Positive)?;
    let inner = Rect::new(
        hall.min_x + radius,
        hall.min_y + radius,
        hall.max_x - radius,
        hall.max_y - radius,
    );
    if !inner.contains(start.x, start.y) {
        return Err(c.fail(
            LayoutErrorKind::OutOfRange,
            field("start"),
            f.start.span(),
            format!(
                "robot `{name}` at ({}, {}) with radius {radius} m is not inside the hall {hall}",
                start.x, start.y
            ),
        ));
    }
    let role = match f.role.get_ref().as_str() {
        "carrier" => {
            for (key, value) in [("covers", &f.covers), ("park", &f.park)] {
                if let Some(v) = value {
                    return Err(c.fail(
                        LayoutErrorKind::OutOfRange,
                        field(key),
                        v.span(),
                        format!("the carrier `{name}` has no `{key}`: only scouts survey and park"),
                    ));
                }
            }
            Role::Carrier
        }
        "scout" => {
            let missing = |key: &str| {
                c.fail(
                    LayoutErrorKind::Syntax,
                    field(key),
                    entry.span(),
                    format!("missing field `{key}`: scout `{name}` needs it"),
                )
            };
            let covers_text = f.covers.as_ref().ok_or_else(|| missing("covers"))?;
            let covers = bays
                .iter()
                .position(|b| &b.name == covers_text.get_ref())
                .ok_or_else(|| {
                    c.fail(
                        LayoutErrorKind::UnknownName,
                        field("covers"),
                        covers_text.span(),
                        format!("no bay named `{}`", covers_text.get_ref()),
                    )
                })?;
            let park_text = f.park.as_ref().ok_or_else(|| missing("park"))?;
            let side = match park_text.get_ref().as_str() {
                "west" => -1.0,
                "east" => 1.0,
                other => {
                    return Err(c.fail(
                        LayoutErrorKind::UnknownName,
                        field("park"),
                        park_text.span(),
                        format!("`{other}` is not a side: \"west\" or \"east\" along the block"),
                    ))
                }
            };
            let standoff = bays[covers].standoff;
            Role::Scout {
                covers: BayId::new(covers as u32),
                park: Pose2::new(standoff.x + side * park_along, standoff.y, standoff.yaw),
            }
        }
        other => {
            return Err(c.fail(
                LayoutErrorKind::UnknownName,
                field("role"),
                f.role.span(),
                format!("`{other}` is not a role: \"scout\" or \"carrier\""),
            ))
        }
    };
    Ok(RobotSpec {
        name,
        role,
        start,
        radius,
        wheel_base,
        max_linear,
        max_angular,
    })
}

fn worlds(c: &Checker<'_>, file: &LayoutFile, bays: &[Bay]) -> Result<(Vec<BayId>, BayId)> {
    let f = file.worlds.get_ref();
    let find = |field: String, text: &Text| -> Result<BayId> {
        bays.iter()
            .position(|b| &b.name == text.get_ref())
            .map(|i| BayId::new(i as u32))
            .ok_or_else(|| {
                let names: Vec<&str> = bays.iter().map(|b| b.name.as_str()).collect();
                c.fail(
                    LayoutErrorKind::UnknownName,
                    field,
                    text.span(),
                    format!(
                        "unknown world `{}`: a world is named by its open bay ({})",
                        text.get_ref(),
                        names.join(", ")
                    ),
                )
            })
    };
    let mut worlds = Vec::new();
    let mut seen = HashSet::new();
    for (k, text) in f.open.iter().enumerate() {
        let world = find(format!("worlds.open[{k}]"), text)?;
        if !seen.insert(world) {
            return Err(c.fail(
                LayoutErrorKind::UnknownName,
                format!("worlds.open[{k}]"),
                text.span(),
                format!("world `{}` is listed twice", text.get_ref()),
            ));
        }
        worlds.push(world);
    }
    if worlds.is_empty() {
        return Err(c.fail(
            LayoutErrorKind::OutOfRange,
            "worlds.open",
            file.worlds.span(),
            "no world: list the bays that may be the open one",
        ));
    }
    let default = match &f.default {
        None => worlds[0],
        Some(text) => {
            let world = find("worlds.default".to_owned(), text)?;
            if !worlds.contains(&world) {
                return Err(c.fail(
                    LayoutErrorKind::UnknownName,
                    "worlds.default",
                    text.span(),
                    format!("`{}` is not one of worlds.open", text.get_ref()),
                ));
            }
            world
        }
    };
    Ok((worlds, default))
}

/// No robot starts inside a shelf, a load of any world, or another robot.
fn starts_clear(
    c: &Checker<'_>,
    file: &LayoutFile,
    robots: &[RobotSpec],
    racks: &[Rack],
    bays: &[Bay],
    load: &LoadSpec,
) -> Result<()> {
    let loads = bays
        .iter()
        .map(|bay| (format!("the load of bay `{}`", bay.name), load.in_bay(bay)));
    let solids: Vec<(String, Rect)> = racks
        .iter()
        .map(|r| (format!("rack `{}`", r.name), r.rect))
        .chain(loads)
        .collect();
    for (i, robot) in robots.iter().enumerate() {
        let (x, y) = (robot.start.x, robot.start.y);
        let span = file.robot[i].get_ref().start.span();
        if let Some((what, rect)) = solids
            .iter()
            .find(|(_, r)| r.meets_disc(x, y, robot.radius))
        {
            return Err(c.fail(
                LayoutErrorKind::Overlap,
                format!("robot[{i}].start"),
                span,
                format!(
                    "robot `{}` starts inside a shelf: its footprint (radius {} m at ({x}, {y})) meets {what} {rect}",
                    robot.name, robot.radius
                ),
            ));
        }
        if let Some(other) = robots[..i]
            .iter()
            .find(|o| (o.start.x - x).hypot(o.start.y - y) < o.radius + robot.radius)
        {
            return Err(c.fail(
                LayoutErrorKind::Overlap,
                format!("robot[{i}].start"),
                span,
                format!(
                    "robot `{}` starts on top of robot `{}`",
                    robot.name, other.name
                ),
            ));
        }
    }
    Ok(())
}
