//! Editable robot files: home from the arm readings `q`, and re-homing a
//! description whose lengths were edited (issue 22, item 2).
#![allow(clippy::unwrap_used, clippy::float_cmp, clippy::needless_range_loop)] // tests: a failed unwrap fails; the TCP is kept to the bit

mod common;

use axisym::rehome::{self, Keep};
use axisym::{presets, robot_file, Manipulator, ModelError};
use proptest::prelude::*;

/// tau-triangular's file with the coupled arm's third link 1 mm longer.
fn edited() -> axisym::ManipulatorSpec {
    let mut spec = presets::spec("tau-triangular").unwrap();
    spec.arms[0].links[2].l += 1e-3;
    spec
}

#[test]
fn a_coupled_link_one_mm_longer_is_refused_as_before() {
    let err = robot_file::parse(&robot_file::to_toml(&edited())).unwrap_err();
    assert!(matches!(
        err.model,
        Some(ModelError::HomeDoesNotClose { arm: 1, link: 3, by }) if (by - 1e-3).abs() < 1e-9
    ));
    assert_eq!(err.field, "arm[1].link[3]");
}

#[test]
fn a_coupled_link_one_mm_longer_is_rehomed() {
    let before = presets::get("tau-triangular").unwrap();
    let spec = edited();
    // keep the TCP: the yaw moves a little, everything closes
    let fixed = rehome::rehome(&spec, Keep::Tcp).unwrap();
    assert_eq!(fixed.home.tcp, spec.home.tcp);
    assert_eq!(fixed.home.q, None);
    let shift = (fixed.home.yaw - spec.home.yaw).abs();
    assert!(shift > 1e-6 && shift < 0.05, "yaw moved by {shift}");
    let m = Manipulator::new(fixed.clone()).unwrap();
    let h = m.home();
    assert!(m.max_closure_error(h.q, h.tcp, h.phi) < 1e-12);
    // the file it writes is closed: it parses back to the same home
    let back = robot_file::parse(&robot_file::to_toml(&fixed)).unwrap();
    assert_eq!(back.spec().home, fixed.home);
    // keep the readings: the arms read as they did at the old home
    let kept = rehome::rehome(&spec, Keep::Readings).unwrap();
    let m = Manipulator::new(kept.clone()).unwrap();
    for i in 0..3 {
        assert!(
            (m.home().q[i] - before.home().q[i]).abs() < 1e-9,
            "arm {}",
            i + 1
        );
    }
    let moved = (0..3)
        .map(|k| (m.home().tcp[k] - before.home().tcp[k]).abs())
        .fold(0.0, f64::max);
    assert!(moved > 1e-6 && moved < 0.01, "TCP moved by {moved}");
    let back = robot_file::parse(&robot_file::to_toml(&kept)).unwrap();
    assert!((back.home().phi - m.home().phi).abs() < 1e-12);
}

#[test]
fn home_by_readings_alone_is_found_on_every_preset() {
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let q = m.home().q;
        let homes = rehome::assemblies(m.spec(), q).unwrap();
        assert!(!homes.is_empty(), "{name}");
        let text = robot_file::to_toml(m.spec());
        let start = text.find("[home]").unwrap();
        let end = start + text[start..].find("\n\n").unwrap();
        let only_q = format!(
            "{}[home]\nq = [{:?}, {:?}, {:?}]{}",
            &text[..start],
            q[0],
            q[1],
            q[2],
            &text[end..]
        );
        match robot_file::parse(&only_q) {
            Ok(found) => {
                assert_eq!(homes.len(), 1, "{name}");
                for k in 0..3 {
                    assert!(
                        (found.home().tcp[k] - m.home().tcp[k]).abs() < 1e-9,
                        "{name}"
                    );
                    assert!((found.home().q[k] - q[k]).abs() < 1e-9, "{name}");
                }
                assert!((found.home().phi - m.home().phi).abs() < 1e-9, "{name}");
            }
            Err(e) => {
                // several assemblies in the declared modes: named, at home.q
                assert!(homes.len() > 1, "{name}: {e}");
                assert_eq!(e.field, "home.q", "{name}");
                assert!(e.message.contains("add `tcp`"), "{name}: {e}");
            }
        }
        // with the TCP as a hint, always home's own assembly
        let hinted = format!(
            "{}[home]\nq = [{:?}, {:?}, {:?}]\ntcp = [{:?}, {:?}, {:?}]{}",
            &text[..start],
            q[0],
            q[1],
            q[2],
            m.home().tcp[0] + 1e-3,
            m.home().tcp[1],
            m.home().tcp[2],
            &text[end..]
        );
        let found = robot_file::parse(&hinted).unwrap();
        assert!((found.home().phi - m.home().phi).abs() < 1e-9, "{name}");
        for k in 0..3 {
            assert!(
                (found.home().tcp[k] - m.home().tcp[k]).abs() < 1e-9,
                "{name}"
            );
        }
    }
}

#[test]
fn readings_without_an_assembly_are_named_at_home_q() {
    let text = robot_file::to_toml(&presets::spec("tau-triangular").unwrap())
        .replace("tcp = [1.2, 0.0, 0.0]\nyaw = 0.0", "q = [0.0, 0.0, 0.0]");
    let err = robot_file::parse(&text).unwrap_err();
    assert_eq!(err.field, "home.q");
    assert_eq!(err.line, 5);
    assert!(matches!(
        err.model,
        Some(ModelError::HomeReadingsDoNotAssemble { .. })
    ));
    // a home with neither a pose nor readings
    let text = robot_file::to_toml(&presets::spec("tau-triangular").unwrap())
        .replace("tcp = [1.2, 0.0, 0.0]\n", "");
    let err = robot_file::parse(&text).unwrap_err();
    assert_eq!(err.field, "home");
    assert!(err.message.contains("missing field `tcp`"), "{err}");
}

#[test]
fn non_finite_readings_are_refused() {
    let mut spec = presets::spec("tau-triangular").unwrap();
    spec.home.q = Some([0.0, f64::NAN, 0.0]);
    assert_eq!(
        Manipulator::new(spec).unwrap_err(),
        ModelError::NonFiniteHome { field: "q" }
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// On random manipulators: home given by its own readings (the pose as
    /// the hint) is home again, and keeping the TCP of a closed home
    /// changes nothing.
    #[test]
    fn home_from_its_own_readings_is_home(seed in any::<u64>(), c in 0usize..3) {
        let Some(g) = common::random_manipulator(seed, common::CLUSTERINGS[c], 1.0) else {
            return Ok(());
        };
        let m = g.manipulator;
        let mut spec = m.spec().clone();
        spec.home.q = Some(m.home().q);
        let again = Manipulator::new(spec).unwrap();
        prop_assert!((again.home().phi - m.home().phi).abs() < 1e-9);
        for k in 0..3 {
            prop_assert!((again.home().tcp[k] - m.home().tcp[k]).abs() < 1e-9 * m.scale());
        }
        let kept = rehome::keep_tcp(m.spec()).unwrap();
        prop_assert!((kept.yaw - m.home().phi).abs() < 1e-9);
    }
}
