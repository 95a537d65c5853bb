//! The subject's accessors, its summary and its draft edits, on the minimal fixture (13
//! points, one strand per group, one mass), checked against the file by hand.

use lumbar_anatomy::{AnatomyError, Body, Level, MuscleGroup, Subject};
use lumbar_geom::{Inches, Point2, Pounds, Vec2};

const MINIMAL: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../fixtures/subjects/minimal.toml"
));

fn minimal() -> Subject {
    Subject::from_toml_str(MINIMAL).unwrap()
}

#[track_caller]
fn near(p: Point2, x: f64, y: f64) {
    assert!(
        (p.x - x).abs() < 1e-12 && (p.y - y).abs() < 1e-12,
        "{p:?} vs ({x}, {y})"
    );
}

#[test]
fn coordinates_are_moved_to_the_hip() {
    // The file's hip joint centre is (-0.8, -4.2); `ribs` is at (3.0, 9.2) in the file.
    let s = minimal();
    let ribs = s.point(s.point_id("ribs").unwrap());
    assert_eq!(ribs.name, "ribs");
    assert_eq!(ribs.body, Body::Thorax);
    near(ribs.upright, 3.8, 13.4);
    near(s.levels()[Level::L1L2].center_of_rotation, 1.13, 9.29);
    near(s.centers_of_rotation()[Level::L5S1], 0.8, 4.2);
    assert_eq!(s.levels()[Level::L3L4].disc_depth, Inches(1.5));
}

#[test]
fn accessors_by_hand() {
    let s = minimal();
    assert_eq!(s.name(), "minimal");
    assert_eq!(
        s.description(),
        "one strand per group; rounded from the reference subject"
    );
    assert_eq!(s.points().len(), 13);
    assert_eq!(s.point_id("nowhere"), None);
    let sacrum = s.point_id("sacrum").unwrap();
    assert_eq!(s.points()[sacrum.index()].name, "sacrum");
    assert_eq!(s.muscles().len(), 7);
    assert_eq!(s.strands().len(), 7);
    let names: Vec<&str> = s.muscles().iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names[6], "fascia");
    assert_eq!(s.strands_with_ids().count(), 7);
    for (i, (id, st)) in s.strands_with_ids().enumerate() {
        assert_eq!(id.index(), i);
        assert_eq!(s.strand(id), st);
        assert_eq!(s.strand_group(id), s.muscle(st.muscle).group);
        assert_eq!(s.strand_group(id), MuscleGroup::ALL[i]);
    }
    // At L3/L4: the five strands spanning the spine and the fascia's L3 strand, not the
    // multifidus (L5/S1 only).
    let at_l3: Vec<&str> = s
        .strands_at(Level::L3L4)
        .map(|(_, st)| st.name.as_str())
        .collect();
    assert_eq!(at_l3, ["superficial", "pelvic", "QL", "L1", "RA", "L3"]);
    for (id, st) in s.strands_at(Level::L5S1) {
        assert!(st.levels.contains(Level::L5S1));
        assert_eq!(s.strand(id).name, st.name);
    }
    assert_eq!(s.strands_at(Level::L5S1).count(), 6);
    assert_eq!(s.ligament().name, "midline");
    assert_eq!(s.ligament().strands[3].name, "ML4");
    assert_eq!(s.masses().len(), 1);
    assert_eq!(s.masses()[0].weight, Pounds(92.9));
    for l in Level::ALL {
        assert_eq!(s.masses_above(l).count(), 1, "the thorax is above {l}");
    }
    assert_eq!(s.load().hip_shoulder_length, Inches(19.4));
    assert_eq!(s.limits().reaction_fraction_limit, 1.5);
}

#[test]
fn a_mass_on_the_pelvis_is_above_no_level() {
    let text = MINIMAL.replace("point = \"thorax_com\"", "point = \"pubis\"");
    let s = Subject::from_toml_str(&text).unwrap();
    for l in Level::ALL {
        assert_eq!(s.masses_above(l).count(), 0, "{l}");
    }
    assert_eq!(s.summary().body_weight_above_l5s1, Pounds(0.0));
}

