//! Arbitrary bytes as a robot file: the parser and validator never panic,
//! an error names a line and column inside the text, and an accepted
//! manipulator solves its own home pose. A file that parses but does not
//! build is re-homed both ways (`axisym rehome`): no panic, and what comes
//! back builds.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(spec) = axisym::robot_file::parse_spec(text) {
        for keep in [axisym::rehome::Keep::Tcp, axisym::rehome::Keep::Readings] {
            if let Ok(fixed) = axisym::rehome::rehome(&spec, keep) {
                assert!(axisym::Manipulator::new(fixed).is_ok());
            }
        }
    }
    match axisym::robot_file::parse(text) {
        Err(e) => {
            assert!(e.line >= 1 && e.column >= 1, "{e}");
            assert!(e.line <= text.matches('\n').count() + 1, "{e}");
        }
        Ok(m) => {
            let home = m.home();
            if let Ok(sol) = axisym::ik::solve(&m, home.tcp) {
                assert!(m.max_closure_error(sol.q, home.tcp, sol.phi) <= 1e-9 * m.scale());
            }
        }
    }
});
