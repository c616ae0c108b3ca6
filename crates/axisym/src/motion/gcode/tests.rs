//! The G-code reader's unit tests (moved with it from the command line).

use super::program::{distance, MAX_CHORD_ANGLE, SAME_POINT};
use super::*;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use alloc::{format, vec};
use approx::assert_relative_eq;
use core::f64::consts::{PI, TAU};
use proptest::prelude::*;

const ZERO: [f64; 3] = [0.0; 3];

fn assert_point(a: [f64; 3], b: [f64; 3]) {
    for k in 0..3 {
        assert_relative_eq!(a[k], b[k], epsilon = 1e-12);
    }
}

fn error(text: &str) -> String {
    read(text, ZERO, ZERO).unwrap_err().to_string()
}

/// The polyline of the program's single arc, checked on its circle
/// (radius from the centre within `1e-12`) and swept monotonically in
/// the sign of `turns`.
fn check_arc(m: &Move, tolerance: f64) {
    let MoveKind::Arc { center, turns, .. } = m.kind else {
        panic!("not an arc: {m:?}");
    };
    let program = Program {
        moves: vec![m.clone()],
        dwells: Vec::new(),
    };
    let (points, segments) = program.polyline(tolerance);
    assert_eq!(segments.len(), points.len() - 1);
    let r = m.radius().unwrap();
    let mut swept = 0.0;
    for pair in points.windows(2) {
        let [a, b] = [pair[0], pair[1]].map(|p| (p[1] - center[1]).atan2(p[0] - center[0]));
        let step = (b - a + PI).rem_euclid(TAU) - PI;
        assert!(step * turns > 0.0, "the points go the wrong way");
        assert!(step.abs() <= MAX_CHORD_ANGLE + 1e-12);
        swept += step;
        let rb = (pair[1][0] - center[0]).hypot(pair[1][1] - center[1]);
        assert_relative_eq!(rb, r, epsilon = 1e-12);
    }
    assert_relative_eq!(swept, turns, epsilon = 1e-9);
    assert_point(*points.last().unwrap(), m.end);
}

#[test]
fn square_in_g1_with_feed() {
    let text = "G21 G90\nG1 X10 Y0 F600\nY10\nX0\nY0\nM2\n";
    let p = read(text, ZERO, ZERO).unwrap();
    assert_eq!(p.moves.len(), 4);
    let corners = [[0.01, 0.0, 0.0], [0.01, 0.01, 0.0], [0.0, 0.01, 0.0], ZERO];
    let mut from = ZERO;
    for (m, corner) in p.moves.iter().zip(corners) {
        assert_eq!(m.kind, MoveKind::Feed);
        assert_point(m.start, from);
        assert_point(m.end, corner);
        assert_relative_eq!(m.feed.unwrap(), 0.01, epsilon = 1e-15);
        assert_relative_eq!(m.length(), 0.01, epsilon = 1e-15);
        from = corner;
    }
    assert_eq!(
        p.moves.iter().map(|m| m.line).collect::<Vec<_>>(),
        [2, 3, 4, 5]
    );
    assert_relative_eq!(p.length(), 0.04, epsilon = 1e-15);
    let (points, segments) = p.polyline(1e-5);
    assert_eq!(points.len(), 5);
    assert_eq!(segments, [0, 1, 2, 3]);
}

#[test]
fn start_and_origin_place_the_program() {
    // The robot is at (1.3, 0.1, -0.2); the program's zero at (1.2, 0, -0.1).
    let start = [1.3, 0.1, -0.2];
    let origin = [1.2, 0.0, -0.1];
    let p = read("G1 X50 F1000\nG0 Z10\n", start, origin).unwrap();
    assert_point(p.moves[0].start, start);
    // Y and Z keep the start's values: 0.1 m and -0.1 m in program coordinates.
    assert_point(p.moves[0].end, [1.25, 0.1, -0.2]);
    assert_point(p.moves[1].end, [1.25, 0.1, -0.09]);
    assert_eq!(p.moves[1].kind, MoveKind::Rapid);
    assert_eq!(p.moves[1].feed, None);
}

#[test]
fn incremental_moves() {
    let p = read("G91 G1 X10 F100\nX10 Y-5\nG90 X0\n", [0.0, 0.0, 0.5], ZERO).unwrap();
    assert_point(p.moves[0].end, [0.01, 0.0, 0.5]);
    assert_point(p.moves[1].end, [0.02, -0.005, 0.5]);
    assert_point(p.moves[2].end, [0.0, -0.005, 0.5]);
}

