//! The committed header `include/axisym.h` is what cbindgen generates from
//! the source. Regenerate it with
//! `AXISYM_BLESS=1 cargo test -p axisym-ffi --test header`.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use std::path::Path;

#[test]
fn header_is_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .unwrap()
        .write(&mut generated);
    let path = dir.join("include/axisym.h");
    if std::env::var_os("AXISYM_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/axisym.h is not what cbindgen generates from src/lib.rs; \
         regenerate it: AXISYM_BLESS=1 cargo test -p axisym-ffi --test header"
    );
}
