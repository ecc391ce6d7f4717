//! The layout: one TOML file from which the floor plan, the regions, the true worlds, the
//! robots' poses and the grid geometry are all derived (Section 9 of the report: "the world, the
//! floor plan, the regions, the robots' poses and the camera shots are written from one layout
//! file"). Nothing else places a shelf.
//!
//! [`Layout::scene`] gives all of it as one JSON-ready description for a second world
//! implementation (the MuJoCo scene), so that nothing else places a shelf.
//!
//! [`Layout::report`] is the report's floor, embedded from `layout/warehouse.toml`;
//! [`Layout::load`] reads another. Every value is checked on the way in, and a refusal names the
//! field and its line ([`LayoutError`]).
//!
//! # Example
//!
//! ```
//! use pass_through::layout::Layout;
//! let layout = Layout::report();
//! assert_eq!((layout.geometry().width(), layout.geometry().height()), (310, 510));
//! let t2 = layout.bay_named("t2").unwrap();
//! assert_eq!(layout.bay(t2).x, 0.0);
//! assert_eq!(layout.plan().corridor(t2).len(), 720);
//! ```

mod error;
mod file;
mod plan;
mod rect;
mod scene;
mod validate;

use std::fmt;
use std::path::Path;

use del_grid::{GridGeometry, OccupancyGrid, Pose2};

use crate::world::RobotId;

pub use error::{LayoutError, LayoutErrorKind};
pub use plan::{cells_of, FloorPlan, Obstacle, ObstacleKind, TrueWorld};
pub use rect::Rect;
pub use scene::{
    Scene, SceneBox, SceneGrid, SceneHeights, SceneLidar, SceneOdometry, SceneRobot, SceneSim,
    SceneWorld, LASER_HEIGHT,
};

/// The report's layout file, embedded.
pub const REPORT_LAYOUT: &str = include_str!("../../layout/warehouse.toml");

/// A bay of the racking block, by its index in the layout's list of bays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(transparent)]
pub struct BayId(u32);

impl BayId {
    /// The bay at `index` in the layout's list of bays.
    pub const fn new(index: u32) -> BayId {
        BayId(index)
    }

    /// Its index in the layout's list of bays.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

/// A pass-through bay: a gap through the whole racking block.
#[derive(Clone, Debug, PartialEq)]
pub struct Bay {
    /// Its name (`t1`): the object of the epistemic domain it stands for.
    pub name: String,
    /// The x of its axis.
    pub x: f64,
    /// Its width between the racks.
    pub width: f64,
    /// The floor between its racks, from the southern mouth to the northern.
    pub interior: Rect,
    /// Where a scout surveys it from: on its axis, the layout's standoff south of the southern
    /// mouth, facing north into it.
    pub standoff: Pose2,
}

/// A rack: one stretch of shelving, a solid box to the laser and to a robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Rack {
    /// Where it stands, in words (`block row 2, t1-t2`, `storage row y = -9.00 east`).
    pub name: String,
    /// Its footprint.
    pub rect: Rect,
}

/// What a robot does in the mission.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Role {
    /// A scout: it surveys one bay and parks off the carrier's approach.
    Scout {
        /// The bay it covers (`covers(west, t1)`).
        covers: BayId,
        /// Where it parks: the layout's `park_along` from its standoff along the block, on the
        /// side the file names.
        park: Pose2,
    },
    /// The carrier, which may cross only a bay it knows to be open.
    Carrier,
}

/// A robot of the layout: its start pose and its base.
///
/// Footprints are circles (as the TurtleBot-class bases of the report are, near enough): a
/// circle's collisions do not depend on its heading, so a robot may always turn in place.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSpec {
    /// Its name (`west`, `east`, `carrier`): the agent of the epistemic domain.
    pub name: String,
    /// What it does.
    pub role: Role,
    /// Where it starts.
    pub start: Pose2,
    /// The radius of its circular footprint, metres (at most the navigation inflation).
    pub radius: f64,
    /// The distance between its wheels, metres (its odometry integrates wheel increments).
    pub wheel_base: f64,
    /// The fastest it drives, m/s.
    pub max_linear: f64,
    /// The fastest it turns, rad/s.
    pub max_angular: f64,
}

/// The lidar every robot carries, mounted at the centre of its base.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LidarSpec {
    /// Beams per scan, evenly over the full turn, the first straight ahead.
    pub beams: usize,
    /// Shorter returns are invalid.
    pub range_min: f64,
    /// The longest return; farther beams report +∞ (REP 117).
    pub range_max: f64,
    /// Scans per second.
    pub rate_hz: f64,
}

