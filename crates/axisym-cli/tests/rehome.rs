//! `axisym rehome`: an edited robot file solved closed again, and home
//! given by the arms' readings (issue 22, item 2).
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use assert_cmd::Command;

const BIN: &str = env!("CARGO_BIN_EXE_axisym");
const RADIAL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/radial-sweep.csv"
);

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN).args(args).output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// tau-triangular's robot file with the coupled arm's third link 1 mm longer.
fn edited(dir: &std::path::Path) -> std::path::PathBuf {
    let (_, text, _) = run(&["presets", "tau-triangular"]);
    let third = text.match_indices("[[arm.link]]").nth(2).unwrap().0;
    let at = third + text[third..].find("l = ").unwrap();
    let end = at + text[at..].find('\n').unwrap();
    let l: f64 = text[at + 4..end].parse().unwrap();
    let text = format!("{}l = {:?}{}", &text[..at], l + 1e-3, &text[end..]);
    let path = dir.join("edited.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_coupled_link_one_mm_longer_is_rehomed_by_the_command() {
    let dir = tempfile::tempdir().unwrap();
    let path = edited(dir.path());
    let file = path.to_str().unwrap();
    let (code, _, err) = run(&["ik", "--robot", file, RADIAL]);
    assert_eq!(code, 2);
    assert!(
        err.contains("edited.toml`, line 20, column 1: arm[1].link[3]: home does not close"),
        "{err}"
    );
    for keep in ["tcp", "readings"] {
        let out = dir.path().join(format!("closed-{keep}.toml"));
        let (code, stdout, err) =
            run(&["rehome", file, "--keep", keep, "-o", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        assert!(stdout.is_empty());
        assert!(
            err.starts_with("rehome: tcp [1.200000, 0.000000, 0.000000] -> "),
            "{err}"
        );
        let text = std::fs::read_to_string(&out).unwrap();
        assert_eq!(text.contains("\nq = ["), keep == "readings", "{text}");
        let (code, stdout, err) = run(&["ik", "--robot", out.to_str().unwrap(), RADIAL]);
        assert_eq!(code, 0, "{err}");
        assert_eq!(stdout.lines().count(), 152);
    }
    // to standard output by default
    let (code, stdout, _) = run(&["rehome", file]);
    assert_eq!(code, 0);
    assert!(stdout.starts_with("name = \"tau-triangular\""));
}

#[test]
fn rehome_errors_name_the_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    let (_, text, _) = run(&["presets", "tau-triangular"]);
    std::fs::write(&path, text.replacen("a = 1.0", "a = -1.0", 1)).unwrap();
    let (code, _, err) = run(&["rehome", path.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: robot file `"), "{err}");
    assert!(err.contains("arm[1].link[1].a"), "{err}");
    let (code, _, err) = run(&["rehome", "no-such-file.toml"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("cannot read robot file `no-such-file.toml`"),
        "{err}"
    );
}
