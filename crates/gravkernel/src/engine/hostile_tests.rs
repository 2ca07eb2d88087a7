//! Unit tests of the Rust side of issue 23's hostile inputs: `body_field`'s resolution and
//! point cap (item 1), every point mass of a body counted against the caps and the overlap
//! check of many holes bounded and cancellable (item 2), and the setup validated by every
//! constructor that takes one, and G by the functions that compute with it (item 5).

use crate::engine::*;
use crate::error::Error;
use crate::geometry::{Body, BodyShape, Hole};
use crate::limits::{MAX_BODY_POINTS, MAX_HOLES};
use crate::numerics::{AxisRule, BodyRule, DetectorRule, Resolution};
use crate::setup::Setup;
use num_complex::Complex64;
use std::sync::atomic::AtomicBool;

/// A disc of radius 0.1 m with `holes` holes of radius 1e-4 m on rings 0.3 mm apart, 120 to a
/// ring (they never overlap), standing at the detector's middle.
fn holed_disc(holes: usize) -> Body {
    let holes = (0..holes)
        .map(|i| Hole {
            radius: 1e-4,
            distance: 0.01 + 3e-4 * (i / 120) as f64,
            angle: (i % 120) as f64 * std::f64::consts::TAU / 120.0,
            fill_density: 0.0,
        })
        .collect();
    Body {
        shape: BodyShape::Cylinder {
            radius: 0.1,
            inner_radius: 0.0,
            height: 0.02,
            density: 7800.0,
            holes,
        },
        x: 0.5 * Setup::paper().detector.length,
        y: 0.0,
        z: 0.0,
        phase_offset: 0.0,
    }
}

/// The paper's detector with `body` as its only rotor.
fn setup_of(body: Body) -> Setup {
    Setup {
        bars: Vec::new(),
        bodies: vec![body],
        ..Setup::paper()
    }
}

fn field_of(body: &Body, resolution: &Resolution) -> crate::Result<Vec<[f64; 3]>> {
    body_field(
        FieldSource::Body(body),
        resolution,
        6.674e-11,
        0.0,
        [0.0; 3],
        &[[1.0, 0.0, 0.0]],
    )
}

fn field_named(err: Error) -> String {
    match err {
        Error::OutOfRange { field, .. } => field,
        Error::TooLarge { what, .. } => what,
        other => panic!("not a range error: {other}"),
    }
}

#[test]
fn body_field_refuses_a_resolution_out_of_range_naming_its_field() {
    let disc = holed_disc(0);
    let with_body = |radial: AxisRule, azimuthal: usize| Resolution {
        body: BodyRule {
            radial,
            azimuthal,
            ..BodyRule::default()
        },
        ..Resolution::default()
    };
    // 100 000 radial points x 100 000 per ring: was an abort on a failed allocation.
    let huge = field_of(&disc, &with_body(AxisRule::new(100_000, 1), 100_000)).unwrap_err();
    assert_eq!(field_named(huge.clone()), "resolution.body", "{huge}");
    assert!(
        huge.to_string().contains(&MAX_BODY_POINTS.to_string()),
        "{huge}"
    );
    // Zero cells, a zero order or no azimuthal steps: was a field of exactly [0, 0, 0].
    for (resolution, field) in [
        (
            with_body(AxisRule::new(0, 6), 96),
            "resolution.body.radial.cells",
        ),
        (
            with_body(AxisRule::new(4, 0), 96),
            "resolution.body.radial.order",
        ),
        (
            with_body(AxisRule::new(4, 6), 0),
            "resolution.body.azimuthal",
        ),
    ] {
        let err = field_of(&disc, &resolution).unwrap_err();
        assert_eq!(field_named(err.clone()), field, "{err}");
        assert!(err.to_string().contains("an integer from 1 to"), "{err}");
    }
    let bar = Setup::paper().bars[0].clone();
    let mut no_cells = Resolution::default();
    no_cells.bar.length = AxisRule::new(0, 1);
    let err = body_field(
        FieldSource::Bar(&bar),
        &no_cells,
        6.674e-11,
        0.0,
        [0.0; 3],
        &[[1.0, 0.0, 0.0]],
    )
    .unwrap_err();
    assert_eq!(field_named(err), "resolution.bar.length.cells");
    assert!(field_of(&disc, &Resolution::default()).unwrap()[0][0] < 0.0);
}

#[test]
fn a_body_counts_its_holes_points_exactly() {
    for rule in [
        BodyRule::default(),
        BodyRule {
            radial: AxisRule::new(2, 1),
            azimuthal: 4,
            height: AxisRule::new(1, 1),
        },
    ] {
        let body = holed_disc(130);
        assert_eq!(body.point_count(&rule), body.point_cloud(&rule).len());
    }
}

