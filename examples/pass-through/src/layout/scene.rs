//! The layout as a scene description (JSON): every solid box with what it is, the robots, the
//! lidar, the dock, the bays and each world's loads, all derived here, so that a second
//! implementation of the world (a MuJoCo scene built from Python) places exactly what the
//! simulator collides with and no shelf is placed twice.
//!
//! [`Layout::scene`] describes every world at once; [`Layout::world_scene`] describes the one a
//! run uses, with what a physics engine needs beside the boxes (each box also by centre, size and
//! yaw, the scan plane's height and the sensors' noise, the control period and physics step, and
//! each robot's odometry error model), so that a second implementation reproduces the simulator's
//! sensing and not only its floor.

use serde::Serialize;

use super::{BayId, Layout, Rect, Role};
use crate::sim::SimConfig;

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
}

/// A box of one world's scene: its corners, and the same box as a physics engine places it
/// (centre, full size, yaw about the vertical; every box of a layout is axis-aligned, yaw 0).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorldBox {
    /// The box by its corners.
    #[serde(flatten)]
    pub corners: SceneBox,
    /// Its centre `[x, y]`, metres.
    pub centre: [f64; 2],
    /// Its full extent `[along x, along y]`, metres.
    pub size: [f64; 2],
    /// Its turn about the vertical, radians (0: the layout places axis-aligned boxes).
    pub yaw: f64,
}

impl From<SceneBox> for WorldBox {
    fn from(b: SceneBox) -> WorldBox {
        WorldBox {
            centre: [0.5 * (b.min[0] + b.max[0]), 0.5 * (b.min[1] + b.max[1])],
            size: [b.max[0] - b.min[0], b.max[1] - b.min[1]],
            yaw: 0.0,
            corners: b,
        }
    }
}

/// A robot's wheel odometry as the Rust simulator models it ([`crate::sim::OdometryNoise`]):
/// each wheel's increment is scaled by `1 + bias` and gets Gaussian noise of
/// `wheel_sigma · √|increment|`; the biases are `s·scale_bias ∓ y·yaw_bias / 2` (left, right)
/// with the signs `s`, `y` drawn once per robot from the run's seed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneOdometry {
    /// Noise of each wheel's increment per square-root metre rolled.
    pub wheel_sigma: f64,
    /// Magnitude of the common scale error of both wheels.
    pub scale_bias: f64,
    /// The difference between the right and the left wheel's scale errors.
    pub yaw_bias: f64,
    /// The wheel base the odometry integrates with, metres.
    pub wheel_base: f64,
}

/// A robot of one world's scene: the robot and its odometry's error model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorldRobot {
    /// The robot.
    #[serde(flatten)]
    pub robot: SceneRobot,
    /// Its odometry's error model.
    pub odometry: SceneOdometry,
}

/// The lidar of one world's scene: the layout's scanner and its noise.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorldLidar {
    /// The scanner.
    #[serde(flatten)]
    pub lidar: SceneLidar,
    /// The scan plane's height above the floor, metres.
    pub height: f64,
    /// Standard deviation of the Gaussian noise of each return, metres.
    pub range_sigma: f64,
    /// Probability that a beam returns nothing valid (reported as 0.0).
    pub dropout: f64,
}

/// One world of the layout as a physics engine builds it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorldScene {
    /// The open bay: the world's name.
    pub open: String,
    /// The hall's floor, inside its walls.
    pub hall: WorldBox,
    /// The grid every map lies on.
    pub grid: SceneGrid,
    /// The hall's walls.
    pub walls: Vec<WorldBox>,
    /// The racks.
    pub racks: Vec<WorldBox>,
    /// The loads standing in this world's closed bays.
    pub loads: Vec<WorldBox>,
    /// The bays' interiors (not solid).
    pub bays: Vec<WorldBox>,
    /// The dock (not solid).
    pub dock: WorldBox,
    /// The robots with their odometry models.
    pub robots: Vec<WorldRobot>,
    /// The lidar every robot carries, with its noise.
    pub lidar: WorldLidar,
    /// Seconds of one world step (one command, one observation per robot).
    pub control_period: f64,
    /// Seconds of one physics step (a control period is a whole number of them).
    pub physics_step: f64,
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
    /// The scene: everything a second world implementation needs to place, derived from this
    /// layout (the simulator's walls are the `wall` boxes, its racks the `rack` boxes, its
    /// loads those of the world it runs).
    pub fn scene(&self) -> Scene {
        let world = self.true_world(self.default_world);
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
                    }
                })
                .collect(),
            lidar: SceneLidar {
                beams: self.lidar.beams,
                range_min: self.lidar.range_min,
                range_max: self.lidar.range_max,
                rate_hz: self.lidar.rate_hz,
            },
            worlds: self
                .worlds
                .iter()
                .map(|&open| SceneWorld {
                    open: self.bay(open).name.clone(),
                    loads: self
                        .bay_ids()
                        .filter(|&b| b != open)
                        .map(|b| scene_box("load", self.bay(b).name.clone(), self.load_in(b)))
                        .collect(),
                })
                .collect(),
            default_world: self.bay(self.default_world).name.clone(),
        }
    }

    /// The world in which `open` is the open bay, as a physics engine builds it, with the
    /// sensors and periods of `sim` (the Rust simulator's: pass the [`SimConfig`] a run of the
    /// simulator would use, so that both implementations sense alike).
    ///
    /// # Panics
    /// If `open` is not a bay of this layout (ids come from this layout's own accessors).
    pub fn world_scene(&self, open: BayId, sim: &SimConfig) -> WorldScene {
        let scene = self.scene();
        let boxes = |v: Vec<SceneBox>| v.into_iter().map(WorldBox::from).collect::<Vec<_>>();
        let (walls, racks): (Vec<_>, Vec<_>) =
            scene.solids.into_iter().partition(|b| b.kind == "wall");
        let name = self.bay(open).name.clone();
        let loads = scene
            .worlds
            .into_iter()
            .find(|w| w.open == name)
            .map(|w| w.loads)
            .unwrap_or_default();
        let odometry = sim.odometry_noise();
        let noise = sim.lidar_noise();
        WorldScene {
            open: name,
            hall: scene.hall.into(),
            grid: scene.grid,
            walls: boxes(walls),
            racks: boxes(racks),
            loads: boxes(loads),
            bays: boxes(scene.bays),
            dock: scene.dock.into(),
            robots: scene
                .robots
                .into_iter()
                .map(|robot| WorldRobot {
                    odometry: SceneOdometry {
                        wheel_sigma: odometry.wheel_sigma,
                        scale_bias: odometry.scale_bias,
                        yaw_bias: odometry.yaw_bias,
                        wheel_base: robot.wheel_base,
                    },
                    robot,
                })
                .collect(),
            lidar: WorldLidar {
                lidar: scene.lidar,
                height: self.lidar.height,
                range_sigma: noise.range_sigma,
                dropout: noise.dropout,
            },
            control_period: sim.control_period(),
            physics_step: sim.physics_step(),
        }
    }

    /// [`Layout::scene`] as pretty-printed JSON.
    pub fn scene_json(&self) -> String {
        serde_json::to_string_pretty(&self.scene())
            .unwrap_or_else(|e| unreachable!("a scene of numbers and names serialises: {e}"))
    }
}
