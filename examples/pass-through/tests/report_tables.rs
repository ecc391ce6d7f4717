//! Tables 2 and 3 of the report, every row, recomputed by product update on the domain built
//! with the del-core API.

use pass_through::tables::{table_2, table_3};

fn rows(table: &del_core::KnowledgeTable) -> Vec<(String, usize, usize, Vec<String>)> {
    table
        .rows()
        .iter()
        .map(|r| {
            (
                r.after.clone(),
                r.worlds,
                r.designated,
                r.values
                    .iter()
                    .map(|v| del_core::table::format_values(v))
                    .collect(),
            )
        })
        .collect()
}

fn expect(
    after: &str,
    w: usize,
    wd: usize,
    cols: [&str; 4],
) -> (String, usize, usize, Vec<String>) {
    (
        after.to_owned(),
        w,
        wd,
        cols.iter().map(|c| (*c).to_owned()).collect(),
    )
}

// The rows are laid out as the report prints them.
#[rustfmt::skip]
#[test]
fn table_2_is_reproduced_exactly() {
    let table = table_2().unwrap();
    assert_eq!(table.headers(), ["west", "east", "carrier", "D{west,east}"]);
    let all = "{t1, t2, t3}";
    assert_eq!(
        rows(&table),
        vec![
            expect("initial", 3, 3, [all, all, all, all]),
            expect("survey_east_t3 → e-shut", 3, 2, [all, "{t1, t2}", all, "{t1, t2}"]),
            expect("share-shut_east_carrier_t3", 3, 2, [all, "{t1, t2}", "{t1, t2}", "{t1, t2}"]),
            expect("survey_west_t1 → e-shut", 3, 1, ["{t2, t3}", "{t1, t2}", "{t1, t2}", "{t2}"]),
            expect("share-shut_west_carrier_t1", 3, 1, ["{t2, t3}", "{t1, t2}", "{t2}", "{t2}"]),
            expect("cross_carrier_t2", 1, 1, ["{t2}", "{t2}", "{t2}", "{t2}"]),
        ]
    );
}

#[rustfmt::skip]
#[test]
fn table_3_is_reproduced_exactly() {
    let table = table_3().unwrap();
    let all = "{t1, t2, t3}";
    assert_eq!(
        rows(&table),
        vec![
            expect("initial", 3, 3, [all, all, all, all]),
            expect("survey_east_t3 → e-shut", 3, 2, [all, "{t1, t2}", all, "{t1, t2}"]),
            expect("share-shut_east_west_t3", 5, 2, ["{t1, t2}", "{t1, t2}", all, "{t1, t2}"]),
            expect("share-shut_west_carrier_t3", 7, 2, ["{t1, t2}", "{t1, t2}", "∅", "∅"]),
            expect("cross_carrier_t1", 2, 2, ["{t1, t2}", "∅", "∅", "∅"]),
        ]
    );
}