#[test]
fn inches_are_converted() {
    let p = read("G20\nG1 X1 Y-2 F10\nG21 X25.4\n", ZERO, ZERO).unwrap();
    assert_point(p.moves[0].end, [0.0254, -0.0508, 0.0]);
    assert_relative_eq!(p.moves[0].feed.unwrap(), 0.254 / 60.0, epsilon = 1e-15);
    // Back in mm: the same F is now 10 mm/min.
    assert_point(p.moves[1].end, [0.0254, -0.0508, 0.0]);
    assert_relative_eq!(p.moves[1].feed.unwrap(), 0.01 / 60.0, epsilon = 1e-15);
}

#[test]
fn arcs_by_centre_turn_the_programmed_way() {
    // From (10, 0) to (0, 10) about the origin: G3 a quarter, G2 three quarters.
    for (code, clockwise, sweep) in [("G3", false, PI / 2.0), ("G2", true, -1.5 * PI)] {
        let text = format!("G0 X10 Y0\n{code} X0 Y10 I-10 J0 F1200\n");
        let p = read(&text, ZERO, ZERO).unwrap();
        let arc = &p.moves[1];
        let MoveKind::Arc {
            clockwise: cw,
            center,
            turns,
        } = arc.kind
        else {
            panic!("not an arc");
        };
        assert_eq!(cw, clockwise);
        assert_eq!(arc.kind.code(), code);
        assert_point(center, ZERO);
        assert_relative_eq!(turns, sweep, epsilon = 1e-12);
        assert_relative_eq!(arc.length(), 0.01 * sweep.abs(), epsilon = 1e-12);
        assert_relative_eq!(arc.feed.unwrap(), 0.02, epsilon = 1e-15);
        check_arc(arc, 1e-6);
    }
}

#[test]
fn arcs_by_radius_take_the_short_or_the_long_way() {
    // From (10, 0) to (0, 10), radius 10: the two centres are (0, 0) and (10, 10).
    let cases = [
        ("G3 R10", [0.0, 0.0], PI / 2.0),
        ("G3 R-10", [0.01, 0.01], 1.5 * PI),
        ("G2 R10", [0.01, 0.01], -PI / 2.0),
        ("G2 R-10", [0.0, 0.0], -1.5 * PI),
    ];
    for (words, c, sweep) in cases {
        let text = format!("G0 X10 Y0 Z0\n{words} X0 Y10 F100\n");
        let p = read(&text, ZERO, ZERO).unwrap();
        let MoveKind::Arc { center, turns, .. } = p.moves[1].kind else {
            panic!("not an arc");
        };
        assert_point(center, [c[0], c[1], 0.0]);
        assert_relative_eq!(turns, sweep, epsilon = 1e-12);
        assert_relative_eq!(p.moves[1].feed.unwrap(), 0.1 / 60.0, epsilon = 1e-15);
        check_arc(&p.moves[1], 1e-6);
    }
    assert!(error("G0 X10 Y0\nG2 X0 Y10 R5\n").starts_with("line 2: G2 radius R5"));
    assert!(error("G0 X10\nG2 X10 R5\n").starts_with("line 2: G2 with R cannot make a full circle"));
}

#[test]
fn helix_and_full_circle() {
    let p = read(
        "G0 X10 Y0 Z0\nG2 I-10 Z-5 F3000\nG3 X10 Y0 I-10\nX10 I-10 P2\n",
        ZERO,
        ZERO,
    )
    .unwrap();
    let helix = &p.moves[1];
    assert_point(helix.end, [0.01, 0.0, -0.005]);
    let MoveKind::Arc { center, turns, .. } = helix.kind else {
        panic!("not an arc");
    };
    assert_point(center, [0.0, 0.0, 0.0]);
    assert_relative_eq!(turns, -TAU, epsilon = 1e-12);
    let expected = (0.01 * TAU).hypot(0.005);
    assert_relative_eq!(helix.length(), expected, epsilon = 1e-12);
    check_arc(helix, 1e-6);
    // Z goes down linearly with the angle.
    let (points, _) = Program {
        moves: vec![helix.clone()],
        dwells: Vec::new(),
    }
    .polyline(1e-6);
    for (k, point) in points.iter().enumerate() {
        let t = k as f64 / (points.len() - 1) as f64;
        assert_relative_eq!(point[2], -0.005 * t, epsilon = 1e-12);
    }
    // A full circle at the helix's end height, then (G3 modal) two with P2.
    for (m, circles) in [(&p.moves[2], 1.0), (&p.moves[3], 2.0)] {
        let MoveKind::Arc { center, turns, .. } = m.kind else {
            panic!("not an arc");
        };
        assert_point(center, [0.0, 0.0, -0.005]);
        assert_relative_eq!(turns, circles * TAU, epsilon = 1e-12);
        check_arc(m, 1e-6);
    }
}

