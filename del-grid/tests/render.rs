//! Integration tests of rendering: PNG files that decode to the pictures meant.

use del_grid::render::{self, NEVER_COLOUR, SOURCE_PALETTE, UNKNOWN_GREY};
use del_grid::{Cell, GridGeometry, KnowledgeMap, OccupancyGrid, Pose2, Region, Thresholds};

fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    pixels.truncate(info.buffer_size());
    (info.width, info.height, pixels)
}

#[test]
fn the_grey_map_decodes_to_its_pixels() {
    let g = GridGeometry::new(Pose2::default(), 0.05, 3, 2).unwrap();
    let grid = OccupancyGrid::from_data(g, vec![0, 100, -1, 0, 0, 0]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("map.png");
    render::grey(&grid).write_png(&path).unwrap();
    let (w, h, pixels) = decode(&std::fs::read(&path).unwrap());
    assert_eq!((w, h), (3, 2));
    // Bottom picture row is grid row 0.
    assert_eq!(&pixels[9..18], &[255, 255, 255, 0, 0, 0, 205, 205, 205]);
}

#[test]
fn provenance_colours_each_cell_by_its_source() {
    let g = GridGeometry::new(Pose2::default(), 0.05, 3, 1).unwrap();
    let mut k = KnowledgeMap::new(g, Thresholds::default());
    let own = k.add_source("carrier");
    let west = k.add_source("west");
    k.merge(own, &OccupancyGrid::from_data(g, vec![0, -1, -1]).unwrap())
        .unwrap();
    k.merge(
        west,
        &OccupancyGrid::from_data(g, vec![-1, 100, -1]).unwrap(),
    )
    .unwrap();
    let mut image = render::provenance(&k);
    let [own_colour, west_colour] = [image.pixel(0, 0).unwrap(), image.pixel(1, 0).unwrap()];
    assert_ne!(own_colour, west_colour);
    assert_eq!(image.pixel(2, 0), Some(UNKNOWN_GREY));
    // Free cells are lighter than the source colour, occupied darker.
    assert!(own_colour
        .iter()
        .zip(SOURCE_PALETTE[0])
        .all(|(p, s)| *p >= s));
    assert!(west_colour
        .iter()
        .zip(SOURCE_PALETTE[1])
        .all(|(p, s)| *p <= s));
    render::outline(
        &mut image,
        &Region::from_cells(g, [Cell::new(2, 0)]).unwrap(),
        [255, 0, 0],
    )
    .unwrap();
    assert_eq!(image.pixel(2, 0), Some([255, 0, 0]));
    let (w, h, _) = decode(&image.scaled(4).unwrap().encode_png().unwrap());
    assert_eq!((w, h), (12, 4));
}

#[test]
fn stage_heat_map_with_legend() {
    let g = GridGeometry::new(Pose2::default(), 0.05, 30, 20).unwrap();
    let never = u32::MAX;
    let stages: Vec<u32> = (0..600)
        .map(|i| if i % 30 < 25 { (i % 30) as u32 } else { never })
        .collect();
    let image = render::stage_heat_map(&g, &stages, never, 2).unwrap();
    assert_eq!(image.width(), 60);
    assert!(image.height() > 40, "a legend below the map");
    assert_eq!(image.pixel(59, 39), Some(NEVER_COLOUR));
    assert_ne!(image.pixel(0, 0), image.pixel(40, 0));
    let (w, h, _) = decode(&image.encode_png().unwrap());
    assert_eq!((w as usize, h as usize), (image.width(), image.height()));
    // A wrong-length stage array is refused, naming it.
    let message = render::stage_heat_map(&g, &stages[..10], never, 1)
        .unwrap_err()
        .to_string();
    assert!(message.contains("stages"), "{message}");
}

#[test]
fn a_png_that_cannot_be_written_names_the_file() {
    let g = GridGeometry::new(Pose2::default(), 0.05, 2, 2).unwrap();
    let message = render::grey(&OccupancyGrid::free(g))
        .write_png("/nonexistent-dir/map.png")
        .unwrap_err()
        .to_string();
    assert!(message.contains("/nonexistent-dir/map.png"), "{message}");
}
