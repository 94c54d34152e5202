//! `bicycle study` (issue 26, item 3): resumable, the same table whatever the core count, and its
//! Parquet the same numbers as its CSV.

use bicycle::progress::Silent;
use bicycle::study::{parse_csv_row, run, Design, Quantity, Study, StudySpec, Value};

fn samples(count: usize) -> Study {
    Study::new(StudySpec {
        model: "whipple".into(),
        params: "rigid".into(),
        set: Vec::new(),
        design: Design::Samples { count, seed: 5, distributions: Vec::new() },
        results: vec![Quantity::CriticalSpeeds, Quantity::Eigenvalues(4.0)],
        max_speed: 10.0,
    })
    .unwrap()
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("bicycle-study-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A run stopped part way (its file cut mid-line) and resumed writes the same bytes as one run,
/// and so do one core and three.
#[test]
fn a_resumed_run_and_any_core_count_give_the_same_table() {
    let dir = scratch("resume");
    let study = samples(300);
    let whole = dir.join("whole.csv");
    let report = run(&study, &whole, false, &Silent).unwrap();
    assert_eq!((report.rows, report.resumed, report.failed), (300, 0, 0));
    let bytes = std::fs::read(&whole).unwrap();
    // Cut after 120 rows and part of the next.
    let cut = bytes.iter().enumerate().filter(|(_, b)| **b == b'\n').nth(120).unwrap().0 + 1 + 10;
    let resumed = dir.join("resumed.csv");
    std::fs::write(&resumed, &bytes[..cut]).unwrap();
    let report = run(&study, &resumed, true, &Silent).unwrap();
    assert_eq!(report.resumed, 120);
    assert_eq!(std::fs::read(&resumed).unwrap(), bytes);
    let one = dir.join("one.csv");
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| run(&study, &one, false, &Silent))
        .unwrap();
    assert_eq!(std::fs::read(&one).unwrap(), bytes);
    // Another study's file is not resumed into.
    let other =
        Study::new(StudySpec { results: vec![Quantity::CriticalSpeeds], ..study.spec().clone() }).unwrap();
    let err = run(&other, &whole, true, &Silent).unwrap_err().to_string();
    assert!(err.contains("another study's table"), "{err}");
    std::fs::remove_dir_all(dir).unwrap();
}

/// The Parquet file holds the CSV's numbers, bit for bit, its missing values as nulls.
#[test]
fn parquet_holds_the_same_numbers_as_csv() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let dir = scratch("parquet");
    let study = samples(50);
    run(&study, &dir.join("t.csv"), false, &Silent).unwrap();
    run(&study, &dir.join("t.parquet"), false, &Silent).unwrap();
    assert!(!dir.join("t.parquet.partial.csv").exists());
    let csv = std::fs::read_to_string(dir.join("t.csv")).unwrap();
    let expected: Vec<Vec<Value>> = csv.lines().skip(1).map(parse_csv_row).collect();
    let reader = SerializedFileReader::new(std::fs::File::open(dir.join("t.parquet")).unwrap()).unwrap();
    let names: Vec<String> = reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    assert_eq!(names, study.columns());
    let mut count = 0;
    for (row, want) in reader.get_row_iter(None).unwrap().zip(&expected) {
        let row = row.unwrap();
        for ((_, field), want) in row.get_column_iter().zip(want) {
            match (field, want) {
                (Field::Long(i), Value::Number(x)) => assert_eq!(*i as f64, *x),
                (Field::Double(y), Value::Number(x)) => assert_eq!(y.to_bits(), x.to_bits()),
                (Field::Null, Value::Missing) => {}
                (got, want) => panic!("{got:?} where the CSV has {want:?}"),
            }
        }
        count += 1;
    }
    assert_eq!(count, 50);
    // A Parquet run stopped after 20 rows resumes from its partial CSV: the same rows.
    let lines: Vec<&str> = csv.lines().take(21).collect();
    std::fs::write(dir.join("r.parquet.partial.csv"), lines.join("\n") + "\n").unwrap();
    let report = run(&study, &dir.join("r.parquet"), true, &Silent).unwrap();
    assert_eq!(report.resumed, 20);
    let rows = |file: &str| -> Vec<String> {
        let reader = SerializedFileReader::new(std::fs::File::open(dir.join(file)).unwrap()).unwrap();
        reader.get_row_iter(None).unwrap().map(|r| r.unwrap().to_string()).collect()
    };
    assert_eq!(rows("r.parquet"), rows("t.parquet"));
    std::fs::remove_dir_all(dir).unwrap();
}
