//! Issue 22 ("Hardening"), the core's cases, one test each by name.
#![allow(clippy::unwrap_used, clippy::float_cmp)] // a failed unwrap is a failed test; kept values are kept to the bit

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

mod design {
    use axisym::design::{DesignProblem, Keep, Optimiser, Outcome, Region};
    use axisym::presets;

    fn sweep(r: [f64; 2], samples: usize) -> Region {
        Region::Sweep { r, z: 0.0, samples }
    }

    #[test]
    fn design_that_cannot_improve_keeps_the_start() {
        // one evaluation: the search sees the start only
        let base = presets::get("tau-quadrilateral").unwrap();
        let problem = DesignProblem::new(base.clone(), sweep([0.5, 2.0], 21));
        let optimiser = Optimiser {
            evaluations: 1,
            ..Default::default()
        };
        let result = problem.solve(&optimiser).unwrap();
        assert_eq!(result.outcome, Outcome::NoImprovement);
        assert_eq!(result.spec.arms, base.spec().arms);
        assert_eq!(result.spec.home, base.spec().home);
        assert_eq!(result.values, result.start);
        assert_eq!(result.after.figures, result.before.figures);
        assert!(result
            .spec
            .description
            .contains("this is the start layout, unchanged"));
        // any budget: never worse than the start
        for (evaluations, seed) in [(8, 1), (30, 2), (60, 3)] {
            let optimiser = Optimiser {
                evaluations,
                seed,
                ..Default::default()
            };
            let r = problem.solve(&optimiser).unwrap();
            let (before, after) = (r.before.figures.unwrap(), r.after.figures.unwrap());
            assert!(after.yaw_span <= before.yaw_span, "{evaluations}, {seed}");
            match r.outcome {
                Outcome::Improved => assert!(after.yaw_span < before.yaw_span * (1.0 - 1e-6)),
                Outcome::NoImprovement => assert_eq!(r.spec.arms, base.spec().arms),
                other => panic!("{other:?}"),
            }
        }
    }

    #[test]
    fn design_with_a_keep_that_leaves_nothing_to_optimise_says_so() {
        // the case: the triangular coupled arm's yaw does not depend
        // on any default parameter
        let base = presets::get("tau-triangular").unwrap();
        let mut problem = DesignProblem::new(base.clone(), sweep([0.6, 1.9], 31));
        problem.keep = vec![Keep::Triangular];
        let result = problem.solve(&Optimiser::default()).unwrap();
        assert_eq!(result.outcome, Outcome::Insensitive);
        assert_eq!(result.evaluations, 0);
        assert_eq!(result.spec.arms, base.spec().arms);
        assert_eq!(result.after.figures, result.before.figures);
        assert!(result
            .spec
            .description
            .contains("does not depend on any free parameter"));
        // without the keep the same start improves
        let mut free = DesignProblem::new(base, sweep([0.6, 1.9], 31));
        free.keep = Vec::new();
        let optimiser = Optimiser {
            evaluations: 60,
            ..Default::default()
        };
        let result = free.solve(&optimiser).unwrap();
        assert_eq!(result.outcome, Outcome::Improved);
        assert!(result.after.figures.unwrap().yaw_span < result.before.figures.unwrap().yaw_span);
    }
}