#[test]
fn arc_end_radius_tolerance_is_linuxcnc_s() {
    // From (r, 0) about the origin to a quarter turn, the end radius off by `d` mm.
    let arc = |r: f64, d: f64, units: &str| {
        read(
            &format!("{units}\nG0 X{r}\nG3 X0 Y{} I-{r} F100\n", r + d),
            ZERO,
            ZERO,
        )
    };
    assert!(arc(10.0, 0.02, "G21").is_ok(), "within 2√2·0.01 mm");
    assert!(arc(10.0, 0.03, "G21").is_err(), "0.3 % of 10 mm");
    assert!(arc(200.0, 0.15, "G21").is_ok(), "0.075 % of 200 mm");
    assert!(arc(2000.0, 3.0, "G21").is_err(), "0.15 % of 2000 mm");
    assert!(arc(2.0, 0.0025, "G20").is_ok(), "within 2√2·0.001 inch");
    assert!(arc(2.0, 0.003, "G20").is_err(), "0.15 % of 2 inch");
    // The polyline goes from the start radius to the end radius.
    let p = arc(200.0, 0.15, "G21").unwrap();
    let (points, _) = p.polyline(1e-6);
    let radii: Vec<f64> = points[1..].iter().map(|q| q[0].hypot(q[1])).collect();
    assert!(radii.windows(2).all(|w| w[1] > w[0]));
    assert_relative_eq!(radii[radii.len() - 1], 0.20015, epsilon = 1e-12);
}

#[test]
fn a_start_or_origin_out_of_range_is_named_as_itself() {
    let arc = "G3 X0 Y20 I-10 J10\n";
    let e = read(arc, ZERO, [1e300, 0.0, 0.0]).unwrap_err().to_string();
    assert!(
        e.starts_with("the origin [1e300, 0.0, 0.0] is out of range"),
        "{e}"
    );
    let e = read(arc, [0.0, f64::NAN, 0.0], ZERO)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("the start [0.0, NaN, 0.0] is out of range"),
        "{e}"
    );
    assert!(read("G1 X10 F100\n", [1.2, 0.0, -0.1], [999.0, 0.0, 0.0]).is_ok());
}

#[test]
fn absolute_arc_centres() {
    let p = read("G90.1\nG0 X20 Y10\nG3 X10 Y20 I10 J10 F100\n", ZERO, ZERO).unwrap();
    let MoveKind::Arc { center, turns, .. } = p.moves[1].kind else {
        panic!("not an arc");
    };
    assert_point(center, [0.01, 0.01, 0.0]);
    assert_relative_eq!(turns, PI / 2.0, epsilon = 1e-12);
}

#[test]
fn comments_line_numbers_and_ignored_codes() {
    let text = "%\n(pick and place)\nN10 G17 G21 G40 G49 G54 G80 G90 G94 ; preamble\nN20 T1 M6\nN30 M3 S1000\n\n\
                n40 g1 x1.5 (inline) y-2.25 f300\nN50 G4 P0.5\nN60 M64 P0\nN70 X3\nM30\nG1 X99\n%\n";
    let p = read(text, ZERO, ZERO).unwrap();
    assert_eq!(p.moves.len(), 2, "M30 ends the program");
    assert_eq!(p.moves[0].line, 7);
    assert_point(p.moves[0].end, [0.0015, -0.00225, 0.0]);
    assert_relative_eq!(p.moves[0].feed.unwrap(), 0.005, epsilon = 1e-15);
    assert_eq!(p.moves[1].line, 10);
    assert_point(p.moves[1].end, [0.003, -0.00225, 0.0]);
}

#[test]
fn words_after_comments_and_m_codes_still_count() {
    let text = "G1\tX1 (a) (b) Y2 F60\r\nM3 S100 X3 (c) Z4\r\n";
    let p = read(text, ZERO, ZERO).unwrap();
    assert_point(p.moves[0].end, [0.001, 0.002, 0.0]);
    assert_point(p.moves[1].end, [0.003, 0.002, 0.004]);
    assert_eq!(p.moves[1].line, 2);
}

