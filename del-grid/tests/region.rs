//! Integration tests of regions: readings, counts, and the corridor of a bay.

use del_grid::{Cell, GridGeometry, OccupancyGrid, Pose2, Region, Thresholds, Verdict};
use proptest::prelude::*;

fn geometry(w: usize, h: usize) -> GridGeometry {
    GridGeometry::new(Pose2::new(-1.0, -1.0, 0.0), 0.05, w, h).unwrap()
}

fn region_on(w: usize, h: usize) -> impl Strategy<Value = Region> {
    proptest::collection::vec(any::<bool>(), w * h).prop_map(move |bits| {
        let g = geometry(w, h);
        Region::from_cells(
            g,
            bits.iter()
                .enumerate()
                .filter(|(_, &b)| b)
                .map(|(i, _)| g.cell(i).unwrap()),
        )
        .unwrap()
    })
}

fn sized() -> impl Strategy<Value = (usize, usize)> {
    (1usize..20, 1usize..20)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn an_all_free_region_is_clear(region in sized().prop_flat_map(|(w, h)| region_on(w, h)), free in 0i8..=20) {
        let grid = OccupancyGrid::from_data(*region.geometry(), vec![free; region.geometry().cell_count()]).unwrap();
        let reading = region.read(&grid, &Thresholds::default()).unwrap();
        prop_assert_eq!(reading.verdict, Verdict::Clear);
        prop_assert_eq!((reading.cells, reading.observed, reading.occupied), (region.len(), region.len(), 0));
    }

    #[test]
    fn one_occupied_cell_blocks(
        region in sized().prop_flat_map(|(w, h)| region_on(w, h)),
        pick in any::<prop::sample::Index>(),
        background in prop_oneof![Just(-1i8), Just(0i8), Just(50i8)],
    ) {
        prop_assume!(!region.is_empty());
        let g = *region.geometry();
        let mut grid = OccupancyGrid::from_data(g, vec![background; g.cell_count()]).unwrap();
        let cells: Vec<Cell> = region.cells().collect();
        grid.set(cells[pick.index(cells.len())], 100).unwrap();
        let reading = region.read(&grid, &Thresholds::default()).unwrap();
        prop_assert_eq!(reading.verdict, Verdict::Blocked);
        prop_assert_eq!(reading.occupied, 1);
        let observed = if background == 0 { region.len() } else { 1 };
        prop_assert_eq!(reading.observed, observed);
    }

    #[test]
    fn undecided_exactly_when_unobserved_and_unblocked(
        (region, data) in sized().prop_flat_map(|(w, h)| (region_on(w, h), proptest::collection::vec(prop_oneof![Just(-1i8), Just(0i8), Just(40i8)], w * h))),
    ) {
        let grid = OccupancyGrid::from_data(*region.geometry(), data).unwrap();
        let reading = region.read(&grid, &Thresholds::default()).unwrap();
        let all_free = region.indices().all(|i| grid.data()[i] == 0);
        prop_assert_eq!(reading.verdict == Verdict::Clear, all_free);
        prop_assert_eq!(reading.verdict == Verdict::Undecided, !all_free);
        prop_assert_eq!(reading.observed, region.indices().filter(|&i| grid.data()[i] == 0).count());
    }
}

/// A bay of the report's floor at 0.05 m: racks either side of a 2.6 m gap, 4 m deep.
#[test]
fn a_bay_corridor_reads_with_its_counts() {
    let g = GridGeometry::new(Pose2::new(-3.0, -3.0, 0.0), 0.05, 120, 120).unwrap();
    let interior = Region::from_box(g, (-1.3, -2.0), (1.3, 2.0)).unwrap();
    let west = Region::from_box(g, (-3.0, -2.0), (-1.3, 2.0)).unwrap();
    let east = Region::from_box(g, (1.3, -2.0), (3.0, 2.0)).unwrap();
    let corridor = interior
        .corridor(&west.union(&east).unwrap(), 0.35)
        .unwrap();
    assert_eq!(interior.len(), 52 * 80);
    assert_eq!(corridor.len(), 38 * 80);
    // Nothing of the corridor lies within 0.35 m of a wall cell.
    for cell in corridor.cells() {
        let (x, _) = g.cell_center(cell);
        assert!(x.abs() <= 1.3 - 0.35 + 1e-9, "{cell:?} at x = {x}");
    }
    // A scout that saw the southern third of the corridor, and a load at its middle.
    let mut grid = OccupancyGrid::unknown(g);
    for cell in corridor.cells() {
        let (_, y) = g.cell_center(cell);
        if y < -0.7 {
            grid.set(cell, 0).unwrap();
        }
    }
    let reading = corridor.read(&grid, &Thresholds::default()).unwrap();
    assert_eq!(reading.verdict, Verdict::Undecided);
    assert_eq!(
        reading.to_string(),
        format!(
            "undecided: {} of {} cells observed, 0 occupied",
            38 * 26,
            38 * 80
        )
    );
    grid.set(g.world_to_cell(0.0, -0.8).unwrap(), 100).unwrap();
    assert_eq!(
        corridor
            .read(&grid, &Thresholds::default())
            .unwrap()
            .verdict,
        Verdict::Blocked
    );
}

#[test]
fn region_errors_name_their_inputs() {
    let g = geometry(4, 4);
    assert!(Region::from_cells(g, [Cell::new(4, 0)])
        .unwrap_err()
        .to_string()
        .contains("(4, 0)"));
    assert!(Region::from_polygon(g, &[(0.0, 0.0), (1.0, 0.0)])
        .unwrap_err()
        .to_string()
        .contains("polygon"));
    assert!(Region::from_box(g, (1.0, 0.0), (0.0, 1.0)).is_err());
    let other = GridGeometry::new(Pose2::default(), 0.05, 4, 4).unwrap();
    assert!(Region::full(g)
        .union(&Region::full(other))
        .unwrap_err()
        .to_string()
        .contains("origin.x"));
}
