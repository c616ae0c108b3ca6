//! The presets tell the paper's story (§VI, Fig. 5), and the design module
//! keeps its promises on them: a result never worse than its start, every
//! task pose solved, constraints met, the same for a seed whatever the
//! thread count.

use axisym::analysis::{self, Configuration};
use axisym::design::{DesignError, DesignProblem, Keep, Optimiser, Region};
use axisym::ik::{Method, PathIk};
use axisym::presets;

/// The sweep of Fig. 5: x = 0.5..2.0 m at y = z = 0, in 1 cm steps.
const POSES: usize = 151;

/// Solves the sweep along the path with the IK: the yaw span (deg), the
/// worst condition number and the smallest scaled singularity distance.
/// Panics on a pose that is not solved.
fn sweep(name: &str) -> (f64, f64, f64) {
    let m = presets::get(name).unwrap_or_else(|| panic!("{name}"));
    let mut ik = PathIk::new(&m);
    let (mut lo, mut hi, mut worst, mut nearest) =
        (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64, f64::INFINITY);
    let mut previous: Option<f64> = None;
    for i in 0..POSES {
        let tcp = [0.5 + 1.5 * i as f64 / (POSES - 1) as f64, 0.0, 0.0];
        let sol = ik
            .solve(tcp)
            .unwrap_or_else(|e| panic!("{name} at {tcp:?}: {e}"));
        let phi = previous.map_or(sol.phi, |p| p + axisym::arm::wrap(sol.phi - p));
        previous = Some(phi);
        lo = lo.min(phi);
        hi = hi.max(phi);
        let a = analysis::analyze_configuration(&m, &Configuration::new(tcp, sol))
            .unwrap_or_else(|e| panic!("{name} at {tcp:?}: {e}"));
        assert!(a.singularity.kind().is_none(), "{name} singular at {tcp:?}");
        worst = worst.max(a.conditioning.condition);
        nearest = nearest.min(a.singularity.nearest());
    }
    ((hi - lo).to_degrees(), worst, nearest)
}

#[test]
fn presets_reproduce_the_yaw_ordering_of_fig_5() {
    let span = |name| sweep(name).0;
    let (sp, sq, tt) = (
        span("symmetric-parallel"),
        span("symmetric-quadrilateral"),
        span("tau-triangular"),
    );
    // "the largest variation for the Parallel Symmetric SCARA"
    assert!(sq < sp && tt < sp, "Fig. 5: {sp:.1}° {sq:.1}° {tt:.1}°");
    // "the Quadrilateral variants minimise this variation"
    let (tp, tq) = (span("tau-parallel"), span("tau-quadrilateral"));
    assert!(
        tq < tp,
        "SCARA-Tau: quadrilateral {tq:.1}° parallel {tp:.1}°"
    );
    assert!(sq < tt && sq < 0.5 * sp, "{sq:.1}°");
}

#[test]
fn every_preset_solves_the_sweep_well_conditioned_and_keeps_its_method() {
    for name in presets::names() {
        let (_, worst, nearest) = sweep(name);
        assert!(worst <= 100.0, "{name}: condition {worst:.1}");
        assert!(nearest > 1e-3, "{name}: singularity distance {nearest:.2e}");
    }
    for (name, method) in [
        ("symmetric-quadrilateral", Method::TcpAtJoint),
        ("symmetric-parallel", Method::Parallel),
        ("tau-parallel", Method::Parallel),
        ("tau-triangular", Method::Triangular),
    ] {
        let m = presets::get(name).unwrap();
        assert!(m.applicability().applies(method).is_ok(), "{name}");
    }
}

#[test]
fn a_design_is_never_worse_than_its_start_and_is_deterministic() {
    let m = presets::get("tau-triangular").unwrap();
    let mut problem = DesignProblem::new(m, Region::sweep(0.6, 1.9, 0.0));
    problem.keep = vec![Keep::Triangular];
    let optimiser = Optimiser {
        evaluations: 60,
        seed: 3,
        starts: Some(3),
    };
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| problem.solve(&optimiser).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.spec, b.spec);
    assert!(a.evaluations <= 60);
    let (before, after) = (a.before.figures.unwrap(), a.after.figures.unwrap());
    assert!(a.feasible() && after.yaw_span <= before.yaw_span);
    assert!(a
        .manipulator
        .applicability()
        .applies(Method::Triangular)
        .is_ok());
    // the result, solved afresh, has the figures the search reported
    let paths = problem.region.paths().unwrap();
    let again = axisym::design::objective::evaluate(&a.manipulator, &paths, &problem.constraints);
    let f = again.figures.unwrap();
    assert!((f.yaw_span - after.yaw_span).abs() < 1e-9 && again.feasible());
}

#[test]
fn a_region_out_of_reach_and_no_budget_are_errors() {
    let m = presets::get("symmetric-parallel").unwrap();
    let far = DesignProblem::new(m.clone(), Region::sweep(0.6, 3.5, 0.0));
    let e = far.solve(&Optimiser::default()).unwrap_err();
    assert!(matches!(e, DesignError::RegionOutsideReach { .. }), "{e}");
    let ok = DesignProblem::new(m, Region::sweep(0.6, 1.9, 0.0));
    let none = Optimiser {
        evaluations: 0,
        ..Default::default()
    };
    assert!(matches!(ok.solve(&none), Err(DesignError::NoEvaluations)));
}

#[test]
fn a_box_region_frees_the_drops_and_is_solved_everywhere() {
    let m = presets::get("symmetric-parallel").unwrap();
    let problem = DesignProblem::new(m, Region::grid([0.7, 1.7], [-0.2, 0.2], 11, 3));
    let names: Vec<String> = problem
        .free_parameters()
        .iter()
        .map(|p| p.id.to_string())
        .collect();
    assert!(names.contains(&"pz31".to_string()), "{names:?}");
    let r = problem
        .solve(&Optimiser {
            evaluations: 40,
            ..Default::default()
        })
        .unwrap();
    assert!(r.feasible());
    let after = r.after.figures.unwrap();
    assert!(after.yaw_span <= r.before.figures.unwrap().yaw_span);
    assert!((after.reachable - 1.0).abs() < 1e-15);
}