#[test]
fn values_at_full_precision() {
    let p = read("G1 X1234.5678 F100\n", ZERO, ZERO).unwrap();
    // 1234.5678 as an f32 is 1234.5677490234375.
    assert_relative_eq!(p.moves[0].end[0], 1.2345678, epsilon = 1e-15);
}

#[test]
fn feed_before_and_after_the_first_f() {
    let p = read(
        "G0 X1\nG0 X2 F6000\nG1 X3\nF3000\nG2 X4 R0.5\nG0 X5\n",
        ZERO,
        ZERO,
    )
    .unwrap();
    let feeds: Vec<_> = p.moves.iter().map(|m| m.feed).collect();
    assert_eq!(feeds, [None, None, Some(0.1), Some(0.05), None]);
    assert!(error("G1 X1 F0\n").starts_with("line 1: G1 with a zero feed rate"));
    // as in LinuxCNC, a feed move before any F is an error naming its line
    assert_eq!(
        error("G0 X1\nG2 X2 R1\n"),
        "line 2: G2 with no feed rate: give F before the first feed move, as LinuxCNC requires"
    );
    assert!(matches!(
        read("G1 X1\n", ZERO, ZERO),
        Err(GcodeError::NoFeed { line: 1, code: 1 })
    ));
}

#[test]
fn unsupported_codes_name_their_line() {
    let cases = [
        (
            "G0 X1\nG18\n",
            "line 2: G18 (plane XZ) is not supported: arcs in G17 only",
        ),
        ("G19 G2 X1 I1\n", "line 1: G19 (plane YZ) is not supported"),
        (
            "G0 X1\n\nG41 D1\n",
            "line 3: G41 (cutter radius compensation)",
        ),
        ("G43 H1\n", "line 1: G43 (tool length offset)"),
        ("G0 X0\nG55\n", "line 2: G55 (work coordinate system)"),
        ("G92 X0 Y0\n", "line 1: G92 (coordinate system offset)"),
        ("G81 X1 Y1 Z-1 R1\n", "line 1: G81 (canned cycle)"),
        ("G5 X1 Y1 I1 J1 P1 Q1\n", "line 1: G5 (spline)"),
        ("G93 G1 X1 F1\n", "line 1: G93 (inverse-time feed)"),
        ("G0 X1 A90\n", "line 1: A: only the X, Y and Z axes"),
        ("G2 X1 I1 K1\n", "line 1: K (arc centre in Z)"),
        (
            "G1 X1 G0 Y1\n",
            "line 1: G1 and G0 are in the same modal group",
        ),
        ("G1 X1 X2\n", "line 1: X appears twice"),
        ("X1\n", "line 1: axis or arc words without a motion mode"),
        ("G1 X1 I1\n", "line 1: I, J or R without G2 or G3"),
        ("G1 X#1\n", "line 1: cannot parse the G-code"),
        ("G0 X10\nG2 X0 Y5 I-10\n", "line 2: G2 radius to the end"),
        ("G2 X1 I0 J0\n", "line 1: G2 with a zero radius"),
        ("G2 X1\n", "line 1: G2 without I, J or R"),
        ("G0 X10\nG2 I-10\n", "line 2: G2 without an axis word"),
        (
            "G0 X10\nG3 X10 Y0 I-10 F100\nI-10 J0\n",
            "line 3: G3 without an axis word",
        ),
        ("G2 X10 Y0 I5 P0\n", "line 1: G2 P0: the number of turns"),
        ("G1 X1 P2\n", "line 1: the P word is not supported here"),
        ("G1 X1 H2\n", "line 1: the H word is not supported here"),
        (
            "G1 X1e6 F100\n",
            "line 1: X1e6: G-code numbers have no exponent",
        ),
        (
            "G1 X2E-3 F100\n",
            "line 1: X2E-3: G-code numbers have no exponent",
        ),
        ("G1 X2000000 F100\n", "line 1: X 2000000 is out of range"),
        ("G4 P-1\n", "line 1: G4 P-1: a dwell of 0 to 3600 s"),
        (
            "G64 P-0.1\n",
            "line 1: G64 P-0.1: the path tolerance cannot be negative",
        ),
    ];
    for (text, message) in cases {
        let e = error(text);
        assert!(e.starts_with(message), "{text:?}: {e:?}");
    }
}

