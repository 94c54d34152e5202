use super::*;
use crate::progress::Silent;

fn spec(design: Design, results: Vec<Quantity>) -> StudySpec {
    StudySpec {
        model: "whipple".into(),
        params: "rigid".into(),
        set: Vec::new(),
        design,
        results,
        max_speed: 10.0,
    }
}

#[test]
fn a_grid_varies_the_last_name_fastest() {
    let study = Study::new(spec(
        Design::Grid(vec![("rf".into(), vec![0.3, 0.35]), ("g".into(), vec![9.0, 9.5, 10.0])]),
        vec![Quantity::CriticalSpeeds],
    ))
    .unwrap();
    assert_eq!(study.len(), 6);
    assert_eq!(study.columns()[..3], ["row", "rf", "g"]);
    let rows = study.rows(0..6, &Silent);
    assert_eq!(rows[4][1..3], [Value::Number(0.35), Value::Number(9.5)]);
    // Each row is the system with those values, as `sweep --vary` sets them (`g` is also a
    // benchmark quantity): its weave speed is that system's.
    let base = System::new("whipple", "rigid", &[]).unwrap();
    let system = base.with_values(&[("rf".into(), 0.35), ("g".into(), 9.5)]).unwrap();
    let weave = modes::critical_speeds(&system, 10.0).unwrap().weave.unwrap();
    assert_eq!(rows[4][3], Value::Number(weave));
    assert_eq!(rows[4].last(), Some(&Value::Missing));
}

#[test]
fn rows_depend_on_their_index_alone() {
    let study = Study::new(spec(
        Design::Samples {
            count: 40,
            seed: 11,
            distributions: vec![("g".into(), Distribution::Uniform { low: 9.7, high: 9.9 })],
        },
        vec![Quantity::CriticalSpeeds, Quantity::Eigenvalues(5.0)],
    ))
    .unwrap();
    let all = study.rows(0..40, &Silent);
    let tail = study.rows(25..40, &Silent);
    assert_eq!(all[25..], tail[..]);
    assert_eq!(study.row(7), all[7]);
    assert!(study.columns().contains(&"re4_at_5".to_string()));
    let g = study.columns().iter().position(|c| c == "g").unwrap();
    assert!(all.iter().all(|r| matches!(r[g], Value::Number(x) if (9.7..9.9).contains(&x))));
}

#[test]
fn a_set_that_fails_is_a_row_with_its_sentence() {
    let study = Study::new(StudySpec {
        params: String::new(),
        ..spec(
            Design::Sets(vec!["rigid+jason".into(), "stratos+jason".into()]),
            vec![Quantity::CriticalSpeeds],
        )
    })
    .unwrap();
    let rows = study.rows(0..2, &Silent);
    assert_eq!(rows[0].last(), Some(&Value::Missing));
    match rows[1].last() {
        Some(Value::Text(t)) => assert!(t.contains("cannot reach the grips"), "{t}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(every_builtin_pair().len(), 91);
}
