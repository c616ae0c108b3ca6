//! The README's and the guide's `console` examples, run with the binary they
//! describe (trycmd) and their printed output compared, so that an example
//! cannot drift from the binary. They run in a scratch folder holding a copy
//! of `examples/`, so the files they write go nowhere else.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use std::path::{Path, PathBuf};

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

#[test]
fn readme_and_guide_examples_run() {
    let root: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap();
    let work = tempfile::tempdir().unwrap();
    copy_dir(&root.join("examples"), &work.path().join("examples"));
    // the only test of this binary: nothing else depends on the folder
    std::env::set_current_dir(work.path()).unwrap();
    let cases = trycmd::TestCases::new();
    cases.register_bin("axisym", Path::new(env!("CARGO_BIN_EXE_axisym")));
    cases.case(root.join("README.md"));
    let mut chapters: Vec<PathBuf> = std::fs::read_dir(root.join("docs/guide"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    chapters.sort();
    assert!(chapters.len() >= 7, "{chapters:?}");
    for chapter in chapters {
        cases.case(chapter);
    }
    cases.run();
}
