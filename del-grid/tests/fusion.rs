//! Integration tests of fusion with provenance: the laws, newly known cells, contradictions.

use del_grid::fusion::fuse;
use del_grid::{GridGeometry, KnowledgeMap, OccupancyGrid, Pose2, Region, Thresholds};
use proptest::prelude::*;

fn geometry() -> GridGeometry {
    GridGeometry::new(Pose2::new(-1.0, 0.5, 0.0), 0.05, 13, 9).unwrap()
}

fn grid() -> impl Strategy<Value = OccupancyGrid> {
    let values = prop_oneof![Just(-1i8), Just(-1i8), Just(0i8), Just(100i8), -1i8..=100];
    proptest::collection::vec(values, geometry().cell_count())
        .prop_map(|data| OccupancyGrid::from_data(geometry(), data).unwrap())
}

fn knowledge_with(maps: &[(&str, &OccupancyGrid)]) -> KnowledgeMap {
    let mut k = KnowledgeMap::new(geometry(), Thresholds::default());
    k.add_region("west half", Region::from_cell_box(geometry(), 0..6, 0..9))
        .unwrap();
    for (name, map) in maps {
        let id = k.add_source(*name);
        k.merge(id, map).unwrap();
    }
    k
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn fusion_is_commutative(a in grid(), b in grid()) {
        prop_assert_eq!(fuse(&a, &b).unwrap(), fuse(&b, &a).unwrap());
        let ab = knowledge_with(&[("own", &a), ("west", &b)]);
        let ba = knowledge_with(&[("west", &b), ("own", &a)]);
        prop_assert_eq!(ab.fused(), ba.fused());
        prop_assert_eq!(ab.contradictions().count(), ba.contradictions().count());
    }

    #[test]
    fn fusion_is_associative(a in grid(), b in grid(), c in grid()) {
        prop_assert_eq!(fuse(&fuse(&a, &b).unwrap(), &c).unwrap(), fuse(&a, &fuse(&b, &c).unwrap()).unwrap());
    }

    #[test]
    fn fusion_is_idempotent(a in grid(), b in grid()) {
        prop_assert_eq!(&fuse(&a, &a).unwrap(), &a);
        let mut k = knowledge_with(&[("own", &a), ("west", &b)]);
        let west = k.source_id("west").unwrap();
        let before = k.fused().clone();
        let report = k.merge(west, &b).unwrap();
        prop_assert_eq!(report.changed, 0);
        prop_assert_eq!(report.newly_known, 0);
        prop_assert_eq!(report.new_contradictions, 0);
        prop_assert_eq!(k.fused(), &before);
    }

    #[test]
    fn fusion_never_loses_an_observed_cell(a in grid(), b in grid()) {
        let k = knowledge_with(&[("own", &a), ("west", &b)]);
        for i in 0..geometry().cell_count() {
            let fused = k.fused().data()[i];
            let (x, y) = (a.data()[i], b.data()[i]);
            prop_assert!(fused == x || fused == y);
            if x >= 0 || y >= 0 {
                prop_assert!(fused >= 0, "cell {} lost", i);
            }
        }
    }

    #[test]
    fn reports_count_what_changed(a in grid(), b in grid()) {
        let mut k = knowledge_with(&[("own", &a)]);
        let west = k.add_source("west");
        let report = k.merge(west, &b).unwrap();
        let newly: Vec<usize> = (0..geometry().cell_count()).filter(|&i| a.data()[i] < 0 && b.data()[i] >= 0).collect();
        prop_assert_eq!(report.newly_known, newly.len());
        prop_assert_eq!(report.newly_known_per_region[0], newly.iter().filter(|&&i| i % 13 < 6).count());
        let t = Thresholds::default();
        let contradictory = |i: usize| {
            let (x, y) = (t.classify(a.data()[i]), t.classify(b.data()[i]));
            use del_grid::CellState::{Free, Occupied};
            matches!((x, y), (Free, Occupied) | (Occupied, Free))
        };
        let expected = (0..geometry().cell_count()).filter(|&i| contradictory(i)).count();
        prop_assert_eq!(report.contradictions.count(), expected);
        prop_assert_eq!(report.new_contradictions, expected);
        let own = k.source_id("own").unwrap();
        prop_assert_eq!(k.contradictions_between(own, west).unwrap().count(), expected);
        // Provenance names a source that holds the fused value.
        for (i, source) in k.provenance().into_iter().enumerate() {
            match source {
                None => prop_assert_eq!(k.fused().data()[i], -1),
                Some(s) => prop_assert_eq!(k.layer(s).unwrap().data()[i], k.fused().data()[i]),
            }
        }
    }
}

