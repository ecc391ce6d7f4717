//! The report's Tables 4 and 5 as text, from what the runs reported.

use std::fmt::Write as _;

use super::RunSummary;

/// Table 4: one run, as it reported each action, and the model after it; then how it ended and
/// the wall time's shares (planning, SLAM, fusion, μ, navigation, and the rest).
pub fn table_4(run: &RunSummary) -> String {
    let mut text = format!(
        "Table 4: the open = {} world, as the run reported it\n",
        run.open.as_deref().unwrap_or("?")
    );
    let width = run
        .table
        .iter()
        .map(|r| r.action.chars().count())
        .max()
        .unwrap_or(6)
        .max(6);
    let _ = writeln!(text, "{:width$}  {:<24}  Reported", "Action", "Model after");
    for row in &run.table {
        let _ = writeln!(
            text,
            "{:width$}  {:<24}  {}",
            row.action, row.model_after, row.reported
        );
    }
    let f = &run.finish;
    let _ = writeln!(
        text,
        "reached goal: {}; disagreements: {}; contradictions: {}; {:.1} s simulated, {:.1} s wall{}",
        f.reached_goal,
        f.disagreements,
        f.contradictions,
        f.sim_s,
        run.wall_s,
        f.reason.as_deref().map(|r| format!("; {r}")).unwrap_or_default()
    );
    let shares: Vec<String> = run
        .time_shares
        .iter()
        .map(|(part, share)| format!("{part} {:.0} %", 100.0 * share))
        .collect();
    let _ = writeln!(text, "wall time: {}", shares.join(", "));
    text
}

/// Table 5: one policy in several worlds.
pub fn table_5(runs: &[RunSummary]) -> String {
    let mut text = String::from("Table 5: one policy in three worlds\n");
    let _ = writeln!(
        text,
        "{:<5} {:<58} {:<16} {:<22} {:>8} {:>6}",
        "Open", "Scouts read", "Route", "Safe by", "To dock", "Leaf"
    );
    for run in runs {
        let f = &run.finish;
        let route = match &f.crossed_bay {
            Some(bay) if f.reached_goal => format!("{:.1} m via {bay}", f.route_m),
            _ => "none".to_owned(),
        };
        let _ = writeln!(
            text,
            "{:<5} {:<58} {:<16} {:<22} {:>7.0}s {:>6}",
            run.open.as_deref().unwrap_or("?"),
            f.scouts_read,
            route,
            f.safe_by.as_deref().unwrap_or("-"),
            f.sim_s,
            f.leaf.map_or("-".to_owned(), |l| l.to_string())
        );
    }
    text
}