#[test]
fn summary_by_hand() {
    let s = minimal();
    let sum = s.summary();
    assert_eq!(sum.name, "minimal");
    let per_body: Vec<usize> = sum.points_per_body.iter().map(|&(_, n)| n).collect();
    assert_eq!(per_body, [3, 2, 1, 1, 1, 1, 4]);
    assert_eq!(sum.points_per_body[6].0, Body::Pelvis);
    assert_eq!(sum.muscles_per_group[MuscleGroup::Obliques], ["fascia"]);
    assert_eq!(sum.area_per_group[MuscleGroup::Psoas].0, 0.492);
    assert_eq!(sum.area_per_group[MuscleGroup::Obliques].0, 3.37);
    assert_eq!(sum.strands_per_level.0, [5, 5, 6, 5, 6]);
    assert_eq!(sum.ligament_strands_per_level.0, [1, 1, 1, 2, 3]);
    assert_eq!(sum.n_strands, 7);
    assert_eq!(sum.body_weight_above_l5s1, Pounds(92.9));
    let text = sum.to_string();
    for line in [
        "subject `minimal`",
        "  thorax     3",
        "  7 obliques              3.370  fascia",
        "  L5/S1    6 + 3",
        "muscle strands: 7",
        "body weight above L5/S1: 92.9 lb",
    ] {
        assert!(text.contains(line), "missing {line:?} in\n{text}");
    }
}

#[test]
fn two_strands_of_a_muscle_add_their_areas() {
    let extra = "\n[[muscle.strand]]\nname = \"second\"\nfrom = \"L1_psoas\"\nto = \"pubis\"\narea_in2 = 0.25\nlevels = [\"L5/S1\"]\nsource = \"test\"\n";
    let psoas = "area_in2 = 0.492\nlevels = [\"L1/L2\", \"L2/L3\", \"L3/L4\", \"L4/L5\", \"L5/S1\"]\nsource = \"thesis ch. 5\"\n";
    let text = MINIMAL.replacen(psoas, &format!("{psoas}{extra}"), 1);
    assert_ne!(text, MINIMAL, "the psoas block was found");
    let s = Subject::from_toml_str(&text).unwrap();
    assert_eq!(s.summary().area_per_group[MuscleGroup::Psoas].0, 0.742);
}

#[test]
fn draft_edits_by_hand() {
    let s = minimal();
    let ribs = s.point(s.point_id("ribs").unwrap()).upright;
    let moved = s
        .edit(|d| {
            assert_eq!(d.point("ribs"), Some(ribs));
            assert_eq!(d.point("nowhere"), None);
            d.move_hip_joint_centre(Vec2::new(0.5, -0.25));
        })
        .unwrap();
    let r = moved.point(moved.point_id("ribs").unwrap()).upright;
    near(r, ribs.x - 0.5, ribs.y + 0.25);

    let edited = s
        .edit(|d| {
            assert!(d.set_point("ribs", Point2::new(4.0, 12.0)));
            assert!(!d.set_point("nowhere", Point2::ORIGIN));
            assert_eq!(d.point("ribs"), Some(Point2::new(4.0, 12.0)));
            assert_eq!(d.mass_names(), ["upper_body"]);
            assert!(d.set_mass_weight("upper_body", Pounds(80.0)));
            assert!(!d.set_mass_weight("lower_body", Pounds(1.0)));
            d.set_hip_shoulder_length(Inches(21.0));
            d.note("ribs moved");
            d.note("weight from a scale");
        })
        .unwrap();
    near(
        edited.point(edited.point_id("ribs").unwrap()).upright,
        4.0,
        12.0,
    );
    assert_eq!(edited.masses()[0].weight, Pounds(80.0));
    assert_eq!(edited.load().hip_shoulder_length, Inches(21.0));
    assert_eq!(
        edited.description(),
        "one strand per group; rounded from the reference subject; ribs moved; weight from a scale"
    );
    let blank = Subject::from_toml_str(&MINIMAL.replace(
        "description = \"one strand per group; rounded from the reference subject\"",
        "description = \"\"",
    ))
    .unwrap();
    let noted = blank.edit(|d| d.note("first")).unwrap();
    assert_eq!(noted.description(), "first");
    // An edit is validated like a file.
    let err = s
        .edit(|d| d.set_hip_shoulder_length(Inches(0.0)))
        .unwrap_err();
    assert!(matches!(err, AnatomyError::OutOfRange { .. }), "{err}");
}

