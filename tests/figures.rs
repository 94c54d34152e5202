//! `bicycle figures`: every drawable figure of the chapter, with its data, the same bytes every run.

use bicycle::figures::{figures, write_figures, NOT_DRAWN};

#[test]
fn figures_are_written_with_their_data_and_an_index() {
    let dir = std::env::temp_dir().join(format!("bicycle-figures-{}", std::process::id()));
    let written = write_figures(&dir).unwrap();
    let names: Vec<&str> = figures().unwrap().iter().map(|f| f.name).collect();
    assert_eq!(names.len(), 9);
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
