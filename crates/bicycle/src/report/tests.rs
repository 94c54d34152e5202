//! Numbers in their shortest exact form, non-finite numbers refused in every format, `None` as
//! `null` and `none`, CSV quoting.

use super::*;

#[derive(serde::Serialize)]
struct Example {
    speeds: Vec<f64>,
    weave: Option<f64>,
    udot: Named<f64>,
}

impl Report for Example {
    fn command(&self) -> &'static str {
        "example"
    }
    fn table(&self) -> Table {
        let mut t = Table::new(&["speed", "weave"]);
        for &v in &self.speeds {
            t.row(vec![v.into(), self.weave.into()]);
        }
        t
    }
    fn describe(&self, path: &[Key]) -> Option<String> {
        match path {
            [Key::Field("speeds"), Key::Index(k)] => Some(format!("speed {}", k + 1)),
            _ => None,
        }
    }
}

fn example(speeds: Vec<f64>, udot: f64) -> Example {
    Example { speeds, weave: None, udot: Named(vec![("u4".into(), udot)]) }
}

#[test]
fn numbers_print_in_their_shortest_exact_form() {
    let cases = [
        (0.3, "0.3"),
        (0.1 + 0.2, "0.30000000000000004"),
        (1.0, "1"),
        (-0.0, "0"),
        (1e200, "1e200"),
        (2.5e-8, "2.5e-8"),
        (123456.75, "123456.75"),
        (1e16, "1e16"),
    ];
    for (x, text) in cases {
        assert_eq!(number(x), text);
        assert_eq!(number(x).parse::<f64>().unwrap(), x, "{text} reads back");
    }
}

#[test]
fn a_report_with_a_non_finite_number_is_an_error_in_every_format() {
    for format in [Format::Text, Format::Csv, Format::Json] {
        let err = render(&example(vec![1.0, f64::NAN], 0.0), format).unwrap_err().to_string();
        assert_eq!(err, "example: speed 2 is not finite");
        let err = render(&example(vec![1.0], f64::INFINITY), format).unwrap_err().to_string();
        assert_eq!(err, "example: the number at `udot.u4` is not finite");
    }
}

#[test]
fn none_is_not_a_number_and_prints_as_null_or_none() {
    let report = example(vec![0.3], 1.5);
    let json = render(&report, Format::Json).unwrap();
    assert!(json.contains("\"weave\": null") && json.contains("\"u4\": 1.5"), "{json}");
    assert_eq!(render(&report, Format::Csv).unwrap(), "speed,weave\n0.3,none\n");
    assert_eq!(render(&report, Format::Text).unwrap(), "speed  weave\n0.3    none\n");
}

#[test]
fn csv_quotes_fields_that_need_it() {
    let mut t = Table::new(&["name", "doc"]);
    t.row(vec!["q4".into(), "roll, the \"lean\"".into()]);
    assert_eq!(csv("t", &t).unwrap(), "name,doc\nq4,\"roll, the \"\"lean\"\"\"\n");
}

#[test]
fn a_non_finite_cell_names_its_column_and_row() {
    let mut t = Table::new(&["speed", "re1"]);
    t.row(vec![2.0.into(), f64::NAN.into()]);
    assert_eq!(csv("eig", &t).unwrap_err().to_string(), "eig: `re1` at speed 2 is not finite");
}
