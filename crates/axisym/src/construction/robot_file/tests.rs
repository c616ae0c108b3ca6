//! The robot file's unit tests.

use super::*;
use crate::model::drives::Drives;
use crate::model::mass::MassModel;
use crate::model::spec::Limits;

fn preset_text() -> String {
    to_toml(&crate::construction::presets::spec("tau-triangular").unwrap())
}

#[test]
fn missing_field_names_line_and_field() {
    let text = preset_text().replacen("h = 0.0\n", "", 1);
    let err = parse(&text).unwrap_err();
    assert!(err.message.contains("missing field `h`"), "{err}");
    assert!(err.line > 1);
}

#[test]
fn negative_length_points_at_the_field() {
    let text = preset_text();
    let bad = text.replacen("l = ", "l = -", 1);
    let err = parse(&bad).unwrap_err();
    assert_eq!(err.field, "arm[1].link[1].l");
    let line_of_l = text.lines().position(|l| l.starts_with("l = ")).unwrap() + 1;
    assert_eq!(err.line, line_of_l);
    assert!(matches!(
        err.model,
        Some(ModelError::NonPositive {
            arm: 1,
            link: 1,
            ..
        })
    ));
}

#[test]
fn four_arms_rejected() {
    let mut spec = crate::construction::presets::spec("tau-triangular").unwrap();
    spec.arms.push(spec.arms[2].clone());
    let err = parse(&to_toml(&spec)).unwrap_err();
    assert!(
        matches!(err.model, Some(ModelError::ArmCount { found: 4 })),
        "{err}"
    );
}

#[test]
fn no_parallelogram_rejected() {
    let mut spec = crate::construction::presets::spec("symmetric-parallel").unwrap();
    // break both parallelograms: shift one platform joint of each sideways
    spec.arms[0].links[1].p[0] += 0.05;
    spec.arms[1].links[1].p[0] += 0.05;
    let err = parse(&to_toml(&spec)).unwrap_err();
    assert!(
        matches!(err.model, Some(ModelError::ConstraintCount { .. })),
        "{err}"
    );
}

#[test]
fn home_that_does_not_close_says_by_how_much() {
    // The arms adapt their angles to (tcp, yaw); only the coupled arm's
    // second link can fail to close.
    let mut spec = crate::construction::presets::spec("tau-triangular").unwrap();
    spec.arms[0].links[2].l += 0.01;
    let err = parse(&to_toml(&spec)).unwrap_err();
    match &err.model {
        Some(ModelError::HomeDoesNotClose {
            arm: 1,
            link: 3,
            by,
        }) => {
            assert!((by - 0.01).abs() < 1e-9, "{by}")
        }
        other => panic!("{other:?} {err}"),
    }
    assert_eq!(err.field, "arm[1].link[3]");
}

#[test]
fn unknown_field_rejected() {
    let text = preset_text().replacen("h = 0.0\n", "h = 0.0\nheight = 1.0\n", 1);
    let err = parse(&text).unwrap_err();
    assert!(err.message.contains("unknown field `height`"), "{err}");
}