/// The report's first direction: the carrier's own drifted observation of an open bay puts a
/// wall where the scouts saw floor. The knowledge map keeps both and names the disagreement.
#[test]
fn what_the_carrier_saw_against_what_it_was_told() {
    let g = geometry();
    let bay = Region::from_cell_box(g, 4..9, 0..9);
    let mut k = KnowledgeMap::new(g, Thresholds::default());
    let own = k.add_source("carrier");
    let west = k.add_source("west");
    let east = k.add_source("east");
    let t2 = k.add_region("t2", bay.clone()).unwrap();

    let mut told = OccupancyGrid::unknown(g);
    for i in bay.indices() {
        told.set_index(i, 0).unwrap();
    }
    let report = k.merge(west, &told).unwrap();
    assert_eq!(report.newly_known, bay.len());
    assert_eq!(report.newly_known_per_region[t2], bay.len());
    let report = k.merge(east, &told).unwrap();
    assert_eq!((report.newly_known, report.changed), (0, 0));

    // The carrier's map draws the east wall one metre west: down the middle of the bay.
    let mut seen = OccupancyGrid::unknown(g);
    for y in 0..9 {
        seen.set(del_grid::Cell::new(6, y), 100).unwrap();
    }
    let report = k.merge(own, &seen).unwrap();
    assert_eq!(report.contradictions.count(), 9);
    assert_eq!(report.contradictions.per_region[t2], 9);
    assert_eq!(report.new_contradictions, 9);
    assert_eq!(k.contradictions_between(own, west).unwrap().count(), 9);
    assert_eq!(k.contradictions_between(west, east).unwrap().count(), 0);
    assert_eq!(k.read(t2).unwrap().verdict, del_grid::Verdict::Blocked);
    assert_eq!(
        k.read_layer(west, t2).unwrap().verdict,
        del_grid::Verdict::Clear
    );
    assert_eq!(k.read_layer(own, t2).unwrap().occupied, 9);
    assert!(k.read(7).unwrap_err().to_string().contains("region = 7"));
    // The fused view reads the bay blocked, as the report's merge did; the layers tell why.
    assert_eq!(
        bay.read(k.fused(), k.thresholds()).unwrap().verdict,
        del_grid::Verdict::Blocked
    );
    assert_eq!(
        bay.read(k.layer(west).unwrap(), k.thresholds())
            .unwrap()
            .verdict,
        del_grid::Verdict::Clear
    );
}

#[test]
fn mismatched_geometry_is_refused_naming_both() {
    let mut k = KnowledgeMap::new(geometry(), Thresholds::default());
    let own = k.add_source("own");
    let coarse = GridGeometry::new(Pose2::new(-1.0, 0.5, 0.0), 0.1, 13, 9).unwrap();
    let message = k
        .merge(own, &OccupancyGrid::free(coarse))
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("at 0.05 m") && message.contains("at 0.1 m"),
        "{message}"
    );
    let f32_geometry =
        GridGeometry::new(Pose2::new(-1.0, 0.5, 0.0), f64::from(0.05_f32), 13, 9).unwrap();
    let report = k.merge(own, &OccupancyGrid::free(f32_geometry)).unwrap();
    assert_eq!(report.newly_known, geometry().cell_count());
}

#[derive(Clone, Debug)]
enum Update {
    Merge(usize, OccupancyGrid),
    Replace(usize, OccupancyGrid),
}

fn update() -> impl Strategy<Value = Update> {
    prop_oneof![
        3 => (0usize..3, grid()).prop_map(|(s, g)| Update::Merge(s, g)),
        1 => (0usize..3, grid()).prop_map(|(s, g)| Update::Replace(s, g)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The incremental fused view and contradiction set agree with recomputing them from the
    /// layers after any sequence of merges and replacements.
    #[test]
    fn incremental_state_matches_recomputation(updates in proptest::collection::vec(update(), 1..6)) {
        let mut k = KnowledgeMap::new(geometry(), Thresholds::default());
        let ids = [k.add_source("own"), k.add_source("west"), k.add_source("east")];
        for u in &updates {
            match u {
                Update::Merge(s, g) => { k.merge(ids[*s], g).unwrap(); }
                Update::Replace(s, g) => { k.replace(ids[*s], g).unwrap(); }
            }
        }
        let layers: Vec<&OccupancyGrid> = ids.iter().map(|&id| k.layer(id).unwrap()).collect();
        let t = Thresholds::default();
        for i in 0..geometry().cell_count() {
            let expected = layers.iter().fold(-1i8, |acc, l| del_grid::fusion::fuse_values(acc, l.data()[i]));
            prop_assert_eq!(k.fused().data()[i], expected, "cell {}", i);
            let states: Vec<_> = layers.iter().map(|l| t.classify(l.data()[i])).collect();
            let contradictory = states.contains(&del_grid::CellState::Free) && states.contains(&del_grid::CellState::Occupied);
            prop_assert_eq!(k.contradictions().cells.mask().contains(i), contradictory, "cell {}", i);
        }
    }
}