#[test]
fn a_program_without_moves_is_an_error() {
    for text in ["", "%\n(nothing)\nG21 G90\nM3 S100\nM2\n", "M30\nG1 X1\n"] {
        assert!(error(text).contains("no moves"), "{text:?}");
    }
}

#[test]
fn polyline_keeps_the_chord_tolerance_and_drops_zero_length_moves() {
    let text = "G1 X100 F1000\nX100\nG3 X-100 Y0 I-100 J0\nG1 Z0\nG2 X100 Y0 R100\n";
    let p = read(text, ZERO, ZERO).unwrap();
    assert_eq!(p.moves.len(), 5);
    for tolerance in [1e-3, 1e-5, 1e-6] {
        let (points, segments) = p.polyline(tolerance);
        assert_eq!(segments.len(), points.len() - 1);
        assert!(
            !segments.contains(&1) && !segments.contains(&3),
            "zero-length moves"
        );
        assert!(segments.windows(2).all(|w| w[0] <= w[1]));
        for pair in points.windows(2) {
            assert!(distance(pair[0], pair[1]) > SAME_POINT, "a repeated point");
        }
        for (k, pair) in points.windows(2).enumerate() {
            if !p.moves[segments[k]].kind.is_arc() {
                continue;
            }
            // The sagitta: the radius 0.1 m less the distance of the chord's middle.
            let middle = [
                0.5 * (pair[0][0] + pair[1][0]),
                0.5 * (pair[0][1] + pair[1][1]),
            ];
            let sagitta = 0.1 - middle[0].hypot(middle[1]);
            assert!(
                sagitta <= tolerance * (1.0 + 1e-9),
                "{sagitta} > {tolerance}"
            );
            assert!(sagitta > 0.0);
        }
        let arc_chords = segments.iter().filter(|&&s| s == 2).count();
        let by_tolerance = (PI / (2.0 * (1.0 - tolerance / 0.1).acos())).ceil() as usize;
        assert_eq!(arc_chords, by_tolerance.max(36));
    }
    // Nonsense tolerances do not panic nor loop forever.
    for tolerance in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let (points, segments) = p.polyline(tolerance);
        assert_eq!(segments.len(), points.len() - 1);
    }
}

#[test]
fn the_example_program_fits_the_workspace() {
    let text = include_str!("../../../../../examples/pick-place.ngc");
    let origin = [1.2, 0.0, -0.1];
    let p = read(text, origin, origin).unwrap();
    let codes: Vec<_> = p.moves.iter().map(|m| m.kind.code()).collect();
    assert_eq!(codes.iter().filter(|&&c| c == "G2").count(), 1);
    assert_eq!(codes.iter().filter(|&&c| c == "G3").count(), 1);
    for m in &p.moves {
        if let Some(feed) = m.feed {
            assert!((0.05..=0.2).contains(&feed), "3000-12000 mm/min: {feed}");
        }
    }
    let (points, _) = p.polyline(1e-4);
    for q in points {
        assert!((0.9..=1.6).contains(&q[0]) && (-0.5..=0.5).contains(&q[1]));
        assert!((-0.3..=0.1).contains(&q[2]), "{q:?}");
    }
}

#[test]
fn block_delete_is_off() {
    let p = read("G1 X1 F100\n  /G1 X2\n/ X3 (still runs)\n", ZERO, ZERO).unwrap();
    assert_eq!(p.moves.len(), 3);
    assert_eq!(p.moves[2].line, 3);
    assert_point(p.moves[2].end, [0.003, 0.0, 0.0]);
}