#[test]
fn unknown_points_list_the_known_ones_up_to_twelve() {
    // Thirteen points: twelve shown and the count.
    let err = Subject::from_toml_str(&MINIMAL.replace("point = \"thorax_com\"", "point = \"com\""))
        .unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("unknown point `com`"), "{msg}");
    assert!(msg.contains("ribs, xiphoid, thorax_com"), "{msg}");
    assert!(
        msg.contains("sacrum, iliac_crest, pubis, ... (13 in all)"),
        "{msg}"
    );
    assert!(!msg.contains("pelvic_brim"), "{msg}");
    // Twelve points (the psoas moved from the brim to the pubis): all shown, no count.
    let twelve = MINIMAL
        .replace(
            "[[point]]\nname = \"pelvic_brim\"\nbody = \"pelvis\"\nx_in = -2.92\ny_in = -3.11\nsource = \"rounded from reference.toml psoas_pelvic_brim\"\n",
            "",
        )
        .replace("to = \"pelvic_brim\"", "to = \"pubis\"");
    let s = Subject::from_toml_str(&twelve).unwrap();
    assert_eq!(s.points().len(), 12);
    let err = Subject::from_toml_str(&twelve.replace("point = \"thorax_com\"", "point = \"com\""))
        .unwrap_err();
    let msg = err.to_string();
    assert!(msg.ends_with("ribs, xiphoid, thorax_com, L1_tip, L2_tip, L3_tip, L4_tip, L5_tip, L1_psoas, sacrum, iliac_crest, pubis"), "{msg}");
}

#[test]
fn range_limits_are_inclusive() {
    // |disc inclination| <= 80 deg, |wedge| <= 30 deg, |line rotation| <= 89 deg: the limit
    // itself is accepted, a little more is not.
    for (from, ok, bad) in [
        (
            "disc_inclination_deg = 27.8",
            "disc_inclination_deg = -80.0",
            "disc_inclination_deg = 80.001",
        ),
        (
            "wedge_initial_deg = 7.0",
            "wedge_initial_deg = 30.0",
            "wedge_initial_deg = -30.001",
        ),
        (
            "wedge_terminal_deg = -4.7",
            "wedge_terminal_deg = -30.0",
            "wedge_terminal_deg = 30.5",
        ),
        (
            "line_rotation_deg = 15.0",
            "line_rotation_deg = 89.0",
            "line_rotation_deg = -89.01",
        ),
    ] {
        assert!(MINIMAL.contains(from), "{from}");
        let s = Subject::from_toml_str(&MINIMAL.replace(from, ok));
        assert!(s.is_ok(), "{ok}: {s:?}");
        let err = Subject::from_toml_str(&MINIMAL.replace(from, bad)).unwrap_err();
        assert!(
            matches!(err, AnatomyError::OutOfRange { .. }),
            "{bad}: {err}"
        );
    }
    // A massless part is allowed; a part of negative weight is not.
    let s =
        Subject::from_toml_str(&MINIMAL.replace("weight_lb = 92.9", "weight_lb = 0.0")).unwrap();
    assert_eq!(s.masses()[0].weight, Pounds(0.0));
    assert!(
        Subject::from_toml_str(&MINIMAL.replace("weight_lb = 92.9", "weight_lb = -1e-9")).is_err()
    );
    // A disc depth and an area must be > 0; a tiny positive one is accepted.
    assert!(
        Subject::from_toml_str(&MINIMAL.replace("disc_depth_in = 1.5\n", "disc_depth_in = 1e-9\n"))
            .is_ok()
    );
    assert!(Subject::from_toml_str(&MINIMAL.replace("area_in2 = 0.9", "area_in2 = 1e-9")).is_ok());
    assert!(Subject::from_toml_str(&MINIMAL.replace("area_in2 = 0.9", "area_in2 = -0.9")).is_err());
}

