//! What a mission reports: one [`MissionEvent`] per thing that happened (written one a line as
//! `run.jsonl`), the rows of the report's Table 4, and the run's [`Finish`].

use serde::Serialize;

/// One thing that happened during a mission.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MissionEvent {
    /// Simulated time, seconds.
    pub time: f64,
    /// The robot concerned, if one is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    /// The policy action concerned, if one is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub action: Option<String>,
    /// What kind of event: `plan`, `dispatch`, `reading`, `sensed`, `exchange`, `route`,
    /// `contradiction`, `docked`, `disagreement`, `finish`.
    pub kind: &'static str,
    /// In words.
    pub message: String,
    /// The model's worlds after the event.
    pub worlds: usize,
    /// The model's designated worlds after the event.
    pub designated: usize,
    /// The figures of the event (reading counts, fusion counts, region size and iterations).
    #[serde(skip_serializing_if = "serde_json::Value::is_null")]
    pub data: serde_json::Value,
}

/// One row of Table 4: an action of the policy as the run reported it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TableRow {
    /// The action (`survey(east, t3)`).
    pub action: String,
    /// What the run reported.
    pub reported: String,
    /// The model after it (`3 worlds, 2 designated`).
    pub model_after: String,
}

/// How a mission ended.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Finish {
    /// Whether the carrier reached the dock on a leaf of the policy.
    pub reached_goal: bool,
    /// The bay it crossed, if it crossed one.
    pub crossed_bay: Option<String>,
    /// Metres the carrier drove during the crossing (by its own estimate).
    pub route_m: f64,
    /// Simulated seconds from the start to the end.
    pub sim_s: f64,
    /// Disagreements between a grounding and the model (each fails the run).
    pub disagreements: usize,
    /// Cells where the carrier's own map contradicts what it was told, in the bays.
    pub contradictions: usize,
    /// Why the goal was not reached, when it was not.
    pub reason: Option<String>,
    /// Which leaf of the policy the run ended on, 1-based by its position in
    /// `Policy::leaves_paths` (as Table 5 prints it).
    pub leaf: Option<usize>,
    /// How the crossing was safe: `observed free` or `K_carrier open(t)`.
    pub safe_by: Option<String>,
    /// What the scouts read, in words (Table 5's second column).
    pub scouts_read: String,
    /// Seconds of simulated time the carrier's crossing took.
    pub cross_s: f64,
    /// Length of the μ witness route the crossing followed (from the carrier's cell to the
    /// dock, 4-connected cells by decreasing stage), metres.
    pub witness_m: Option<f64>,
}

impl TableRow {
    pub(crate) fn new(action: String, reported: String, sizes: (usize, usize)) -> TableRow {
        let model_after = if sizes.0 == sizes.1 && sizes.0 == 1 {
            "1 world".to_owned()
        } else {
            format!("{} worlds, {} designated", sizes.0, sizes.1)
        };
        TableRow {
            action,
            reported,
            model_after,
        }
    }
}