#[test]
#[allow(clippy::float_cmp)] // the values round-trip exactly
fn drives_and_mass_round_trip_and_bad_entries_point_at_the_field() {
    let mut spec = crate::construction::presets::spec("tau-triangular").unwrap();
    spec.drives = Drives {
        velocity: Some([3.0, 3.5, 4.0]),
        acceleration: Some([30.0, 30.0, 30.0]),
        jerk: None,
        torque: Some([40.0, 40.0, 40.0]),
        position: Some([[-1.0, 1.0], [-2.0, 0.5], [-3.0, 3.0]]),
    };
    spec.mass = Some(MassModel {
        arm_inertia: [0.1, 0.2, 0.3],
        link_mass: alloc::vec![0.4],
        platform_mass: 2.0,
        platform_com: [0.0, 0.01, -0.02],
        platform_inertia_z: 0.01,
        payload: 0.5,
        ..MassModel::default()
    });
    let text = to_toml(&spec);
    assert!(
        text.contains("[drives]\nvelocity = [3.0, 3.5, 4.0]\n"),
        "{text}"
    );
    assert_eq!(parse_spec(&text).unwrap(), spec);
    let m = parse(&text).unwrap();
    assert_eq!(m.spec().drives, spec.drives);
    assert_eq!(m.spec().mass, spec.mass);

    let line_of =
        |text: &str, start: &str| text.lines().position(|l| l.starts_with(start)).unwrap() + 1;
    let bad = text.replace("torque = [40.0, 40.0, 40.0]", "torque = [40.0, -1.0, 40.0]");
    let err = parse(&bad).unwrap_err();
    assert_eq!(err.field, "drives.torque");
    assert_eq!(err.line, line_of(&bad, "torque"));
    assert!(err.message.contains("arm 2"), "{err}");
    let bad = text.replace("velocity = [3.0, 3.5, 4.0]", "velocity = [nan, 3.5, 4.0]");
    assert_eq!(parse(&bad).unwrap_err().field, "drives.velocity");
    let bad = text.replace("velocity = [3.0, 3.5, 4.0]", "velocity = [3.0, 3.5]");
    assert!(parse(&bad).is_err());
    assert!(
        text.contains("position = [[-1.0, 1.0], [-2.0, 0.5], [-3.0, 3.0]]\n"),
        "{text}"
    );
    for (range, arm) in [("[0.5, -2.0]", 2), ("[-2.0, nan]", 2), ("[-2.0, 1e9]", 2)] {
        let bad = text.replace("[-2.0, 0.5]", range);
        let err = parse(&bad).unwrap_err();
        assert_eq!(
            err.field,
            format!("drives.position[{arm}]"),
            "{range}: {err}"
        );
        assert_eq!(err.line, line_of(&bad, "position"));
        assert!(err.message.contains("min < max"), "{err}");
    }
    let bad = text.replace("[-2.0, 0.5]", "[-2.0]");
    assert!(parse(&bad).is_err(), "a range of one number");

    let bad = text.replace("payload = 0.5", "payload = -0.5");
    let err = parse(&bad).unwrap_err();
    assert_eq!(err.field, "mass.payload");
    assert_eq!(err.line, line_of(&bad, "payload"));
    let bad = text.replace(
        "arm_inertia = [0.1, 0.2, 0.3]",
        "arm_inertia = [0.1, inf, 0.3]",
    );
    let err = parse(&bad).unwrap_err();
    assert_eq!(err.field, "mass.arm_inertia[2]");
    let bad = text.replace("link_mass = [0.4]", "link_mass = [0.4, 0.4]");
    let err = parse(&bad).unwrap_err();
    assert_eq!(err.field, "mass.link_mass");
    assert!(err.message.contains("one per link (6)"), "{err}");
    // one number for all links is accepted as written
    let one = text.replace("link_mass = [0.4]", "link_mass = 0.4");
    assert_eq!(parse_spec(&one).unwrap().mass, spec.mass);
    let six = text.replace("link_mass = [0.4]", "link_mass = [1, 2, 3, 4, 5, 6]");
    let sixth = parse(&six)
        .unwrap()
        .spec()
        .mass
        .as_ref()
        .unwrap()
        .link_mass_of(5, 6);
    assert!((sixth - 6.0).abs() < 1e-15, "{sixth}");
    let unknown = text.replace("payload = 0.5", "payload_mass = 0.5");
    assert!(parse(&unknown)
        .unwrap_err()
        .message
        .contains("unknown field"));
}

#[test]
fn limits_round_trip_and_bad_limits_point_at_the_field() {
    let mut spec = crate::construction::presets::spec("tau-triangular").unwrap();
    spec.limits = Limits {
        column_radius: Some(0.25),
        joint_cone: Some(1.5),
    };
    let text = to_toml(&spec);
    assert!(text.contains("[limits]\ncolumn_radius = 0.25\njoint_cone = 1.5\n"));
    assert_eq!(parse_spec(&text).unwrap(), spec);
    assert_eq!(parse(&text).unwrap().spec().limits, spec.limits);

    let bad = text.replace("joint_cone = 1.5", "joint_cone = -1.5");
    let err = parse(&bad).unwrap_err();
    assert_eq!(err.field, "limits.joint_cone");
    let line = bad
        .lines()
        .position(|l| l.starts_with("joint_cone"))
        .unwrap()
        + 1;
    assert_eq!(err.line, line);
    assert!(err.message.contains("(0, π]"), "{err}");

    let bad = text.replace("column_radius = 0.25", "column_radius = -0.1");
    let err = parse(&bad).unwrap_err();
    assert_eq!(err.field, "limits.column_radius");

    let unknown = text.replace("joint_cone = 1.5", "cone = 1.5");
    let err = parse(&unknown).unwrap_err();
    assert!(err.message.contains("unknown field `cone`"), "{err}");
}

#[test]
#[allow(clippy::float_cmp)]
fn offsets_round_trip_and_a_bad_offset_points_at_the_field() {
    let mut spec = crate::construction::presets::spec("tau-triangular").unwrap();
    spec.arms[1].offset = 0.0125;
    let text = to_toml(&spec);
    assert!(text.contains("offset = 0.0125\n"));
    assert_eq!(parse_spec(&text).unwrap(), spec);
    assert_eq!(parse(&text).unwrap().spec().arms[1].offset, 0.0125);
    // zero offsets are not written
    assert!(!preset_text().contains("offset"));

    let bad = text.replace("offset = 0.0125", "offset = nan");
    let err = parse(&bad).unwrap_err();
    assert_eq!(err.field, "arm[2].offset");
    let line = bad.lines().position(|l| l.starts_with("offset")).unwrap() + 1;
    assert_eq!(err.line, line);
    assert!(matches!(
        err.model,
        Some(ModelError::NonFiniteOffset { arm: 2 })
    ));
}