/// Holes just over the point cap at the default rule (576 point masses each).
fn just_over_the_point_cap() -> Body {
    let body = holed_disc(MAX_BODY_POINTS / 576 + 1);
    assert!(body.point_count(&BodyRule::default()) > MAX_BODY_POINTS);
    body
}

#[test]
fn holes_count_against_the_point_cap_before_anything_is_built() {
    // 8 681 holes of 576 point masses: was built and computed, beyond MAX_BODY_POINTS.
    let body = just_over_the_point_cap();
    let err = field_of(&body, &Resolution::default()).unwrap_err();
    assert_eq!(field_named(err.clone()), "body", "{err}");
    assert!(err.to_string().contains("holes"), "{err}");
    let err = Engine::new(setup_of(body), Resolution::default()).unwrap_err();
    assert_eq!(field_named(err.clone()), "bodies[0]", "{err}");
}

#[test]
fn a_body_counts_against_the_interaction_cap_too() {
    // 4e6 point masses x 90 000 detector nodes x 64 angles = 2.3e13 per distance, over
    // MAX_INTERACTIONS_PER_DISTANCE: was only checked for bars.
    let resolution = Resolution {
        body: BodyRule {
            radial: AxisRule::new(100, 10),
            azimuthal: 1000,
            height: AxisRule::new(1, 4),
        },
        detector: DetectorRule {
            length: AxisRule::new(1000, 10),
            width: AxisRule::new(1, 3),
            height: AxisRule::new(1, 3),
        },
        ..Resolution::default()
    };
    let err = Engine::new(setup_of(holed_disc(0)), resolution).unwrap_err();
    assert_eq!(field_named(err.clone()), "bodies[0]", "{err}");
    assert!(
        err.to_string().contains("interactions per distance"),
        "{err}"
    );
}

#[test]
fn more_holes_than_could_ever_fit_are_refused_by_count() {
    let err = setup_of(holed_disc(MAX_HOLES + 1)).validate().unwrap_err();
    assert_eq!(field_named(err.clone()), "bodies[0].holes", "{err}");
    assert!(err.to_string().contains(&MAX_HOLES.to_string()), "{err}");
}

#[test]
fn the_check_of_many_holes_is_cancellable_and_still_finds_an_overlap() {
    let setup = setup_of(holed_disc(20_000));
    setup.validate().unwrap();
    let cancelled = AtomicBool::new(true);
    assert_eq!(
        setup.validate_cancellable(&cancelled),
        Err(Error::Interrupted)
    );
    // The last hole moved onto the first: named as the pairwise check named it.
    let mut overlapping = holed_disc(20_000);
    if let BodyShape::Cylinder { holes, .. } = &mut overlapping.shape {
        let first = holes[0].clone();
        *holes.last_mut().unwrap() = Hole {
            angle: first.angle + 1e-3,
            ..first
        };
    }
    let err = setup_of(overlapping).validate().unwrap_err();
    assert_eq!(
        field_named(err.clone()),
        "bodies[0].holes[19999].distance",
        "{err}"
    );
    assert!(err.to_string().contains("does not overlap hole 0"), "{err}");
}

#[test]
fn every_constructor_that_takes_a_setup_validates_it() {
    // A G < 0 flips every response: Sweep::new accepted it.
    let mut setup = Setup::paper();
    setup.gravitational_constant = -setup.gravitational_constant;
    let angles = 8;
    let coefficients = vec![vec![vec![Complex64::new(1e-12, 0.0); angles / 2 + 1]; 2]];
    let err = Sweep::new(setup.clone(), vec![0.3], coefficients.clone(), angles).unwrap_err();
    assert_eq!(field_named(err), "gravitational_constant");
    let configs = ["CCW-CW".to_string()];
    let res = Resolution::default();
    let err = SweepGrid::new(&setup, &res, &configs, &[2], &[0.3]).unwrap_err();
    assert_eq!(field_named(err), "gravitational_constant");
    let err = Engine::new(setup.clone(), res).unwrap_err();
    assert_eq!(field_named(err), "gravitational_constant");
    // And the functions that compute with the setup's G.
    let c = Complex64::new(1e-12, 0.0);
    let err = rotor_gravitational_wave_power(&setup, 0, 100.0).unwrap_err();
    assert_eq!(field_named(err), "gravitational_constant");
    let g = setup.gravitational_constant;
    let err = Response::new(&setup.detector, g, 2, c).unwrap_err();
    assert_eq!(field_named(err), "gravitational_constant");
    // The valid setup still builds a sweep.
    Sweep::new(Setup::paper(), vec![0.3], coefficients, angles).unwrap();
}
