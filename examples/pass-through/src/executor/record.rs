//! What a mission keeps of its own course for the figures (the report's Figures 2 to 5): each
//! scout's own map as it stood when its survey decided, the receiver's knowledge map just before
//! and just after each exchange, every evaluation of W with the moment it was made, and the
//! carrier's own map when its sight contradicted what it knew.

use del_grid::{KnowledgeMap, OccupancyGrid, Pose2, RegionReading};

use super::route::RouteQuery;
use crate::layout::BayId;
use crate::world::RobotId;

/// A scout's own map at the moment its survey decided (Figure 2).
#[derive(Clone, Debug)]
pub struct SurveySnapshot {
    /// The scout.
    pub scout: RobotId,
    /// The bay it surveyed.
    pub bay: BayId,
    /// Its own map on the plan's grid, as the survey read it.
    pub own: OccupancyGrid,
    /// Its SLAM track up to then.
    pub track: Vec<Pose2>,
    /// What the corridor read.
    pub reading: RegionReading,
}

/// A receiver's knowledge map around one exchange (Figure 3).
#[derive(Clone, Debug)]
pub struct ExchangeSnapshot {
    /// The ground action (`share-shut_west_carrier_t1`).
    pub action: String,
    /// The receiver.
    pub receiver: RobotId,
    /// Its knowledge map just before the fusion (its own layer up to date).
    pub before: KnowledgeMap,
    /// Just after.
    pub after: KnowledgeMap,
}

/// One evaluation of W (Figure 4), with when it was made (`plan`, the exchange's action, or the
/// crossing's).
#[derive(Clone, Debug)]
pub struct RouteSnapshot {
    /// When: `plan`, or the action after which (or at which) W was evaluated.
    pub when: String,
    /// Whether the evaluation followed an exchange to the carrier.
    pub after_exchange: bool,
    /// What it found.
    pub query: RouteQuery,
}

/// The carrier's own map when a seen-versus-told contradiction last grew (Figure 5).
#[derive(Clone, Debug)]
pub struct ContradictionSnapshot {
    /// The bay it knows open and its own map draws a wall in.
    pub bay: BayId,
    /// Its own map on the plan's grid.
    pub own: OccupancyGrid,
    /// Its SLAM track up to then.
    pub track: Vec<Pose2>,
    /// Occupied corridor cells of the bay in its own map.
    pub cells: usize,
    /// The bay's cells in W now, and when the crossing began.
    pub in_w: Option<usize>,
    /// The bay's cells in W at the crossing's evaluation.
    pub in_w_at_start: Option<usize>,
}

/// Everything kept for the figures, in the order it happened.
#[derive(Clone, Debug, Default)]
pub struct Record {
    /// Each survey's decision.
    pub surveys: Vec<SurveySnapshot>,
    /// Each exchange.
    pub exchanges: Vec<ExchangeSnapshot>,
    /// Each evaluation of W.
    pub routes: Vec<RouteSnapshot>,
    /// The last growth of a seen-versus-told contradiction, if there was one.
    pub contradiction: Option<ContradictionSnapshot>,
}

impl Record {
    /// The evaluations just before and just after the last exchange to the carrier: the one
    /// before it (at the previous exchange, or at the plan) and the one it triggered.
    pub fn around_last_exchange(&self) -> Option<(&RouteSnapshot, &RouteSnapshot)> {
        let after = self.routes.iter().rposition(|r| r.after_exchange)?;
        let before = after.checked_sub(1)?;
        Some((&self.routes[before], &self.routes[after]))
    }
}
