//! The layout as a scene description (JSON): every solid box with what it is, the robots, the
//! lidar, the dock, the bays and each world's loads, all derived here, so that a second
//! implementation of the world (a MuJoCo scene built from Python) places exactly what the
//! simulator collides with and no shelf is placed twice. It also carries what that second
//! implementation must simulate exactly as the Rust simulator does: the control period and
//! physics step, the lidar's noise and the odometry's drift model (the simulator's defaults,
//! [`SimConfig::new`]), so that neither side keeps its own copy of a number.

use serde::Serialize;

use super::{BayId, Layout, Rect, Role};
use crate::sim::{LidarNoise, OdometryNoise, SimConfig};

/// The height above the floor of every robot's lidar, metres: the plane the scene's solids are
/// sliced at by the scene check (Section 9). The plan is 2-D; an LDS-01 on a TurtleBot-class
/// base scans about 0.2 m up.
pub const LASER_HEIGHT: f64 = 0.2;

/// Heights of the scene's solids, metres (the plan is 2-D; these only make the scene 3-D).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneHeights {
    /// The hall's walls.
    pub wall: f64,
    /// A rack: the AWS ShelfD's collision mesh is 2.64 m tall (Section 11).
    pub rack: f64,
    /// A pallet load.
    pub load: f64,
}

/// How the Rust simulator steps, which a second implementation must match.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneSim {
    /// Seconds of one `World::step`.
    pub control_period: f64,
    /// Seconds of one physics step (a whole fraction of the control period).
    pub physics_step: f64,
}

/// A wheel odometry's drift model (the simulator's `OdometryNoise`): each wheel's increment `d`
/// reads `d · (1 + bias) + N(0, (wheel_sigma · √|d|)²)`, the biases `±scale_bias ∓ yaw_bias / 2`
/// (left) and `±scale_bias ± yaw_bias / 2` (right), both signs drawn once per robot from the seed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneOdometry {
    /// Standard deviation per square-root metre rolled.
    pub wheel_sigma: f64,
    /// Magnitude of the common scale error.
    pub scale_bias: f64,
    /// The difference between the right and the left wheel's scale errors.
    pub yaw_bias: f64,
}

impl From<OdometryNoise> for SceneOdometry {
    fn from(o: OdometryNoise) -> SceneOdometry {
        SceneOdometry {
            wheel_sigma: o.wheel_sigma,
            scale_bias: o.scale_bias,
            yaw_bias: o.yaw_bias,
        }
    }
}

/// An axis-aligned box: `[min_x, min_y]` and `[max_x, max_y]`, metres.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneBox {
    /// What it is (`wall`, `rack`, `load`, `dock`, `interior`).
    pub kind: &'static str,
    /// Its name (a rack's place, a bay's name).
    pub name: String,
    /// South-west corner.
    pub min: [f64; 2],
    /// North-east corner.
    pub max: [f64; 2],
}

/// A robot of the scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneRobot {
    /// Its name.
    pub name: String,
    /// `scout` or `carrier`.
    pub role: &'static str,
    /// The bay a scout covers.
    pub covers: Option<String>,
    /// Start `[x, y, yaw]` (radians).
    pub start: [f64; 3],
    /// Where a scout surveys from, `[x, y, yaw]`.
    pub standoff: Option<[f64; 3]>,
    /// Where a scout parks, `[x, y, yaw]`.
    pub park: Option<[f64; 3]>,
    /// Footprint radius, metres.
    pub radius: f64,
    /// Wheel base, metres.
    pub wheel_base: f64,
    /// Speed limits: m/s and rad/s.
    pub max_linear: f64,
    /// Turn-rate limit, rad/s.
    pub max_angular: f64,
    /// Its odometry's drift model by default.
    pub odometry: SceneOdometry,
    /// Its odometry's drift model in a `drift` run (Section 8's drifted carrier).
    pub odometry_drift: SceneOdometry,
}

/// One world: its open bay and the loads standing in the others.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneWorld {
    /// The open bay.
    pub open: String,
    /// The loads.
    pub loads: Vec<SceneBox>,
}

/// The whole scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scene {
    /// The hall's floor, inside its walls.
    pub hall: SceneBox,
    /// The grid every map lies on: origin `[x, y]`, resolution, width, height.
    pub grid: SceneGrid,
    /// Walls and racks: what stands in every world.
    pub solids: Vec<SceneBox>,
    /// The bays' interiors.
    pub bays: Vec<SceneBox>,
    /// The dock.
    pub dock: SceneBox,
    /// The robots.
    pub robots: Vec<SceneRobot>,
    /// The lidar every robot carries.
    pub lidar: SceneLidar,
    /// The worlds.
    pub worlds: Vec<SceneWorld>,
    /// The world a run uses unless told otherwise.
    pub default_world: String,
    /// The world this scene places: its open bay.
    pub open: String,
    /// The loads of that world (those of its entry in `worlds`).
    pub loads: Vec<SceneBox>,
    /// Heights of the solids.
    pub heights: SceneHeights,
    /// The simulator's steps.
    pub sim: SceneSim,
}

