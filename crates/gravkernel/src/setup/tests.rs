//! Unit tests of the setup: the paper's setup and its clearances, the setup file and its
//! schema.

mod experiment {
    use crate::setup::*;

    #[test]
    fn paper_setup_is_valid_and_clears_from_about_260_mm() {
        let s = Setup::paper();
        s.validate().unwrap();
        assert!(s.check_distance(0.29).is_ok());
        let min = s.min_distance(0);
        assert!((min - (0.5 * 8.49e-3 + (0.5f64 * 0.49986).hypot(0.5 * 10.06e-3))).abs() < 1e-3);
        let err = s.check_distance(0.2).unwrap_err();
        assert!(
            err.to_string().contains("bars[0] would hit the detector"),
            "{err}"
        );
        assert!(s.check_distance(f64::NAN).is_err());
        assert!(s.check_distance(-0.3).is_err());
    }

    #[test]
    fn min_distances_are_each_rotors_own() {
        let mut s = Setup::paper();
        s.bars[1].z = 0.05;
        assert_eq!(s.min_distances(), vec![s.min_distance(0), 0.0]);
        assert!(s.min_distances()[0] > 0.25);
    }

    #[test]
    fn a_bar_above_the_detector_never_hits_it() {
        let mut s = Setup::paper();
        s.bars[0].z = 0.05;
        assert_eq!(s.min_distance(0), 0.0);
        assert!(s.clearance(0, 0.01) > 0.0);
    }
}

#[cfg(feature = "serde")]
mod setup_file {
    use crate::setup::*;

    const ISSUE_EXAMPLE: &str = r#"
    [detector]
    length = 1.0
    width = 8.49e-3
    height = 16.97e-3
    mass = 0.6477
    bending_stiffness = 92.924
    quality_factor = 44819

    [[bars]]
    length = 0.49986
    width = 10.06e-3
    height = 10.06e-3
    mass = 0.9708
    x = 0.1
    "#;

    #[test]
    fn the_documented_example_parses() {
        let spec = SetupSpec::from_toml_str(ISSUE_EXAMPLE).unwrap();
        let setup = spec.build().unwrap();
        assert_eq!(setup.bars.len(), 1);
        assert_eq!(setup.bars[0].z, 0.0);
        assert_eq!(setup.gravitational_constant, G_CODATA_2018);
    }

    #[test]
    fn unknown_and_missing_keys_are_named() {
        let typo = ISSUE_EXAMPLE.replace("mass = 0.9708", "mas = 0.9708");
        let err = SetupSpec::from_toml_str(&typo).unwrap_err().to_string();
        assert!(err.contains("mas") && err.contains("bars[0]"), "{err}");
        let missing = ISSUE_EXAMPLE.replace("quality_factor = 44819", "");
        // A beam's own keys are optional in the schema (a test mass has none of them), so
        // their absence is found when the spec is built.
        let err = SetupSpec::from_toml_str(&missing)
            .and_then(|s| s.build())
            .unwrap_err()
            .to_string();
        assert!(err.contains("quality_factor"), "{err}");
        let text = ISSUE_EXAMPLE.replace("mass = 0.9708", "mass = \"heavy\"");
        let err = SetupSpec::from_toml_str(&text).unwrap_err().to_string();
        assert!(err.contains("bars[0].mass"), "{err}");
        let bad = ISSUE_EXAMPLE.replace("mass = 0.9708", "mass = -1.0");
        let err = SetupSpec::from_toml_str(&bad).unwrap().build().unwrap_err();
        assert!(err.to_string().contains("bars[0].mass"), "{err}");
    }

    #[test]
    fn round_trip_through_toml() {
        let spec = SetupSpec::from_setup(&Setup::paper());
        let text = spec.to_toml_string().unwrap();
        let back = SetupSpec::from_toml_str(&text).unwrap();
        assert_eq!(back.build().unwrap(), Setup::paper());
    }

    #[test]
    fn the_yukawa_table_parses_round_trips_and_is_checked() {
        let text = format!("{ISSUE_EXAMPLE}\n[yukawa]\nalpha = -0.5\nrange = 0.02\n");
        let setup = SetupSpec::from_toml_str(&text).unwrap().build().unwrap();
        let yukawa = crate::setup::Yukawa {
            alpha: -0.5,
            range: 0.02,
        };
        assert_eq!(setup.yukawa, Some(yukawa));
        let back = SetupSpec::from_setup(&setup).to_toml_string().unwrap();
        assert!(back.contains("[yukawa]"), "{back}");
        assert_eq!(
            SetupSpec::from_toml_str(&back).unwrap().build().unwrap(),
            setup
        );
        // Without the table: pure Newton, and no table written.
        let newton = SetupSpec::from_toml_str(ISSUE_EXAMPLE)
            .unwrap()
            .build()
            .unwrap();
        assert_eq!(newton.yukawa, None);
        assert!(!SetupSpec::from_setup(&newton)
            .to_toml_string()
            .unwrap()
            .contains("yukawa"));
        // Unknown keys, a missing key and bad values are named.
        let typo = text.replace("range = 0.02", "lambda = 0.02");
        let err = SetupSpec::from_toml_str(&typo).unwrap_err().to_string();
        assert!(err.contains("lambda") && err.contains("yukawa"), "{err}");
        for (bad, field) in [
            ("range = 0.0", "yukawa.range"),
            ("range = -1.0", "yukawa.range"),
            ("range = inf", "yukawa.range"),
        ] {
            let text = text.replace("range = 0.02", bad);
            let err = SetupSpec::from_toml_str(&text)
                .unwrap()
                .build()
                .unwrap_err();
            let err = err.to_string();
            assert!(err.starts_with(field) && err.contains("> 0 m"), "{err}");
        }
        let text = text.replace("alpha = -0.5", "alpha = nan");
        let err = SetupSpec::from_toml_str(&text)
            .unwrap()
            .build()
            .unwrap_err();
        assert!(err.to_string().starts_with("yukawa.alpha"), "{err}");
    }
}

