//! `bicycle figures`: every drawable figure of the chapter, with its data, the same bytes every run.

use bicycle::figures::{figures, write_figures, NOT_DRAWN};

#[test]
fn figures_are_written_with_their_data_and_an_index() {
    let dir = std::env::temp_dir().join(format!("bicycle-figures-{}", std::process::id()));
    let written = write_figures(&dir).unwrap();
    let names: Vec<&str> = figures().unwrap().iter().map(|f| f.name).collect();
    // 4.1, 4.2, 4.4-4.16 and 4.18-4.21: every figure but the diagrams (4.3, 4.17) and 4.22's data.
    let numbers: Vec<&str> = names.iter().map(|n| &n[4..8]).collect();
    let expected = [
        "4-01", "4-02", "4-04", "4-05", "4-06", "4-07", "4-08", "4-09", "4-10", "4-11", "4-12", "4-13",
        "4-14", "4-15", "4-16", "4-18", "4-19", "4-20", "4-21",
    ];
    assert_eq!(numbers, expected);
    for name in &names {
        for ext in ["svg", "csv"] {
            let path = dir.join(format!("{name}.{ext}"));
            assert!(written.contains(&path.display().to_string()), "{} written", path.display());
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(text.len() > 200, "{} has content", path.display());
            assert!(
                !text.contains("NaN") && !text.contains("inf"),
                "{} has only finite numbers",
                path.display()
            );
        }
    }
    let index = std::fs::read_to_string(dir.join("README.md")).unwrap();
    for (figure, _) in NOT_DRAWN {
        assert!(index.contains(figure), "the index says figure {figure} is not drawn");
    }
    // Deterministic: a second run writes the same bytes.
    let first: Vec<String> = written.iter().map(|p| std::fs::read_to_string(p).unwrap()).collect();
    write_figures(&dir).unwrap();
    let second: Vec<String> = written.iter().map(|p| std::fs::read_to_string(p).unwrap()).collect();
    assert!(first == second, "figures differ between runs");
    std::fs::remove_dir_all(&dir).unwrap();
}
