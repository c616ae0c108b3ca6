//! Arbitrary bytes as a CSV path (read as the command line reads it: a
//! header, strict field counts, ASCII-trimmed numbers), every row solved on
//! `tau-triangular`: no panic, every `Ok` finite and closing. The command
//! line binary itself is fuzzed by crates/axisym-cli/tests/streams.rs.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn robot() -> &'static axisym::Manipulator {
    static M: OnceLock<axisym::Manipulator> = OnceLock::new();
    M.get_or_init(|| axisym::presets::get("tau-triangular").expect("preset"))
}

fn number(field: &[u8]) -> f64 {
    std::str::from_utf8(field.trim_ascii())
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::NAN)
}

fuzz_target!(|data: &[u8]| {
    let m = robot();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(data);
    let Ok(header) = reader.byte_headers().cloned() else {
        return;
    };
    let column = |name: &str| header.iter().position(|h| h.trim_ascii() == name.as_bytes());
    let (Some(x), Some(y), Some(z)) = (column("x"), column("y"), column("z")) else {
        return;
    };
    let mut path = axisym::ik::PathIk::new(m);
    for record in reader.byte_records() {
        let Ok(record) = record else { return };
        let tcp = [x, y, z].map(|i| record.get(i).map_or(f64::NAN, number));
        for result in [axisym::ik::solve(m, tcp), path.solve(tcp)] {
            if let Ok(sol) = result {
                assert!(sol.q.iter().all(|v| v.is_finite()) && sol.phi.is_finite());
                assert!(m.max_closure_error(sol.q, tcp, sol.phi) <= 1e-9 * m.scale());
            }
        }
    }
});
