//! The report behind `lumbar pose --format json` and its text table.

use lumbar_anatomy::Level;
use lumbar_geom::Angle;
use lumbar_kinematics::{PoseReport, flex};
use serde_json::Value;

use crate::common::{deg, reference};

/// The shortest decimal that reads back as exactly `x` (serde_json writes floats with ryu),
/// checked with the standard library's correctly rounded parser (serde_json's own parser is
/// not exact without its `float_roundtrip` feature).
fn exact(x: f64) -> String {
    let text = serde_json::to_string(&x).unwrap();
    assert_eq!(
        text.parse::<f64>().unwrap(),
        x,
        "{text} does not round-trip"
    );
    text
}

#[test]
fn json_has_exactly_the_agreed_shape_and_full_precision() {
    let s = reference();
    let p = flex(&s, deg(46.25), deg(30.0)).unwrap();
    let report = PoseReport::new(&s, &p);
    let text = serde_json::to_string(&report).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    let obj = v.as_object().unwrap();
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["alpha0_deg", "flexion_deg", "levels", "points"]);
    // The two input angles are written as degrees that read back as exactly the same angle.
    for (key, angle) in [("flexion_deg", p.flexion()), ("alpha0_deg", p.alpha0())] {
        let written = text.split(&format!("\"{key}\":")).nth(1).unwrap();
        let written: f64 = written.split([',', '}']).next().unwrap().parse().unwrap();
        assert_eq!(Angle::from_degrees(written), angle, "{key}");
        assert!((written - angle.degrees()).abs() < 1e-12);
    }

    let levels = v["levels"].as_array().unwrap();
    assert_eq!(levels.len(), 5);
    for (entry, l) in levels.iter().zip(Level::ALL) {
        let mut k: Vec<&str> = entry
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        k.sort_unstable();
        assert_eq!(
            k,
            [
                "center_of_rotation_in",
                "compression_unit",
                "disc_inclination_deg",
                "disc_wedge_deg",
                "level",
                "shear_unit"
            ]
        );
        assert_eq!(entry["level"], l.name());
        let c = p.center_of_rotation(l);
        let (sh, co) = (p.shear_unit(l), p.compression_unit(l));
        for (key, x, y) in [
            ("center_of_rotation_in", c.x, c.y),
            ("shear_unit", sh.x, sh.y),
            ("compression_unit", co.x, co.y),
        ] {
            assert!(
                text.contains(&format!("\"{key}\":[{},{}]", exact(x), exact(y))),
                "{l} {key}"
            );
        }
        assert!(text.contains(&format!(
            "\"disc_inclination_deg\":{}",
            exact(p.disc_inclination(l).degrees())
        )));
        assert!(text.contains(&format!(
            "\"disc_wedge_deg\":{}",
            exact(p.disc_wedge(l).degrees())
        )));
    }

    let points = v["points"].as_object().unwrap();
    assert_eq!(points.len(), s.points().len());
    let mut last = 0;
    for (a, q) in s.points().iter().zip(p.points()) {
        assert!(points[&a.name].as_array().unwrap().len() == 2);
        // Full precision, in subject order (serde_json's Value sorts its keys; the text must not).
        let at = text
            .find(&format!("\"{}\":[{},{}]", a.name, exact(q.x), exact(q.y)))
            .unwrap();
        assert!(at > last, "{} out of order", a.name);
        last = at;
    }
}

#[test]
fn text_table_names_every_level_and_point() {
    let s = reference();
    let p = flex(&s, deg(12.0), deg(40.0)).unwrap();
    let text = PoseReport::new(&s, &p).to_string();
    assert!(text.starts_with(
        "posture of `reference` at ALPHA = 40.00 deg (ALPHA_0 = 12.00 deg, hip flexion)"
    ));
    for l in Level::ALL {
        assert!(text.contains(l.name()));
    }
    for a in s.points() {
        assert!(text.contains(&a.name));
    }
    assert_eq!(text.lines().count(), 2 + 5 + 1 + s.points().len());
    let c = p.center_of_rotation(Level::L5S1);
    assert!(text.contains(&format!("{:.4}", c.x)), "rounded to 4 places");
}