/// The load that closes a bay in the worlds where that bay is not open.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadSpec {
    /// Across the bay.
    pub width: f64,
    /// Along the bay.
    pub depth: f64,
    /// From the southern mouth to the load's south face.
    pub from_mouth: f64,
}

impl LoadSpec {
    /// Where the load stands in `bay`: centred across it, its south face `from_mouth` in.
    pub fn in_bay(&self, bay: &Bay) -> Rect {
        let south = bay.interior.min_y + self.from_mouth;
        Rect::new(
            bay.x - 0.5 * self.width,
            south,
            bay.x + 0.5 * self.width,
            south + self.depth,
        )
    }
}

/// The report's floor, or any other built the same way: checked, with everything derived.
#[derive(Clone, Debug)]
pub struct Layout {
    pub(crate) hall: Rect,
    pub(crate) margin: f64,
    pub(crate) inflation: f64,
    pub(crate) block: Rect,
    pub(crate) block_rows: usize,
    pub(crate) bays: Vec<Bay>,
    pub(crate) racks: Vec<Rack>,
    pub(crate) load: LoadSpec,
    pub(crate) standoff: f64,
    pub(crate) park_along: f64,
    pub(crate) dock: Rect,
    pub(crate) lidar: LidarSpec,
    pub(crate) robots: Vec<RobotSpec>,
    pub(crate) worlds: Vec<BayId>,
    pub(crate) default_world: BayId,
    pub(crate) geometry: GridGeometry,
    pub(crate) plan: FloorPlan,
}

impl Layout {
    /// The report's floor (`layout/warehouse.toml`, embedded in the binary).
    pub fn report() -> Layout {
        // The embedded file is checked by this crate's tests; failing here is a build defect,
        // not bad input.
        Layout::from_toml(REPORT_LAYOUT)
            .unwrap_or_else(|e| unreachable!("the embedded report layout is refused: {e}"))
    }

