//! The mission's steps that touch the model: a survey's sensed event, an exchange, the route
//! evaluation with its Proposition 2 check, the start of a crossing and the docking. Each checks
//! its grounding against the model and logs a disagreement when they differ.

use del_grid::{RegionReading, Verdict};
use serde_json::json;

use super::cross::Cross;
use super::epistemic::Applied;
use super::log::TableRow;
use super::record::{ContradictionSnapshot, ExchangeSnapshot, RouteSnapshot, SurveySnapshot};
use super::route::{evaluate_route, lifted_bays, RouteQuery};
use super::timing::timed;
use super::{Activity, Mission};
use crate::layout::BayId;
use crate::world::RobotId;

impl Mission {
    fn bay_name(&self, bay: BayId) -> String {
        self.layout.bay(bay).name.clone()
    }

    /// Grounding 1: the event the scout's own map decided, applied to the model.
    pub(super) fn sensed(&mut self, scout: RobotId, reading: RegionReading) {
        let Some(node) = self.node else { return };
        let name = self.action_name(node);
        let Some(super::MissionAction::Survey { bay, .. }) = self.plan.actions.get(node).copied()
        else {
            return;
        };
        let event = match reading.verdict {
            Verdict::Clear => "e-open",
            _ => "e-shut",
        };
        let scout_name = self.robots[scout.index()].name.clone();
        let bay_name = self.bay_name(bay);
        match self.state.apply(&name, Some(event)) {
            Applied::Updated { .. } => {}
            other => {
                self.disagree(
                    Some(scout),
                    Some(&name),
                    format!(
                        "{scout_name}'s map decided {event} on {bay_name}, the model: {other:?}"
                    ),
                );
                self.end(false, Some(format!("sensing grounding failed on {name}")));
                return;
            }
        }
        let verdict = if reading.verdict == Verdict::Clear {
            "open"
        } else {
            "¬open"
        };
        let reported = format!("own map: {}; {verdict}", reading.describe("corridor"));
        self.scouts_read.push(format!(
            "{scout_name}: {bay_name} {}, {}/{}",
            reading.verdict, reading.observed, reading.cells
        ));
        let data = json!({
            "bay": bay_name, "event": event, "verdict": reading.verdict.to_string(),
            "cells": reading.cells, "observed": reading.observed, "occupied": reading.occupied,
        });
        self.event(Some(scout), Some(&name), "sensed", reported.clone(), data);
        let robot = &mut self.robots[scout.index()];
        robot.sync();
        self.record.surveys.push(SurveySnapshot {
            scout,
            bay,
            own: robot.node.own().clone(),
            track: robot.slam.track().iter().map(|t| t.pose).collect(),
            reading,
        });
        self.table.push(TableRow::new(
            format!("survey({scout_name}, {bay_name})"),
            reported,
            self.state.sizes(),
        ));
        self.pending_event = Some(event.to_owned());
    }

