//! Integration tests of occupancy values, thresholds and the log-odds grid.

use del_grid::{
    log_odds, probability, CellState, GridGeometry, LogOddsConfig, LogOddsGrid, OccupancyGrid,
    Pose2, Thresholds,
};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// The log-odds grid against a direct computation in f64: the clamped sum of the evidence.
    #[test]
    fn log_odds_is_the_clamped_sum_of_evidence(observations in proptest::collection::vec(any::<bool>(), 0..40)) {
        let g = GridGeometry::new(Pose2::default(), 0.1, 1, 1).unwrap();
        let config = LogOddsConfig::default();
        let mut grid = LogOddsGrid::new(g, config);
        let (low, high) = (log_odds(config.clamp_min()), log_odds(config.clamp_max()));
        let mut expected = 0.0_f64;
        for &hit in &observations {
            if hit { grid.hit(0) } else { grid.miss(0) }
            let evidence = if hit { log_odds(config.hit()) } else { log_odds(config.miss()) };
            expected = (expected + evidence).clamp(low, high);
        }
        let value = grid.to_occupancy().data()[0];
        if observations.is_empty() {
            prop_assert_eq!(value, -1);
        } else {
            let reference = (probability(expected) * 100.0).round() as i8;
            prop_assert!((value - reference).abs() <= 1, "{} vs {}", value, reference);
            prop_assert!((12..=97).contains(&value));
        }
    }

    /// A value reads the same through the thresholds as map_saver writes it.
    #[test]
    fn classification_matches_map_saver(value in -1i8..=100) {
        let state = Thresholds::default().classify(value);
        let written = if value < 0 { 205 } else if value <= 20 { 254 } else if value >= 65 { 0 } else { 205 };
        let expected = match written { 254 => CellState::Free, 0 => CellState::Occupied, _ => CellState::Unknown };
        prop_assert_eq!(state, expected);
    }
}

#[test]
fn out_of_range_values_are_refused_naming_the_field() {
    let g = GridGeometry::new(Pose2::default(), 0.1, 3, 1).unwrap();
    let error = OccupancyGrid::from_slice(g, &[0, -5, 0]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "data[1] = -5 is out of range (allowed: -1..=100)"
    );
    assert!(Thresholds::new(0.65, -0.1)
        .unwrap_err()
        .to_string()
        .contains("free_thresh"));
    assert!(LogOddsConfig::new(0.7, 0.4, 0.6, 0.97)
        .unwrap_err()
        .to_string()
        .contains("clamp_min"));
}

#[test]
fn the_data_view_is_row_major_from_the_origin() {
    let g = GridGeometry::new(Pose2::new(2.0, 3.0, 0.0), 0.5, 3, 2).unwrap();
    let grid = OccupancyGrid::from_slice(g, &[0, 1, 2, 3, 4, 5]).unwrap();
    // The cell at the origin corner is data[0]; one row up is data[width].
    let at = |x: f64, y: f64| grid.get(g.world_to_cell(x, y).unwrap()).unwrap();
    assert_eq!(at(2.1, 3.1), 0);
    assert_eq!(at(2.1, 3.6), 3);
    assert_eq!(at(3.4, 3.9), 5);
    assert_eq!(grid.known_count(), 6);
    assert_eq!(grid.clone().into_data(), vec![0, 1, 2, 3, 4, 5]);
}