#[cfg(feature = "schema")]
mod schema {
    use crate::setup::*;
    use serde_json::Value;

    fn schema() -> Value {
        serde_json::from_str(&setup_json_schema()).unwrap()
    }

    /// Every object definition of the schema: the root and each of `$defs`.
    fn tables(schema: &Value) -> Vec<(String, &serde_json::Map<String, Value>)> {
        let mut out = vec![("SetupSpec".to_string(), schema.as_object().unwrap())];
        for (name, def) in schema["$defs"].as_object().unwrap() {
            out.push((name.clone(), def.as_object().unwrap()));
        }
        out
    }

    #[test]
    fn every_key_has_a_description_and_a_unit() {
        let schema = schema();
        let mut keys = 0;
        for (table, def) in tables(&schema) {
            assert!(def.contains_key("x-table"), "{table} has no x-table");
            assert!(
                def.contains_key("description"),
                "{table} has no description"
            );
            let properties = def["properties"].as_object().unwrap();
            assert!(!properties.is_empty(), "{table} has no keys");
            for (key, p) in properties {
                let description = p.get("description").and_then(Value::as_str);
                assert!(
                    description.is_some_and(|d| !d.trim().is_empty()),
                    "{table}.{key} has no description"
                );
                let unit = p.get("x-unit").and_then(Value::as_str);
                assert!(
                    unit.is_some_and(|u| !u.is_empty()),
                    "{table}.{key} has no x-unit"
                );
                keys += 1;
            }
        }
        // 2 + 4 top-level keys, 12 detector, 9 bar, 4 hole, 16 body and 2 yukawa keys.
        assert_eq!(keys, 49);
    }

    #[test]
    fn the_schema_names_the_tables_and_the_required_keys() {
        let schema = schema();
        let defs = &schema["$defs"];
        assert_eq!(defs["DetectorSpec"]["x-table"], "[detector]");
        assert_eq!(defs["BarSpec"]["x-table"], "[[bars]]");
        assert_eq!(defs["BodySpec"]["x-table"], "[[bodies]]");
        assert_eq!(defs["HoleSpec"]["x-table"], "[[bodies.holes]]");
        let required = |def: &Value| -> Vec<String> {
            def["required"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_str().unwrap().to_string())
                .collect()
        };
        assert_eq!(required(&schema), ["detector"]);
        // The beam's and the test mass's own keys are required per kind (`x-required-for`).
        assert_eq!(required(&defs["DetectorSpec"]), ["mass"]);
        assert_eq!(
            required(&defs["BarSpec"]),
            ["length", "width", "height", "mass", "x"]
        );
        // Keys keep the order of the struct fields (and so of a written file).
        let detector: Vec<&String> = defs["DetectorSpec"]["properties"]
            .as_object()
            .unwrap()
            .keys()
            .collect();
        assert_eq!(detector[0], "kind");
        assert_eq!(detector[11], "resonance_frequency");
    }

    #[test]
    fn ranges_are_the_ones_validation_checks() {
        let schema = schema();
        let defs = &schema["$defs"];
        assert_eq!(defs["BarSpec"]["properties"]["mass"]["x-unit"], "kg");
        assert_eq!(defs["BarSpec"]["properties"]["mass"]["exclusiveMinimum"], 0);
        assert_eq!(
            schema["properties"]["misalignment_deg"]["exclusiveMaximum"],
            45
        );
        assert_eq!(defs["HoleSpec"]["properties"]["fill_density"]["minimum"], 0);
        assert_eq!(
            defs["BodySpec"]["properties"]["radius"]["x-required-for"][0],
            "cylinder"
        );
        assert_eq!(
            defs["BodySpec"]["properties"]["masses"]["items"]["exclusiveMinimum"],
            0
        );
        assert_eq!(
            schema["properties"]["gravitational_constant"]["default"],
            crate::setup::G_CODATA_2018
        );
        // Descriptions are plain text: no line breaks from the source's wrapping.
        let bar = defs["BarSpec"]["description"].as_str().unwrap();
        assert!(
            bar.contains("vertical axis through") && !bar.contains('\n'),
            "{bar}"
        );
        // A value the schema allows at the edge is one validation accepts, and one past it
        // is refused: mass 0 is refused, a fill density of 0 (an empty hole) is allowed.
        let mut setup = crate::setup::Setup::paper();
        setup.bars[0].mass = 0.0;
        assert!(setup.validate().is_err());
    }
}
