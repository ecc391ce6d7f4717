//! The PNG figures of a run, in the manner of the report's Figures 2 to 6, each file named for
//! what it shows (README lists them):
//!
//! - `floorplan.png`: the floor plan every robot holds, the world's loads hatched when the
//!   caller said which world ran (Figure 6);
//! - `survey-<scout>-<bay>.png`: the scout's own map as its survey read it, with its track and
//!   the surveyed corridor outlined (Figure 2);
//! - `exchange-<n>-<action>-before.png` / `-after.png`: the receiver's knowledge map just
//!   before and just after the n-th exchange, each cell coloured by the source that decided it
//!   (Figure 3);
//! - `region-before-last-exchange.png` / `region-after-last-exchange.png` / `region.png` (the
//!   last evaluation, at the crossing): the winning region W coloured by the Kleene stage at
//!   which each cell entered it, the bays the formula lifted outlined in cyan, the witness
//!   route drawn (Figure 4);
//! - `contradiction-<bay>.png`: the carrier's own map when its seen-versus-told contradiction
//!   last grew, with its track, the bay's true walls outlined in blue over where its map puts
//!   them (Figure 5; only when there was one, as with `--drift`);
//! - `<robot>-own-map.png` and `carrier-knowledge.png`: every own map with its track, and the
//!   carrier's knowledge map by source, at the end of the run (Figures 2 and 3 at the end).

use std::path::Path;

use del_grid::{Cell, KnowledgeMap, Pose2};

use crate::executor::{Mission, RouteQuery};
use crate::figures::{floor_plan_picture, map_with_track, Picture, Rgb, CORRIDOR, FREE, WALL};
use crate::layout::{BayId, Layout};
use crate::world::RobotId;

/// One colour per source of a knowledge map, in source order (the own map first).
const SOURCES: [Rgb; 4] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [148, 103, 189],
];
/// The outline of a bay the formula lifted (the report's cyan).
const LIFTED: Rgb = [0, 200, 220];
/// The witness route.
const ROUTE: Rgb = [214, 39, 40];
/// Where the layout puts a bay's walls (Figure 5's blue).
const TRUE_WALL: Rgb = [31, 119, 180];
/// Pixels per cell.
const SCALE: usize = 2;

/// A knowledge map with each cell coloured by the source that decided it (occupied cells in
/// the source's colour darkened), unknown cells map_saver's grey, every corridor outlined.
pub fn knowledge_picture(layout: &Layout, knowledge: &KnowledgeMap) -> Picture {
    let g = *layout.geometry();
    let provenance = knowledge.provenance();
    let fused = knowledge.fused();
    let thresholds = *knowledge.thresholds();
    let mut picture = Picture::of_cells(g, SCALE, |c: Cell| {
        let i = c.y * g.width() + c.x;
        match provenance[i] {
            None => [205, 205, 205],
            Some(source) => {
                let base = SOURCES[source.index() % SOURCES.len()];
                match thresholds.classify(fused.data()[i]) {
                    del_grid::CellState::Occupied => base.map(|v| v / 3),
                    _ => base,
                }
            }
        }
    });
    for bay in layout.bay_ids() {
        picture.outline(layout.plan().corridor(bay), CORRIDOR);
    }
    picture
}

/// W coloured by stage (early stages, near the dock, dark blue; late ones yellow) over the
/// floor plan, each lifted bay's interior outlined in cyan and the others in the corridor's
/// colour, and the witness route from the carrier's cell drawn when there is one.
pub fn region_picture(layout: &Layout, route: &RouteQuery) -> Picture {
    let g = *layout.geometry();
    let top = route.stages.iter().copied().max().unwrap_or(1).max(1) as f64;
    let plan = layout.floor_plan();
    let mut picture = Picture::of_cells(g, SCALE, |c: Cell| {
        let i = c.y * g.width() + c.x;
        let stage = route.stages[i];
        if stage > 0 {
            let s = f64::from(stage) / top;
            [
                (255.0 * s) as u8,
                (200.0 * s + 40.0) as u8,
                (200.0 * (1.0 - s)) as u8,
            ]
        } else if plan.data()[i] >= 65 {
            WALL
        } else {
            FREE
        }
    });
    for bay in layout.bay_ids() {
        let colour = if route.lifted[bay.index()] > 0 {
            LIFTED
        } else {
            CORRIDOR
        };
        picture.outline(layout.plan().interior(bay), colour);
    }
    if let Some(cells) = &route.route {
        let centre = |c: &Cell| g.cell_center(*c);
        for pair in cells.windows(2) {
            picture.line(centre(&pair[0]), centre(&pair[1]), ROUTE);
        }
    }
    picture
}

/// Writes every figure of the run into `dir` (the loads of the world `open`, if given, on the
/// floor plan); returns the file names written, in the order of the module's list.
///
/// # Errors
/// The first file that could not be written, named.
pub fn write_figures(
    layout: &Layout,
    open: Option<BayId>,
    mission: &Mission,
    dir: &Path,
) -> Result<Vec<String>, String> {
    let mut written = Vec::new();
    let mut save = |picture: Picture, name: String| -> Result<(), String> {
        picture.write_png(dir.join(&name))?;
        written.push(name);
        Ok(())
    };
    save(
        floor_plan_picture(layout, open, SCALE),
        "floorplan.png".into(),
    )?;
    let record = mission.record();
    for survey in &record.surveys {
        let mut picture = map_with_track(&survey.own, &survey.track, SCALE);
        picture.outline(layout.plan().corridor(survey.bay), CORRIDOR);
        let name = format!(
            "survey-{}-{}.png",
            layout.robot(survey.scout).name,
            layout.bay(survey.bay).name
        );
        save(picture, name)?;
    }
    for (n, exchange) in record.exchanges.iter().enumerate() {
        for (when, map) in [("before", &exchange.before), ("after", &exchange.after)] {
            let name = format!("exchange-{}-{}-{when}.png", n + 1, exchange.action);
            save(knowledge_picture(layout, map), name)?;
        }
    }
    if let Some((before, after)) = record.around_last_exchange() {
        save(
            region_picture(layout, &before.query),
            "region-before-last-exchange.png".into(),
        )?;
        save(
            region_picture(layout, &after.query),
            "region-after-last-exchange.png".into(),
        )?;
    }
    if let Some(route) = mission.last_route() {
        save(region_picture(layout, route), "region.png".into())?;
    }
    if let Some(c) = &record.contradiction {
        let mut picture = map_with_track(&c.own, &c.track, SCALE);
        picture.outline(layout.plan().interior(c.bay), TRUE_WALL);
        picture.outline(layout.plan().corridor(c.bay), CORRIDOR);
        save(
            picture,
            format!("contradiction-{}.png", layout.bay(c.bay).name),
        )?;
    }
    for (i, robot) in layout.robots().iter().enumerate() {
        let id = RobotId::new(i as u32);
        let track: Vec<Pose2> = mission.track(id).iter().map(|t| t.pose).collect();
        let mut picture = map_with_track(mission.knowledge(id).own(), &track, SCALE);
        for bay in layout.bay_ids() {
            picture.outline(layout.plan().corridor(bay), CORRIDOR);
        }
        save(picture, format!("{}-own-map.png", robot.name))?;
    }
    let carrier = mission.knowledge(layout.carrier()).knowledge();
    save(
        knowledge_picture(layout, carrier),
        "carrier-knowledge.png".into(),
    )?;
    Ok(written)
}