/// The minimal subject with the hip joint centre at the file's origin, so that coordinates
/// are used exactly as written.
fn at_origin() -> String {
    let from = "hip_joint_centre = { x_in = -0.8, y_in = -4.2 }";
    assert!(MINIMAL.contains(from));
    MINIMAL.replace(from, "hip_joint_centre = { x_in = 0.0, y_in = 0.0 }")
}

/// Two points closer than `COINCIDENT_IN` coincide; two exactly that far apart do not (every
/// number below is exact in binary, so the boundary itself is tested).
#[test]
fn coincidence_starts_below_coincident_in() {
    let base = at_origin();
    let psoas = |x: &str| {
        base.replace(
            "name = \"L1_psoas\"\nbody = \"L1\"\nx_in = 0.82\ny_in = 5.44",
            &format!("name = \"L1_psoas\"\nbody = \"L1\"\nx_in = {x}\ny_in = -3.0"),
        )
        .replace(
            "name = \"pelvic_brim\"\nbody = \"pelvis\"\nx_in = -2.92\ny_in = -3.11",
            "name = \"pelvic_brim\"\nbody = \"pelvis\"\nx_in = 0.0\ny_in = -3.0",
        )
    };
    assert_ne!(psoas("1e-4"), base);
    let s = Subject::from_toml_str(&psoas("1e-4")).unwrap();
    let st = &s.strands()[4];
    assert_eq!(
        s.point(st.from).upright.distance(s.point(st.to).upright),
        1e-4
    );
    let err = Subject::from_toml_str(&psoas("0.99e-4")).unwrap_err();
    assert!(
        matches!(err, AnatomyError::ZeroLengthStrand { .. }),
        "{err}"
    );

    // Neighbouring centres of rotation: L4/L5 straight above L5/S1 (the file's origin).
    let centre = |y: &str| {
        base.replace(
            "center_of_rotation = { x_in = -0.35, y_in = 1.26 }",
            &format!("center_of_rotation = {{ x_in = 0.0, y_in = {y} }}"),
        )
    };
    assert_ne!(centre("1e-4"), base);
    let s = Subject::from_toml_str(&centre("1e-4")).unwrap();
    assert_eq!(
        s.levels()[Level::L4L5].center_of_rotation,
        Point2::new(0.0, 1e-4)
    );
    let err = Subject::from_toml_str(&centre("0.99e-4")).unwrap_err();
    assert!(
        matches!(err, AnatomyError::OutOfRange { .. }) && err.to_string().contains("L4/L5"),
        "{err}"
    );
}

/// A midline strand whose line passes exactly `MIN_LIGAMENT_LEVER_ARM_IN` from its level's
/// centre is accepted (the statics accepts the same lever arm); a little closer is refused.
#[test]
fn a_ligament_lever_arm_of_exactly_the_minimum_is_accepted() {
    let text = |x: &str| {
        at_origin()
            .replace(
                "center_of_rotation = { x_in = 0.33, y_in = 5.09 }",
                "center_of_rotation = { x_in = 0.0, y_in = 5.09 }",
            )
            .replace(
                "name = \"L1_tip\"\nbody = \"L1\"\nx_in = 2.47\ny_in = 4.48",
                &format!("name = \"L1_tip\"\nbody = \"L1\"\nx_in = {x}\ny_in = 6.0"),
            )
            .replace(
                "name = \"L2_tip\"\nbody = \"L2\"\nx_in = 1.99\ny_in = 3.29",
                &format!("name = \"L2_tip\"\nbody = \"L2\"\nx_in = {x}\ny_in = 4.0"),
            )
    };
    assert_eq!(lumbar_anatomy::MIN_LIGAMENT_LEVER_ARM_IN, 0.001);
    let s = Subject::from_toml_str(&text("0.001"));
    assert!(s.is_ok(), "{s:?}");
    let err = Subject::from_toml_str(&text("0.000999")).unwrap_err();
    assert!(
        matches!(err, AnatomyError::LigamentLeverArm { .. }),
        "{err}"
    );
}

