//! What the command-line tests share.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use assert_cmd::Command;

/// Runs `axisym ARGS` with `stdin`; returns (exit code, stdout, stderr).
pub fn run(args: &[&str], stdin: impl AsRef<[u8]>) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_axisym"))
        .args(args)
        .write_stdin(stdin.as_ref().to_vec())
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}