    /// Reads and checks a layout file.
    ///
    /// # Errors
    /// [`LayoutError`] naming the field, `file:line:column` and the fault.
    pub fn load(path: impl AsRef<Path>) -> Result<Layout, LayoutError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| LayoutError::io(path, &e))?;
        Layout::from_toml(&text).map_err(|e| e.in_file(path))
    }

    /// Checks a layout given as TOML text.
    ///
    /// # Errors
    /// As [`Layout::load`], without a file name.
    pub fn from_toml(text: &str) -> Result<Layout, LayoutError> {
        validate::layout(text)
    }

    /// The hall's floor, inside its walls.
    pub fn hall(&self) -> Rect {
        self.hall
    }

    /// The grid every map of the mission lies on: the hall and a band of wall around it, at
    /// the layout's resolution (the report's 310 × 510 cells of 0.1 m).
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// How far navigation keeps a robot's centre from anything occupied, metres.
    pub fn inflation(&self) -> f64 {
        self.inflation
    }

    /// The racking block's outline, wall to wall.
    pub fn block(&self) -> Rect {
        self.block
    }

    /// How many rows of shelving the block has.
    pub fn block_rows(&self) -> usize {
        self.block_rows
    }

    /// Every bay, in file order.
    pub fn bays(&self) -> &[Bay] {
        &self.bays
    }

    /// Every bay's id, in file order.
    pub fn bay_ids(&self) -> impl Iterator<Item = BayId> + '_ {
        (0..self.bays.len() as u32).map(BayId::new)
    }

    /// One bay.
    ///
    /// # Panics
    /// If `id` is not a bay of this layout (ids come from this layout's own accessors).
    pub fn bay(&self, id: BayId) -> &Bay {
        &self.bays[id.index()]
    }

    /// The bay of that name.
    pub fn bay_named(&self, name: &str) -> Option<BayId> {
        self.bays
            .iter()
            .position(|b| b.name == name)
            .map(|i| BayId::new(i as u32))
    }

    /// Every rack: the block's rows between the walls and the bays, then each floor's rows.
    pub fn racks(&self) -> &[Rack] {
        &self.racks
    }

    /// The load of the layout, as it stands in a closed bay.
    pub fn load_spec(&self) -> LoadSpec {
        self.load
    }

    /// The footprint of the load that closes `bay` in the worlds where it is not open.
    pub fn load_in(&self, bay: BayId) -> Rect {
        self.load.in_bay(self.bay(bay))
    }

    /// The distance of a standoff from its bay's southern mouth.
    pub fn standoff_distance(&self) -> f64 {
        self.standoff
    }

    /// How far along the block a scout parks from its standoff.
    pub fn park_along(&self) -> f64 {
        self.park_along
    }

    /// Where the carrier delivers.
    pub fn dock(&self) -> Rect {
        self.dock
    }

    /// The lidar every robot carries.
    pub fn lidar(&self) -> LidarSpec {
        self.lidar
    }

    /// Every robot, in file order (robot `i` is `RobotId::new(i)`).
    pub fn robots(&self) -> &[RobotSpec] {
        &self.robots
    }

    /// One robot.
    ///
    /// # Panics
    /// If `id` is not a robot of this layout.
    pub fn robot(&self, id: RobotId) -> &RobotSpec {
        &self.robots[id.index()]
    }

    /// The robot of that name.
    pub fn robot_named(&self, name: &str) -> Option<RobotId> {
        self.robots
            .iter()
            .position(|r| r.name == name)
            .map(|i| RobotId::new(i as u32))
    }

    /// The carrier (a layout has exactly one).
    pub fn carrier(&self) -> RobotId {
        let i = self.robots.iter().position(|r| r.role == Role::Carrier);
        RobotId::new(i.unwrap_or_else(|| unreachable!("a checked layout has a carrier")) as u32)
    }

    /// The worlds, each named by its open bay, in file order.
    pub fn worlds(&self) -> &[BayId] {
        &self.worlds
    }

    /// The world a run uses unless told otherwise (the report's `open:=t2`).
    pub fn default_world(&self) -> BayId {
        self.default_world
    }

    /// The world whose open bay is named `name`.
    ///
    /// # Errors
    /// [`LayoutErrorKind::UnknownName`] if no world of the layout is named so.
    pub fn world_named(&self, name: &str) -> Result<BayId, LayoutError> {
        self.worlds
            .iter()
            .copied()
            .find(|&w| self.bay(w).name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self
                    .worlds
                    .iter()
                    .map(|&w| self.bay(w).name.as_str())
                    .collect();
                LayoutError::new(
                    LayoutErrorKind::UnknownName,
                    "open",
                    format!("no world `{name}` (the worlds are {})", names.join(", ")),
                )
            })
    }

    /// The floor plan every robot holds and the regions on it (bays unknown, Figure 6).
    pub fn plan(&self) -> &FloorPlan {
        &self.plan
    }

    /// The floor plan as an occupancy grid: walls and racks occupied, the bays' interiors
    /// unknown, the rest free.
    pub fn floor_plan(&self) -> &OccupancyGrid {
        self.plan.grid()
    }

    /// The true world in which `open` is the open bay: the plan's racks and walls, and a load
    /// in every other bay.
    pub fn true_world(&self, open: BayId) -> TrueWorld {
        TrueWorld::new(self, open)
    }
}

impl fmt::Display for Layout {
    /// A summary: the hall, the grid, the bays, the robots and the worlds.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let g = &self.geometry;
        writeln!(
            f,
            "hall {:.1} x {:.1} m; grid {} x {} cells of {} m; inflation {} m",
            self.hall.width(),
            self.hall.height(),
            g.width(),
            g.height(),
            g.resolution(),
            self.inflation
        )?;
        for (i, bay) in self.bays.iter().enumerate() {
            let id = BayId::new(i as u32);
            writeln!(
                f,
                "bay {}: x = {:.2}, {:.2} m wide, interior {} ({} cells), corridor {} cells, standoff ({:.2}, {:.2})",
                bay.name,
                bay.x,
                bay.width,
                bay.interior,
                self.plan.interior(id).len(),
                self.plan.corridor(id).len(),
                bay.standoff.x,
                bay.standoff.y
            )?;
        }
        for robot in &self.robots {
            let role = match robot.role {
                Role::Carrier => "carrier".to_owned(),
                Role::Scout { covers, park } => format!(
                    "scout of {}, parks at ({:.2}, {:.2})",
                    self.bay(covers).name,
                    park.x,
                    park.y
                ),
            };
            writeln!(
                f,
                "robot {}: {role}; starts at ({:.2}, {:.2}, {:.0} deg), radius {} m",
                robot.name,
                robot.start.x,
                robot.start.y,
                robot.start.yaw.to_degrees(),
                robot.radius
            )?;
        }
        let worlds: Vec<&str> = self
            .worlds
            .iter()
            .map(|&w| self.bay(w).name.as_str())
            .collect();
        write!(
            f,
            "worlds: open = {} (default {})",
            worlds.join(" | "),
            self.bay(self.default_world).name
        )
    }
}