    /// share-open / share-shut(from, to, bay): the fusion, the model update, and grounding 2.
    pub(super) fn share(&mut self, name: &str, from: RobotId, to: RobotId, bay: BayId, open: bool) {
        self.robots[from.index()].sync();
        self.robots[to.index()].sync();
        let sender_name = self.robots[from.index()].name.clone();
        let receiver_name = self.robots[to.index()].name.clone();
        let sent = self.robots[from.index()].node.knowledge().fused().clone();
        let sender_own = self.robots[from.index()].node.read_own(bay);
        let before = self.robots[to.index()].node.knowledge().clone();
        let receiver = &mut self.robots[to.index()].node;
        let received = timed(&mut self.exchange_time, || {
            receiver.receive(&sender_name, &sent)
        });
        self.record.exchanges.push(ExchangeSnapshot {
            action: name.to_owned(),
            receiver: to,
            before,
            after: self.robots[to.index()].node.knowledge().clone(),
        });
        let report = match received {
            Ok(report) => report,
            Err(e) => {
                self.disagree(
                    Some(to),
                    Some(name),
                    format!("the exchange was refused: {e}"),
                );
                self.end(false, Some(format!("exchange {name} refused")));
                return;
            }
        };
        if let Applied::Updated { .. } = self.state.apply(name, None) {
        } else {
            self.disagree(
                Some(to),
                Some(name),
                format!("{name} cannot be applied to the model"),
            );
            self.end(false, Some(format!("{name} not applicable")));
            return;
        }
        let received = self.robots[to.index()].node.read(bay);
        let bay_name = self.bay_name(bay);
        let expected = if open {
            Verdict::Clear
        } else {
            Verdict::Blocked
        };
        let by_elimination =
            received.verdict == Verdict::Undecided && sender_own.verdict == Verdict::Undecided;
        if received.verdict != expected && !by_elimination {
            self.disagree(
                Some(to),
                Some(name),
                format!(
                    "after {name} {receiver_name}'s map reads {bay_name} {received}, expected {expected} (sender's own map: {sender_own})"
                ),
            );
        }
        let per_bay: Vec<String> = self
            .layout
            .bay_ids()
            .map(|b| {
                format!(
                    "{} in {}",
                    report.newly_known_per_region[b.index()],
                    self.bay_name(b)
                )
            })
            .collect();
        let mut reported = format!(
            "{} cells newly known to {receiver_name}, {}",
            report.newly_known,
            per_bay.join(", ")
        );
        if by_elimination {
            reported.push_str(&format!("; {bay_name} undecided in {receiver_name}'s map: {sender_name} knew by elimination"));
        }
        let data = json!({
            "from": sender_name, "to": receiver_name, "bay": bay_name,
            "newly_known": report.newly_known,
            "newly_known_per_bay": report.newly_known_per_region,
            "receiver_reading": received.verdict.to_string(),
            "by_elimination": by_elimination,
            "contradictions": report.contradictions.count(),
        });
        self.event(Some(to), Some(name), "exchange", reported.clone(), data);
        let kind = if open { "share-open" } else { "share-shut" };
        self.table.push(TableRow::new(
            format!("{kind}({sender_name}, {receiver_name}, {bay_name})"),
            reported,
            self.state.sizes(),
        ));
        if to == self.layout.carrier() {
            self.log_contradictions(to);
            self.check_route(name, true);
        }
    }

    fn log_contradictions(&mut self, carrier: RobotId) {
        let robot = &self.robots[carrier.index()];
        let senders = robot.node.senders();
        for sender in senders {
            let Some(c) = self.robots[carrier.index()].node.seen_versus_told(&sender) else {
                continue;
            };
            for bay in self.layout.bay_ids().collect::<Vec<_>>() {
                let cells = c.per_region[bay.index()];
                if cells > 0 {
                    let bay_name = self.bay_name(bay);
                    self.event(
                        Some(carrier),
                        None,
                        "contradiction",
                        format!("seen versus told in {bay_name}: {cells} cells the carrier's own map contradicts {sender}'s"),
                        json!({"bay": bay_name, "sender": sender, "cells": cells}),
                    );
                }
            }
        }
    }

    /// Evaluates W and checks Proposition 2 (grounding 3); logs the region and the bays lifted.
    ///
    /// `after_exchange` marks an evaluation an exchange to the carrier triggered (the figures'
    /// before and after of the last exchange).
    pub(super) fn check_route(&mut self, when: &str, after_exchange: bool) -> Option<RouteQuery> {
        let carrier = self.layout.carrier();
        self.robots[carrier.index()].sync();
        let carrier_name = self.robots[carrier.index()].name.clone();
        let evaluated = self.evaluate_w(carrier, true);
        let query = match evaluated {
            Ok(q) => q,
            Err(e) => {
                self.disagree(
                    Some(carrier),
                    None,
                    format!("the route could not be evaluated: {e}"),
                );
                return None;
            }
        };
        let observed_free: Vec<String> = self
            .layout
            .bay_ids()
            .filter(|&b| self.robots[carrier.index()].node.read(b).verdict == Verdict::Clear)
            .map(|b| self.bay_name(b))
            .collect();
        let known_open: Vec<String> = self
            .layout
            .bay_ids()
            .map(|b| self.bay_name(b))
            .filter(|t| self.state.knows_open(&carrier_name, t))
            .collect();
        let expected = !observed_free.is_empty() || !known_open.is_empty();
        let lifted: Vec<String> = lifted_bays(&self.layout, &query)
            .into_iter()
            .map(|b| self.bay_name(b))
            .collect();
        let message = format!(
            "W after {when}: {} cells, {} iterations; carrier {} W; lifted: {}",
            query.cells,
            query.iterations,
            if query.carrier_in_w { "∈" } else { "∉" },
            if lifted.is_empty() {
                "none".to_owned()
            } else {
                lifted.join(", ")
            }
        );
        let data = json!({
            "when": when, "cells": query.cells, "iterations": query.iterations,
            "carrier_in_w": query.carrier_in_w, "lifted": lifted,
            "lifted_cells": query.lifted, "observed_free": observed_free, "known_open": known_open,
        });
        self.event(Some(carrier), None, "route", message, data);
        if query.carrier_in_w != expected {
            self.disagree(
                Some(carrier),
                None,
                format!(
                    "Proposition 2 fails after {when}: carrier in W = {}, but observed free {observed_free:?}, K_carrier open {known_open:?}",
                    query.carrier_in_w
                ),
            );
        }
        self.routes.evaluations.push((
            when.to_owned(),
            query.cells,
            query.iterations,
            query.carrier_in_w,
            lifted,
        ));
        self.last_route = Some(query.clone());
        self.record.routes.push(RouteSnapshot {
            when: when.to_owned(),
            after_exchange,
            query: query.clone(),
        });
        Some(query)
    }

