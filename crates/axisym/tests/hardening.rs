//! Issue 22 ("Hardening"), the core's cases, one test each by name.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use axisym::{presets, robot_file, LinkField, ModelError};

#[test]
fn a_1e300_is_named_out_of_range_on_its_arm() {
    let text = robot_file::to_toml(&presets::spec("tau-triangular").unwrap());
    // the first link of arm 3
    let arm3 = text.match_indices("[[arm]]").nth(2).unwrap().0;
    let at = arm3 + text[arm3..].find("a = ").unwrap();
    let end = at + text[at..].find('\n').unwrap();
    let bad = format!("{}a = 1e300{}", &text[..at], &text[end..]);
    let err = robot_file::parse(&bad).unwrap_err();
    assert_eq!(err.field, "arm[3].link[1].a");
    assert_eq!(err.line, text[..at].matches('\n').count() + 1);
    assert_eq!(
        err.model,
        Some(ModelError::OutOfRange {
            arm: 3,
            link: 1,
            field: LinkField::A,
            value: 1e300
        })
    );
    assert!(err.message.contains("`a` = 1e300: out of range"), "{err}");
    // every length field, either sign, just past the bound
    for field in ["h", "l", "p"] {
        let mut spec = presets::spec("tau-triangular").unwrap();
        let link = &mut spec.arms[2].links[0];
        match field {
            "h" => link.h = -2e6,
            "l" => link.l = 2e6,
            _ => link.p[2] = 2e6,
        }
        let err = axisym::Manipulator::new(spec).unwrap_err();
        assert!(
            matches!(
                err,
                ModelError::OutOfRange {
                    arm: 3,
                    link: 1,
                    ..
                }
            ),
            "{field}: {err}"
        );
    }
}