#[test]
#[allow(clippy::needless_range_loop)]
fn an_offset_shifts_the_readings_and_nothing_else() {
    // model angle = reading + offset: the same TCP is reached with
    // readings smaller by the offset, at the same yaw.
    let spec = crate::construction::presets::spec("tau-triangular").unwrap();
    let nominal = Manipulator::new(spec.clone()).unwrap();
    let mut shifted = spec;
    let offsets = [0.01, -0.02, 0.003];
    for (arm, o) in shifted.arms.iter_mut().zip(offsets) {
        arm.offset = o;
    }
    let m = Manipulator::new(shifted).unwrap();
    let tcp = [1.2, 0.3, 0.1];
    let a = crate::ik::solve(&nominal, tcp).unwrap();
    let b = crate::ik::solve(&m, tcp).unwrap();
    for i in 0..3 {
        assert!((b.q[i] - (a.q[i] - offsets[i])).abs() < 1e-12);
    }
    assert!((a.phi - b.phi).abs() < 1e-12);
    let back = crate::fk::solve(&m, b.q, crate::fk::FkSeed::Home).unwrap();
    for k in 0..3 {
        assert!((back.tcp[k] - tcp[k]).abs() < 1e-9);
    }
    for i in 0..3 {
        assert!((m.home().q[i] - (nominal.home().q[i] - offsets[i])).abs() < 1e-12);
    }
}

#[test]
fn integers_are_accepted_as_numbers() {
    let text = preset_text().replacen("h = 0.0\n", "h = 0\n", 1);
    parse(&text).unwrap();
}

#[test]
fn stiffness_round_trips_and_bad_entries_point_at_the_field() {
    use crate::model::stiffness::{ArmBeam, PerArm, StiffnessModel};
    let mut spec = crate::construction::presets::spec("tau-triangular").unwrap();
    let links: usize = spec.arms.iter().map(|a| a.links.len()).sum();
    let mut own = alloc::vec![None; links];
    own[4] = Some(1.0e7);
    spec.stiffness = Some(StiffnessModel {
        link_ea: Some(PerArm::Each([2.0e7, 2.0e7, 1.5e7])),
        link_ea_own: own,
        drive: Some(PerArm::All(2.0e5)),
        beam: Some(ArmBeam {
            length: Some(PerArm::All(0.5)),
            ..ArmBeam::uniform(7.0e10, 2.6e10, 8.0e-4, 4.0e-7, 8.0e-7)
        }),
    });
    let text = to_toml(&spec);
    let m = parse(&text).unwrap();
    assert_eq!(m.spec().stiffness, spec.stiffness);
    // one number for all arms
    let one = text.replace("drive = 200000.0", "drive = [200000.0, 200000.0, 200000.0]");
    assert_eq!(
        parse_spec(&one).unwrap().stiffness.unwrap().drive,
        Some(PerArm::Each([2.0e5; 3]))
    );
    let cases = [
        (
            "link_ea = [20000000.0, 20000000.0, 15000000.0]",
            "link_ea = [20000000.0, -1.0, 15000000.0]",
            "stiffness.link_ea[2]",
        ),
        ("drive = 200000.0", "drive = 0.0", "stiffness.drive"),
        ("g = 26000000000.0", "g = nan", "stiffness.beam.g"),
        ("length = 0.5", "length = -0.5", "stiffness.beam.length"),
        ("ea = 10000000.0", "ea = -3.0", "arm[2].link[2].ea"),
    ];
    for (from, to, field) in cases {
        assert!(text.contains(from), "{from}\n{text}");
        let err = parse(&text.replace(from, to)).unwrap_err();
        assert_eq!(err.field, field, "{err}");
        let (line, _) = position(&text, text.find(from).unwrap());
        assert_eq!(err.line, line, "{err}");
    }
    // a link with no EA at all
    let bare = text.replace("link_ea = [20000000.0, 20000000.0, 15000000.0]\n", "");
    let err = parse(&bare).unwrap_err();
    assert_eq!(err.field, "stiffness.link_ea");
    assert!(err.message.contains("no axial stiffness"), "{err}");
    let unknown = text.replace("drive = 200000.0", "drives = 200000.0");
    assert!(parse(&unknown).unwrap_err().message.contains("drives"));
}

/// A value of the wrong length or type is named by its field's path, as a
/// model error is (arrays of tables counted from 1).
#[test]
fn wrong_type_names_the_field() {
    let text = preset_text() + "\n[mass]\narm_inertia = [0.1, 0.2]\n";
    let err = parse(&text).unwrap_err();
    assert_eq!(err.field, "mass.arm_inertia", "{err}");
    assert!(err.to_string().contains("mass.arm_inertia: "), "{err}");
    // the second link of the third arm
    let mut n = 0;
    let bad: String = preset_text()
        .lines()
        .map(|l| {
            if l.starts_with("a = ") {
                n += 1;
                if n == 5 {
                    return "a = \"long\"".to_string();
                }
            }
            l.to_string()
        })
        .collect::<Vec<_>>()
        .join("\n");
    let err = parse(&bad).unwrap_err();
    let arms_before = bad
        .lines()
        .take_while(|l| *l != "a = \"long\"")
        .filter(|l| *l == "[[arm]]")
        .count();
    assert!(
        err.field.starts_with(&format!("arm[{arms_before}].link[")),
        "{err}"
    );
    assert!(err.field.ends_with("].a"), "{err}");
}