    /// cross(carrier, bay): the route evaluated from where the carrier stands, then driven.
    pub(super) fn start_cross(&mut self, name: &str, carrier: RobotId, bay: BayId) {
        let Some(query) = self.check_route(name, false) else {
            self.end(false, Some("no route evaluation".into()));
            return;
        };
        if !query.carrier_in_w {
            self.end(false, Some(format!("the carrier is not in W at {name}")));
            return;
        }
        // Which bay the witness route runs through.
        let via = self.layout.bay_ids().find(|&b| {
            let interior = self.layout.plan().interior(b);
            query
                .route
                .as_ref()
                .is_some_and(|r| r.iter().any(|&c| interior.contains(c)))
        });
        if via != Some(bay) {
            self.disagree(
                Some(carrier),
                Some(name),
                format!(
                    "the witness route runs through {:?}, the action names {}",
                    via.map(|b| self.bay_name(b)),
                    self.bay_name(bay)
                ),
            );
        }
        let safe_by = if self.robots[carrier.index()].node.read(bay).verdict == Verdict::Clear {
            "observed free".to_owned()
        } else {
            format!(
                "K_{} open({})",
                self.robots[carrier.index()].name,
                self.bay_name(bay)
            )
        };
        let route = query.route.clone().unwrap_or_default();
        let cross = Cross::new(
            &self.layout,
            &self.robots[carrier.index()],
            query.safe_known.clone(),
            &route,
            self.now,
        );
        let metres = cross.witness().length();
        self.witness_m = Some(metres);
        self.event(
            Some(carrier),
            Some(name),
            "witness",
            format!(
                "witness route of W: {} cells, {metres:.1} m from the carrier's cell through {} to the dock",
                route.len(),
                self.bay_name(bay)
            ),
            json!({"bay": self.bay_name(bay), "cells": route.len(), "witness_m": metres}),
        );
        self.crossed = Some((bay, 0.0, 0.0, safe_by));
        self.activity = Activity::Cross(carrier, Box::new(cross));
    }

    /// At the dock: the crossing is applied to the model and the policy's leaf is reached.
    pub(super) fn docked(&mut self, carrier: RobotId) {
        let Some(node) = self.node else { return };
        let name = self.action_name(node);
        let Activity::Cross(_, cross) = &self.activity else {
            return;
        };
        let metres = self.robots[carrier.index()].driven - cross.started_driven;
        let seconds = self.now - cross.started_at;
        let (plans, repairs, fallbacks) = (
            cross.plans(),
            cross.witness().repairs(),
            cross.witness().fallbacks(),
        );
        if let Some(c) = &mut self.crossed {
            c.1 = metres;
            c.2 = seconds;
        }
        if !matches!(self.state.apply(&name, None), Applied::Updated { .. }) {
            self.disagree(
                Some(carrier),
                Some(&name),
                format!("{name} cannot be applied to the model"),
            );
        }
        let (bay, _, _, safe_by) =
            self.crossed
                .clone()
                .unwrap_or((BayId::new(0), 0.0, 0.0, String::new()));
        let bay_name = self.bay_name(bay);
        let reported = format!(
            "{bay_name} safe by {safe_by}; {metres:.1} m; dock after {:.0} s",
            self.now
        );
        self.event(
            Some(carrier),
            Some(&name),
            "docked",
            format!("{reported}; the witness route followed over {plans} plans, {repairs} stretches detoured locally, {fallbacks} plans on A* alone"),
            json!({"bay": bay_name, "route_m": metres, "cross_s": seconds,
                   "witness_m": self.witness_m, "plans": plans, "repairs": repairs,
                   "fallbacks": fallbacks}),
        );
        self.table.push(TableRow::new(
            format!("cross({}, {bay_name})", self.robots[carrier.index()].name),
            reported,
            self.state.sizes(),
        ));
        self.log_contradictions(carrier);
        self.advance(None);
        if self.finish.is_none() {
            self.dispatch();
        }
    }

