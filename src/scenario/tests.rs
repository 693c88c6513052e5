use super::*;

const MINIMAL: &str = r#"{ "side": 1000.0, "margin": 100.0, "speed": 10.0, "min_turn_radius": 50.0,
        "sensor_range": 1500.0,
        "uavs": [ { "x": 120.0, "y": 300.5, "heading_deg": 90.0, "capacity": [1, 0, 2] } ],
        "locations": [ { "x": 400.0, "y": 410.0, "requirement": [1, 0, 1] } ] }"#;

const SCHEMA: &str = SCENARIO_SCHEMA;

#[test]
fn a_complete_file_reads() {
    let s = Scenario::from_json(MINIMAL).unwrap();
    assert_eq!(s.side, 1000.0);
    assert_eq!(s.sensor_range, 1500.0);
    assert!((s.uavs[0].pose.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert_eq!(s.resource_types(), 3);
}

/// Every field is required: removing any one, at any level, is refused with its name and
/// the path of the object that lacks it; nothing is filled in.
#[test]
fn every_missing_field_is_refused_by_name() {
    let full: serde_json::Value = serde_json::from_str(MINIMAL).unwrap();
    let mut cases = Vec::new();
    for key in full.as_object().unwrap().keys() {
        let mut v = full.clone();
        v.as_object_mut().unwrap().remove(key);
        cases.push((v, key.clone(), String::new()));
    }
    for (list, path) in [("uavs", "uavs[0]"), ("locations", "locations[0]")] {
        for key in full[list][0].as_object().unwrap().keys() {
            let mut v = full.clone();
            v[list][0].as_object_mut().unwrap().remove(key);
            cases.push((v, key.clone(), path.to_string()));
        }
    }
    assert_eq!(cases.len(), 7 + 4 + 3);
    for (value, key, path) in cases {
        let err = Scenario::from_json(&value.to_string())
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(&format!("missing field `{key}`")),
            "{key}: {err}"
        );
        assert!(err.contains(&path), "{key}: {err}");
    }
}

/// The shipped schema lists exactly the fields the reader knows, all of them required, with
/// unknown ones refused, at every level.
#[test]
fn the_shipped_schema_matches_the_reader() {
    let schema: serde_json::Value = serde_json::from_str(SCHEMA).unwrap();
    let full: serde_json::Value = serde_json::from_str(MINIMAL).unwrap();
    let check = |schema: &serde_json::Value, instance: &serde_json::Value, at: &str| {
        let mut properties: Vec<&String> =
            schema["properties"].as_object().unwrap().keys().collect();
        let mut required: Vec<&str> = schema["required"]
            .as_array()
            .unwrap()
            .iter()
            .map(|k| k.as_str().unwrap())
            .collect();
        let mut fields: Vec<&String> = instance.as_object().unwrap().keys().collect();
        properties.sort();
        required.sort();
        fields.sort();
        assert_eq!(properties, fields, "{at}");
        assert_eq!(
            required,
            fields.iter().map(|f| f.as_str()).collect::<Vec<_>>(),
            "{at}"
        );
        assert_eq!(schema["additionalProperties"], false, "{at}");
    };
    check(&schema, &full, "scenario");
    check(&schema["$defs"]["uav"], &full["uavs"][0], "uav");
    check(
        &schema["$defs"]["location"],
        &full["locations"][0],
        "location",
    );
    assert_eq!(schema["properties"]["uavs"]["maxItems"], MAX_UAVS);
    assert_eq!(schema["properties"]["locations"]["maxItems"], MAX_LOCATIONS);
    assert_eq!(schema["properties"]["side"]["maximum"], MAX_LENGTH);
    assert_eq!(schema["properties"]["speed"]["maximum"], MAX_SPEED);
    assert_eq!(
        schema["$defs"]["amounts"]["items"]["maximum"],
        MAX_AMOUNT as u64
    );
    assert_eq!(schema["$defs"]["amounts"]["maxItems"], MAX_RESOURCE_TYPES);
}

#[test]
fn json_round_trip_is_stable() {
    let s = Scenario::from_json(MINIMAL).unwrap();
    let again = Scenario::from_json(&s.to_json()).unwrap();
    assert_eq!(s.to_json(), again.to_json());
}

#[test]
fn sizes_past_the_limits_are_refused_naming_the_field() {
    let mut s = Scenario::from_json(MINIMAL).unwrap();
    s.uavs = vec![s.uavs[0].clone(); MAX_UAVS + 1];
    assert!(s
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("uavs: at most 1000"));
    let mut s = Scenario::from_json(MINIMAL).unwrap();
    s.uavs[0].capacity = vec![0; MAX_RESOURCE_TYPES + 1];
    s.locations[0].requirement = vec![0; MAX_RESOURCE_TYPES + 1];
    assert!(s
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("uavs[0].capacity: has 65"));
    let mut s = Scenario::from_json(MINIMAL).unwrap();
    s.locations[0].requirement[2] = MAX_AMOUNT + 1;
    let e = s.validate().unwrap_err().to_string();
    assert!(
        e.starts_with("locations[0].requirement[2]: must be at most"),
        "{e}"
    );
    let mut s = Scenario::from_json(MINIMAL).unwrap();
    s.speed = 2.0 * MAX_SPEED;
    assert!(s
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("speed: must be at most"));
}

#[test]
fn unknown_field_is_named() {
    let text = MINIMAL.replacen("\"uavs\"", "\"colour\": 1, \"uavs\"", 1);
    let err = Scenario::from_json(&text).unwrap_err().to_string();
    assert!(err.contains("colour"), "{err}");
}

#[test]
fn negative_amount_is_named() {
    let text = MINIMAL.replace("[1, 0, 2]", "[1, -1, 2]");
    let err = Scenario::from_json(&text).unwrap_err().to_string();
    assert!(err.contains("uavs[0].capacity[1]"), "{err}");
}

#[test]
fn mismatched_vector_lengths_are_named() {
    let text = MINIMAL.replace("[1, 0, 1]", "[1, 0]");
    let err = Scenario::from_json(&text).unwrap_err().to_string();
    assert!(err.contains("locations[0].requirement"), "{err}");
}

#[test]
fn bad_numbers_are_named() {
    for (text, field) in [
        (
            MINIMAL.replacen("\"speed\": 10.0", "\"speed\": 0", 1),
            "speed",
        ),
        (
            MINIMAL.replacen("\"min_turn_radius\": 50.0", "\"min_turn_radius\": -5", 1),
            "min_turn_radius",
        ),
        (
            MINIMAL.replacen("\"margin\": 100.0", "\"margin\": 500", 1),
            "margin",
        ),
        (
            MINIMAL.replacen("\"side\": 1000.0", "\"side\": -1", 1),
            "side",
        ),
        (
            MINIMAL.replace("\"x\": 400.0", "\"x\": 1400.0"),
            "locations[0].x",
        ),
    ] {
        let err = Scenario::from_json(&text).unwrap_err().to_string();
        assert!(err.starts_with(field), "{field}: {err}");
    }
}

#[test]
fn nan_and_empty_lists_are_rejected() {
    let mut s = Scenario::from_json(MINIMAL).unwrap();
    s.uavs[0].pose.position.x = f64::NAN;
    assert!(s
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("uavs[0].x"));
    let text = MINIMAL.replace(
        r#"[ { "x": 120.0, "y": 300.5, "heading_deg": 90.0, "capacity": [1, 0, 2] } ]"#,
        "[]",
    );
    assert!(Scenario::from_json(&text)
        .unwrap_err()
        .to_string()
        .starts_with("uavs"));
}
