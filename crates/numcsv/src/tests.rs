use super::*;

const LEAD: &[&str] = &["acce_merge", "remaining_distance", "gap_lead"];

fn reader(text: &str, wanted: &[&str]) -> Result<NumericCsv<&'static [u8]>, CsvError> {
    let bytes: &'static [u8] = Box::leak(text.as_bytes().to_vec().into_boxed_slice());
    NumericCsv::new("rows.csv", bytes, wanted)
}

fn rows(text: &str, wanted: &[&str]) -> Result<Vec<(u64, Vec<f64>)>, CsvError> {
    let mut r = reader(text, wanted)?;
    let mut record = ByteRecord::new();
    let mut values = vec![0.0; wanted.len()];
    let mut out = Vec::new();
    while let Some(line) = r.read_row(&mut record, &mut values)? {
        out.push((line, values.clone()));
    }
    Ok(out)
}

#[test]
fn wanted_columns_in_wanted_order_with_lines() {
    // Two rows of tests/vectors/merge_lead.csv (columns reordered by the reader).
    let text = "vehicle_id,speed_merge,acce_merge,speed_lead,acce_lead,gap_lead,remaining_distance\n\
                210,9.73314,0.6442,4.56989,-0.0137,8.30289,59.5563\n\
                210,9.23505,0.15374,4.38499,0.21097,2.83914,49.17521\n";
    let got = rows(text, LEAD).unwrap();
    assert_eq!(
        got,
        vec![
            (2, vec![0.6442, 59.5563, 8.30289]),
            (3, vec![0.15374, 49.17521, 2.83914]),
        ]
    );
}

#[test]
fn header_names_and_cells_are_trimmed() {
    let got = rows(
        " gap_lead , remaining_distance,acce_merge\n 1.5 ,2, -3e-1\n",
        LEAD,
    )
    .unwrap();
    assert_eq!(got, vec![(2, vec![-0.3, 2.0, 1.5])]);
}

#[test]
fn missing_column_names_it_and_the_header() {
    let e = rows("acce_merge,gap_lead\n1,2\n", LEAD).err().unwrap();
    assert_eq!(
        e.to_string(),
        "rows.csv:1: missing column `remaining_distance` (the header has: acce_merge, gap_lead)"
    );
    assert!(!e.is_io());
}

#[test]
fn empty_input_misses_the_first_column() {
    let e = rows("", LEAD).err().unwrap();
    assert_eq!(
        e.to_string(),
        "rows.csv:1: missing column `acce_merge` (the header has: )"
    );
}

#[test]
fn unparsable_cell_names_line_and_column() {
    let text = "acce_merge,remaining_distance,gap_lead\n1,2,3\n1,x2,3\n";
    let e = rows(text, LEAD).err().unwrap();
    assert_eq!(
        e.to_string(),
        "rows.csv:3: column `remaining_distance`: cannot parse `x2` as a number"
    );
}

#[test]
fn non_finite_cells_are_rejected() {
    for (cell, shown) in [
        ("inf", "inf"),
        ("-inf", "-inf"),
        ("nan", "NaN"),
        ("1e999", "inf"),
    ] {
        let text = format!("acce_merge,remaining_distance,gap_lead\n1,2,{cell}\n");
        let e = rows(&text, LEAD).err().unwrap();
        assert_eq!(
            e.to_string(),
            format!("rows.csv:2: column `gap_lead`: value {shown} is not finite")
        );
    }
}

#[test]
fn invalid_utf8_cell_is_not_a_number() {
    let mut r = NumericCsv::new(
        "rows.csv",
        &b"acce_merge,remaining_distance,gap_lead\n1,2,\xff\n"[..],
        LEAD,
    )
    .unwrap();
    let mut rec = ByteRecord::new();
    let e = r.read_row(&mut rec, &mut [0.0; 3]).err().unwrap();
    assert_eq!(
        e.to_string(),
        "rows.csv:2: column `gap_lead`: cannot parse `\u{fffd}` as a number"
    );
}

#[test]
fn short_row_is_an_error_naming_its_line() {
    let text = "acce_merge,remaining_distance,gap_lead\n1,2,3\n7,8,9\n4,5\n";
    let e = rows(text, LEAD).err().unwrap();
    assert_eq!(
        e.to_string(),
        "rows.csv:4: row has 2 fields, the header has 3"
    );
}

#[test]
fn quoted_cells_spanning_lines_keep_the_record_lines() {
    let text = "note,acce_merge,remaining_distance,gap_lead\n\"a,\nb\",1,2,3\nc,4,5,6\n";
    let got = rows(text, LEAD).unwrap();
    assert_eq!(
        got,
        vec![(2, vec![1.0, 2.0, 3.0]), (4, vec![4.0, 5.0, 6.0])]
    );
    let r = reader(text, LEAD).unwrap();
    assert_eq!(
        r.columns(),
        ["note", "acce_merge", "remaining_distance", "gap_lead"]
    );
    assert_eq!(r.header().len(), 4);
}

#[test]
fn read_failure_is_an_io_error() {
    struct Failing;
    impl Read for Failing {
        fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("disk gone"))
        }
    }
    let e = NumericCsv::new("rows.csv", Failing, LEAD).err().unwrap();
    assert!(e.is_io());
    assert!(e.to_string().starts_with("rows.csv"), "{e}");
}