    /// Seen versus told by the model (Sections 8 and 13): while the carrier crosses a bay it
    /// knows open, its own map may draw a wall inside the corridor (drift). Each time the own
    /// map is read, occupied corridor cells of a bay the model says the carrier knows open are
    /// a contradiction between what it saw and what it was told; the largest count per bay is
    /// kept and logged when first seen and whenever it grows, never merged silently, with what
    /// it costs the route (Figure 5: the bay's cells left in W now, against those in W when
    /// the crossing began), and the carrier's own map at that moment is kept for the figures.
    pub(super) fn seen_versus_known(&mut self, carrier: RobotId) {
        self.robots[carrier.index()].sync();
        let name = self.robots[carrier.index()].name.clone();
        for bay in self.layout.bay_ids().collect::<Vec<_>>() {
            let bay_name = self.bay_name(bay);
            if !self.state.knows_open(&name, &bay_name) {
                continue;
            }
            let own = self.robots[carrier.index()].node.read_own(bay);
            if own.occupied <= self.seen_contradictions[bay.index()] {
                continue;
            }
            self.seen_contradictions[bay.index()] = own.occupied;
            let in_w = self.bay_cells_in_w(carrier, bay);
            let interior = self.layout.plan().interior(bay);
            let at_start = self
                .record
                .routes
                .last()
                .map(|r| cells_in(&r.query.region, interior));
            let robot = &self.robots[carrier.index()];
            self.record.contradiction = Some(ContradictionSnapshot {
                bay,
                own: robot.node.own().clone(),
                track: robot.slam.track().iter().map(|t| t.pose).collect(),
                cells: own.occupied,
                in_w,
                in_w_at_start: at_start,
            });
            let cost = match (in_w, at_start) {
                (Some(now), Some(then)) => {
                    format!("; W holds {now} of the bay's cells, {then} when the crossing began")
                }
                _ => String::new(),
            };
            self.event(
                Some(carrier),
                None,
                "contradiction",
                format!(
                    "seen versus told in {bay_name}: the carrier's own map reads {} occupied corridor cells in a bay it knows open ({}){cost}",
                    own.occupied,
                    own.describe("corridor")
                ),
                json!({"bay": bay_name, "sender": "model", "cells": own.occupied,
                       "bay_cells_in_w": in_w, "bay_cells_in_w_at_start": at_start}),
            );
        }
    }

    /// The cells of `bay`'s interior in W as the carrier's knowledge map stands now (no
    /// grounding is checked: Proposition 2's hypothesis, no bay observed occupied, is what the
    /// contradiction breaks).
    fn bay_cells_in_w(&mut self, carrier: RobotId, bay: BayId) -> Option<usize> {
        let query = self.evaluate_w(carrier, false);
        let interior = self.layout.plan().interior(bay);
        query.ok().map(|q| cells_in(&q.region, interior))
    }

    /// Evaluates W over `carrier`'s fused knowledge map and the current model (timed as μ),
    /// with the carrier's own cell as the route's start when `from_carrier` (no route
    /// otherwise).
    fn evaluate_w(
        &mut self,
        carrier: RobotId,
        from_carrier: bool,
    ) -> Result<RouteQuery, del_mu::MuError> {
        let carrier_name = self.robots[carrier.index()].name.clone();
        let open_at: Vec<Vec<bool>> = self
            .layout
            .bay_ids()
            .map(|b| self.state.open_at(&self.layout.bay(b).name))
            .collect();
        let robot = &self.robots[carrier.index()];
        let (layout, model) = (&self.layout, self.state.model());
        let start = robot.cell(layout).filter(|_| from_carrier);
        timed(&mut self.mu_time, || {
            evaluate_route(
                layout,
                robot.node.knowledge().fused(),
                model,
                &carrier_name,
                &open_at,
                start,
            )
        })
    }
}

/// The cells of `region` (a bay's interior) that W holds.
fn cells_in(w: &del_mu::GridLayer, region: &del_grid::Region) -> usize {
    region.cells().filter(|c| w.get(c.x, c.y)).count()
}
