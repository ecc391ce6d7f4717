//! The layout file as written: serde types that keep every value's place in the text, so that a
//! refusal can name the line. Nothing here is checked; [`super::Layout`] checks and derives.

use serde::Deserialize;
use toml::Spanned;

pub(crate) type Number = Spanned<f64>;
pub(crate) type Text = Spanned<String>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LayoutFile {
    pub hall: Spanned<HallFile>,
    pub grid: Spanned<GridFile>,
    pub block: Spanned<BlockFile>,
    pub bay: Vec<Spanned<BayFile>>,
    pub survey: Spanned<SurveyFile>,
    pub load: Spanned<LoadFile>,
    #[serde(default)]
    pub floor: Vec<Spanned<FloorFile>>,
    pub dock: Spanned<DockFile>,
    pub lidar: Spanned<LidarFile>,
    pub robot: Vec<Spanned<RobotFile>>,
    pub worlds: Spanned<WorldsFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct HallFile {
    pub width: Number,
    pub length: Number,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct GridFile {
    pub resolution: Number,
    pub margin: Number,
    pub inflation: Number,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BlockFile {
    pub south: Number,
    pub rows: Spanned<i64>,
    pub row_depth: Number,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BayFile {
    pub name: Text,
    pub x: Number,
    pub width: Number,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SurveyFile {
    pub standoff: Number,
    pub park_along: Number,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LoadFile {
    pub width: Number,
    pub depth: Number,
    pub from_mouth: Number,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FloorFile {
    pub name: Text,
    pub lane_x: Number,
    pub lane_width: Number,
    pub end_gap: Number,
    pub row_depth: Number,
    pub rows: Vec<Number>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DockFile {
    pub min: Spanned<[f64; 2]>,
    pub max: Spanned<[f64; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LidarFile {
    pub beams: Spanned<i64>,
    pub range_min: Number,
    pub range_max: Number,
    pub rate_hz: Number,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RobotFile {
    pub name: Text,
    pub role: Text,
    pub covers: Option<Text>,
    pub park: Option<Text>,
    pub start: Spanned<StartFile>,
    pub radius: Number,
    pub wheel_base: Number,
    pub max_linear: Number,
    pub max_angular: Number,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct StartFile {
    pub x: f64,
    pub y: f64,
    pub yaw_deg: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WorldsFile {
    pub open: Vec<Text>,
    pub default: Option<Text>,
}