/// The grid of the scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneGrid {
    /// The outer corner of cell (0, 0).
    pub origin: [f64; 2],
    /// Metres per cell.
    pub resolution: f64,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Navigation's inflation, metres.
    pub inflation: f64,
}

/// The lidar of the scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneLidar {
    /// Beams over the full turn.
    pub beams: usize,
    /// Shortest valid return, metres.
    pub range_min: f64,
    /// Longest return, metres.
    pub range_max: f64,
    /// Scans per second.
    pub rate_hz: f64,
    /// Standard deviation of each return's Gaussian noise, metres.
    pub range_sigma: f64,
    /// Probability that a beam is dropped (reported as 0.0).
    pub dropout: f64,
    /// Height of the scan plane above the floor, metres.
    pub height: f64,
}

fn scene_box(kind: &'static str, name: impl Into<String>, r: Rect) -> SceneBox {
    SceneBox {
        kind,
        name: name.into(),
        min: [r.min_x, r.min_y],
        max: [r.max_x, r.max_y],
    }
}

impl Layout {
    /// The scene of the default world ([`Layout::scene_for`] of [`Layout::default_world`]).
    pub fn scene(&self) -> Scene {
        self.scene_for(self.default_world)
    }

    /// The scene of the world where `open` is the open bay: everything a second world
    /// implementation needs to place, derived from this layout (the simulator's walls are the
    /// `wall` boxes, its racks the `rack` boxes, its loads `loads`).
    ///
    /// # Panics
    /// If `open` is not a bay of this layout (ids come from [`Layout::bay_named`] or
    /// [`Layout::bay_ids`]).
    pub fn scene_for(&self, open: BayId) -> Scene {
        let world = self.true_world(open);
        let loads_of = |open: BayId| -> Vec<SceneBox> {
            self.bay_ids()
                .filter(|&b| b != open)
                .map(|b| scene_box("load", self.bay(b).name.clone(), self.load_in(b)))
                .collect()
        };
        let config = SimConfig::new();
        let lidar_noise = LidarNoise::default();
        let walls = world
            .obstacles()
            .iter()
            .filter(|o| o.kind == super::ObstacleKind::Wall)
            .map(|o| scene_box("wall", "hall wall", o.rect));
        let racks = self
            .racks
            .iter()
            .map(|r| scene_box("rack", r.name.clone(), r.rect));
        let pose = |p: del_grid::Pose2| [p.x, p.y, p.yaw];
        let g = &self.geometry;
        Scene {
            hall: scene_box("hall", "hall", self.hall),
            grid: SceneGrid {
                origin: [g.origin().x, g.origin().y],
                resolution: g.resolution(),
                width: g.width(),
                height: g.height(),
                inflation: self.inflation,
            },
            solids: walls.chain(racks).collect(),
            bays: self
                .bays
                .iter()
                .map(|b| scene_box("interior", b.name.clone(), b.interior))
                .collect(),
            dock: scene_box("dock", "dock", self.dock),
            robots: self
                .robots
                .iter()
                .map(|r| {
                    let (role, covers, standoff, park) = match r.role {
                        Role::Carrier => ("carrier", None, None, None),
                        Role::Scout { covers, park } => (
                            "scout",
                            Some(self.bay(covers).name.clone()),
                            Some(pose(self.bay(covers).standoff)),
                            Some(pose(park)),
                        ),
                    };
                    SceneRobot {
                        name: r.name.clone(),
                        role,
                        covers,
                        start: pose(r.start),
                        standoff,
                        park,
                        radius: r.radius,
                        wheel_base: r.wheel_base,
                        max_linear: r.max_linear,
                        max_angular: r.max_angular,
                        odometry: OdometryNoise::default().into(),
                        odometry_drift: OdometryNoise::drifted().into(),
                    }
                })
                .collect(),
            lidar: SceneLidar {
                beams: self.lidar.beams,
                range_min: self.lidar.range_min,
                range_max: self.lidar.range_max,
                rate_hz: self.lidar.rate_hz,
                range_sigma: lidar_noise.range_sigma,
                dropout: lidar_noise.dropout,
                height: LASER_HEIGHT,
            },
            worlds: self
                .worlds
                .iter()
                .map(|&open| SceneWorld {
                    open: self.bay(open).name.clone(),
                    loads: loads_of(open),
                })
                .collect(),
            default_world: self.bay(self.default_world).name.clone(),
            open: self.bay(open).name.clone(),
            loads: loads_of(open),
            heights: SceneHeights {
                wall: 3.0,
                rack: 2.64,
                load: 1.5,
            },
            sim: SceneSim {
                control_period: config.control_period(),
                physics_step: config.physics_step(),
            },
        }
    }

    /// [`Layout::scene`] as pretty-printed JSON.
    pub fn scene_json(&self) -> String {
        self.scene_json_for(self.default_world)
    }

    /// [`Layout::scene_for`] as pretty-printed JSON.
    ///
    /// # Panics
    /// If `open` is not a bay of this layout.
    pub fn scene_json_for(&self, open: BayId) -> String {
        serde_json::to_string_pretty(&self.scene_for(open))
            .unwrap_or_else(|e| unreachable!("a scene of numbers and names serialises: {e}"))
    }
}