/// One line of a program in G91: a line, an arc by I,J (consistent, or
/// a full circle), by R, a modal code, or now and then something the
/// reader refuses or a zero-length move.
fn random_line() -> impl Strategy<Value = String> {
    let v = || -200.0..200.0f64;
    let arc = prop::sample::select(vec!["G2", "G3"]);
    prop_oneof![
        4 => (prop::sample::select(vec!["G0", "G1", ""]), v(), v(), v())
            .prop_map(|(g, x, y, z)| format!("{g} X{x:.3} Y{y:.3} Z{z:.3}")),
        1 => Just("G1 X0".to_string()),
        3 => (arc.clone(), v(), v(), -PI..PI, v()).prop_map(|(g, i, j, a, z)| {
            // The end: the start turned by `a` about the centre (i, j).
            let (x, y) = (i - (i * a.cos() - j * a.sin()), j - (i * a.sin() + j * a.cos()));
            format!("{g} X{x:.3} Y{y:.3} Z{z:.3} I{i:.3} J{j:.3}")
        }),
        2 => (arc.clone(), v(), v(), v(), 1..3u32)
            .prop_map(|(g, i, j, z, p)| format!("{g} Z{z:.3} I{i:.3} J{j:.3} P{p}")),
        2 => (arc, v(), v(), 50.0..400.0f64, prop::bool::ANY).prop_map(|(g, x, y, r, long)| {
            format!("{g} X{x:.3} Y{y:.3} R{}{r:.3}", if long { "-" } else { "" })
        }),
        2 => prop::sample::select(vec!["G20", "G21", "F500", "F3000", "(comment) ; more", "N5 M3 S100"])
            .prop_map(String::from),
        1 => prop::sample::select(vec!["G18", "G17 K1", "G1 X#1", "G2 X1 I0 J0", "G92 X0"])
            .prop_map(String::from),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Any text: an error or moves that join up, finite, with a polyline
    /// of distinct consecutive points.
    #[test]
    fn random_programs_read_or_fail_cleanly(lines in prop::collection::vec(random_line(), 1..12)) {
        let text = format!("G91 G1 F1000\n{}", lines.join("\n"));
        let start = [1.2, 0.1, -0.1];
        if let Ok(p) = read(&text, start, [1.0, 0.0, 0.0]) {
            prop_assert!(!p.moves.is_empty());
            assert_point(p.moves[0].start, start);
            for pair in p.moves.windows(2) {
                assert_point(pair[1].start, pair[0].end);
            }
            for m in &p.moves {
                prop_assert!(m.length().is_finite());
                prop_assert!(m.feed.is_none_or(|f| f > 0.0));
            }
            let (points, segments) = p.polyline(1e-4);
            prop_assert_eq!(segments.len() + 1, points.len());
            for pair in points.windows(2) {
                prop_assert!(distance(pair[0], pair[1]) >= SAME_POINT);
            }
        }
    }
}

#[test]
fn dwells_and_path_modes_are_read_with_their_lines() {
    let text = "G21 G1 X10 F600\nG4 P0.5\nG61 X20\nG64 P0.05 X30\nG20 G64 P0.01 X2\nG64\nX3\n";
    let p = read(text, ZERO, ZERO).unwrap();
    assert_eq!(
        p.dwells,
        [Dwell {
            line: 2,
            after: 1,
            seconds: 0.5
        }]
    );
    let modes: Vec<PathMode> = p.moves.iter().map(|m| m.mode).collect();
    assert_eq!(modes[0], PathMode::Blend { tolerance: None });
    assert_eq!(modes[1], PathMode::ExactStop);
    let tolerance = |k: usize| match modes[k] {
        PathMode::Blend { tolerance } => tolerance,
        PathMode::ExactStop => panic!("move {k} in exact stop"),
    };
    assert_relative_eq!(tolerance(2).unwrap(), 0.05e-3, epsilon = 1e-18);
    // P in the units in force: 0.01 inch
    assert_relative_eq!(tolerance(3).unwrap(), 0.01 * 0.0254, epsilon = 1e-18);
    assert_eq!(tolerance(4), None, "G64 alone restores the default");
    assert_relative_eq!(p.moves[3].modal.unit, 0.0254);
    assert!(!p.moves[0].modal.incremental);
}

#[test]
fn a_move_knows_the_words_that_made_it() {
    let text = "N5 G1 X10 (go) Y5 F600 M3\nG2 X20 Y5 I5 J0\n";
    let p = read(text, ZERO, ZERO).unwrap();
    let words =
        |k: usize| -> Vec<&str> { p.moves[k].words.iter().map(|r| &text[r.clone()]).collect() };
    let first: Vec<String> = words(0).iter().map(|w| w.trim().to_string()).collect();
    assert_eq!(first, ["G1", "X10", "Y5", "F600"]);
    let second: Vec<String> = words(1).iter().map(|w| w.trim().to_string()).collect();
    assert_eq!(second, ["G2", "X20", "Y5", "I5", "J0"]);
    // the point halfway along the half circle is its top
    assert_point(p.moves[1].point_at(0.5), [0.015, 0.01, 0.0]);
}