/// A strand's line rotation is written only where it is not zero: the minimal subject's one
/// rotated strand, the fascia's.
#[test]
fn only_nonzero_line_rotations_are_written() {
    let text = minimal().to_toml_string();
    assert_eq!(text.matches("line_rotation_deg").count(), 1, "{text}");
    assert!(text.contains("line_rotation_deg = 15.0"), "{text}");
}

/// A draft's coordinates are in the subject's frame wherever its hip joint centre has been
/// moved to: `set_point` and `scale_lengths` work about the moved hip.
#[test]
fn draft_edits_after_moving_the_hip() {
    let s = minimal();
    let delta = Vec2::new(0.5, -0.25);
    let pubis = s.point(s.point_id("pubis").unwrap()).upright;
    let edited = s
        .edit(|d| {
            d.move_hip_joint_centre(delta);
            assert!(d.set_point("ribs", Point2::new(4.0, 12.0)));
            assert_eq!(d.point("ribs"), Some(Point2::new(4.0, 12.0)));
        })
        .unwrap();
    near(
        edited.point(edited.point_id("ribs").unwrap()).upright,
        4.0,
        12.0,
    );
    near(
        edited.point(edited.point_id("pubis").unwrap()).upright,
        pubis.x - 0.5,
        pubis.y + 0.25,
    );
    // Doubling every length about the moved hip doubles each point's position from it.
    let doubled = s
        .edit(|d| {
            d.move_hip_joint_centre(delta);
            d.scale_lengths(2.0);
        })
        .unwrap();
    near(
        doubled.point(doubled.point_id("pubis").unwrap()).upright,
        2.0 * (pubis.x - 0.5),
        2.0 * (pubis.y + 0.25),
    );
    let c5 = s.levels()[Level::L5S1].center_of_rotation;
    near(
        doubled.levels()[Level::L5S1].center_of_rotation,
        2.0 * (c5.x - 0.5),
        2.0 * (c5.y + 0.25),
    );
}

/// Scaling the masses scales the stated body mass with them.
#[test]
fn scaling_the_masses_scales_the_stated_body_mass() {
    let s = minimal();
    assert_eq!(s.anthropometry().unwrap().body_mass_kg, 77.0);
    let heavier = s.edit(|d| d.scale_masses(1.25)).unwrap();
    assert_eq!(heavier.anthropometry().unwrap().body_mass_kg, 96.25);
    assert!((heavier.masses()[0].weight.0 - 116.125).abs() < 1e-12);
}

#[test]
fn area_rules_are_found_by_their_names_only() {
    use lumbar_anatomy::scale::AreaRule;
    for (rule, name) in [
        (AreaRule::BodyMassTwoThirds, "mass^(2/3)"),
        (AreaRule::StatureSquared, "stature^2"),
        (AreaRule::Unchanged, "unchanged"),
    ] {
        assert_eq!(rule.name(), name);
        assert_eq!(AreaRule::from_name(name), Some(rule));
    }
    assert_eq!(AreaRule::from_name("mass"), None);
    assert_eq!(AreaRule::from_name(""), None);
}

#[test]
fn a_draft_can_rename_the_subject() {
    let renamed = minimal().edit(|d| d.set_name("minimal, renamed")).unwrap();
    assert_eq!(renamed.name(), "minimal, renamed");
    assert_eq!(renamed.summary().name, "minimal, renamed");
}
