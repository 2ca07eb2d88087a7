//! Unit tests of the geometry: clouds of bars and discs, and the closed-form fields.

mod bodies {
    use crate::geometry::*;
    use crate::numerics::{AxisRule, BarRule, BodyRule};
    use nalgebra::Vector3;

    fn bar() -> Bar {
        Bar {
            length: 0.5,
            width: 0.01,
            height: 0.012,
            mass: 1.0,
            x: 0.1,
            z: 0.0,
            phase_offset: 0.0,
            eccentricity: [0.0, 0.0],
        }
    }

    #[test]
    fn cloud_keeps_mass_and_second_moments() {
        let rule = BarRule {
            length: AxisRule::new(5, 3),
            width: AxisRule::new(1, 2),
            height: AxisRule::new(1, 2),
        };
        let b = bar();
        let c = b.point_cloud(&rule);
        assert_eq!(c.len(), 60);
        assert!((c.total_mass() - 1.0).abs() < 1e-14);
        let izz: f64 = (0..c.len())
            .map(|i| c.m[i] * (c.x[i].powi(2) + c.y[i].powi(2)))
            .sum();
        assert!((izz - b.moment_of_inertia_z()).abs() < 1e-15);
    }

    #[test]
    fn disc_with_holes_has_the_right_mass_and_inertia() {
        let (radius, height, rho) = (0.1, 0.02, 2700.0);
        let hole = |angle: f64| Hole {
            radius: 0.01,
            distance: 0.06,
            angle,
            fill_density: 0.0,
        };
        let body = Body {
            shape: BodyShape::Cylinder {
                radius,
                inner_radius: 0.0,
                height,
                density: rho,
                holes: vec![hole(0.0), hole(std::f64::consts::PI)],
            },
            x: 0.5,
            y: 0.0,
            z: 0.0,
            phase_offset: 0.0,
        };
        let pi = std::f64::consts::PI;
        let hole_mass = rho * pi * 0.01f64.powi(2) * height;
        let mass = rho * pi * radius * radius * height - 2.0 * hole_mass;
        assert!((body.mass() - mass).abs() < 1e-12 * mass);
        let inertia = 0.5 * rho * pi * radius.powi(4) * height
            - 2.0 * hole_mass * (0.5 * 0.01f64.powi(2) + 0.06f64.powi(2));
        assert!((body.moment_of_inertia_z() - inertia).abs() < 1e-10 * inertia);
        assert!(body.is_half_turn_symmetric(&BodyRule::default()));
        let mut three = body.clone();
        if let BodyShape::Cylinder { holes, .. } = &mut three.shape {
            *holes = (0..3).map(|k| hole(2.0 * pi * k as f64 / 3.0)).collect();
        }
        assert!(!three.is_half_turn_symmetric(&BodyRule::default()));
    }

    #[test]
    fn placing_rotates_counter_clockwise() {
        let cloud = PointCloud {
            x: vec![1.0],
            y: vec![0.0],
            z: vec![0.0],
            m: vec![1.0],
        };
        let mut out = PointCloud::default();
        cloud.place_into(
            std::f64::consts::FRAC_PI_2,
            Vector3::new(0.5, 2.0, 0.0),
            &mut out,
        );
        assert!((out.x[0] - 0.5).abs() < 1e-15);
        assert!((out.y[0] - 3.0).abs() < 1e-15);
    }

    #[test]
    fn the_rods_far_field_is_the_same_to_the_bit_half_a_turn_on() {
        // Every term of the series is even in the rod's direction, and the monopole does not
        // depend on it: turned by exactly half a turn, the rod gives the same bits (the
        // closed form in the bar's frame does not: its turned point rounds differently).
        use crate::geometry::rod::rod_far_field_over_g;
        for (k, distance) in [4.0, 30.0, 3e3, 1e6].into_iter().enumerate() {
            let (s, c) = (0.37 + k as f64).sin_cos();
            let r = [0.3 * distance, -0.9 * distance, 0.2 * distance];
            let one = rod_far_field_over_g(0.5, 2.0, [c, s, 0.0], r).unwrap();
            let other = rod_far_field_over_g(0.5, 2.0, [-c, -s, 0.0], r).unwrap();
            assert_eq!(one, other, "at {distance}");
            assert_eq!(
                one.monopole,
                rod_far_field_over_g(0.5, 2.0, [1.0, 0.0, 0.0], r)
                    .unwrap()
                    .monopole
            );
        }
    }

    #[test]
    fn the_far_field_switch_sits_where_its_truncation_bound_allows() {
        // SERIES_MAX_TERMS terms meet the tolerance at the switch and not 1 % nearer; the
        // series declines points nearer than the switch, and at the rod's centre.
        use crate::geometry::rod::{rod_far_field_over_g, SERIES_MAX_RATIO2, SERIES_MAX_TERMS};
        let bound = |x: f64| x.powi(SERIES_MAX_TERMS as i32) / (1.0 - x) / (0.5 * f64::EPSILON);
        assert!(bound(SERIES_MAX_RATIO2) <= 1.0);
        assert!(bound(1.01 * SERIES_MAX_RATIO2) > 1.0);
        let switch = 0.5 / SERIES_MAX_RATIO2.sqrt();
        assert!((switch - 3.85).abs() < 0.01, "{switch}");
        let u = [1.0, 0.0, 0.0];
        assert!(rod_far_field_over_g(0.5, 1.0, u, [0.0, 1.001 * switch, 0.0]).is_some());
        assert!(rod_far_field_over_g(0.5, 1.0, u, [0.0, 0.999 * switch, 0.0]).is_none());
        assert!(rod_far_field_over_g(0.5, 1.0, u, [0.0; 3]).is_none());
        assert!(rod_far_field_over_g(0.5, 1.0, u, [f64::NAN, 9.0, 0.0]).is_none());
    }
}
