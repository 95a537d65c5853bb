#!/usr/bin/env python3
"""Writes fixtures/invalid/subject-*.toml: one defect each, made from fixtures/subjects/minimal.toml.

Run from the repository root. Each file's first line is `# expect: Variant: text`, which the
tests in crates/lumbar-anatomy/tests/it/invalid.rs (and the CLI tests) check.
"""
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
BASE = (ROOT / "fixtures" / "subjects" / "minimal.toml").read_text()
OUT = ROOT / "fixtures" / "invalid"


def once(text, old, new):
    assert text.count(old) >= 1, old
    return text.replace(old, new, 1)


CASES = [
    # name, expect, what is wrong, edit(text) -> text
    ("syntax-error", "Toml: line", "an unclosed inline table", lambda t: once(t, "x_in = -0.8, y_in = -4.2 }", "x_in = -0.8, y_in = -4.2")),
    ("unknown-field", "Toml: unknown field `area_in_2`", "a typo in a field name", lambda t: once(t, "area_in2 = 1.8", "area_in_2 = 1.8")),
    ("missing-field", "Toml: missing field `disc_depth_in`", "a level without its disc depth", lambda t: once(t, "disc_depth_in = 1.38\n", "")),
    ("wrong-type", "Toml: invalid type", "a number given as a string", lambda t: once(t, "weight_lb = 92.9", 'weight_lb = "92.9"')),
    ("schema-2", "UnsupportedSchema: `schema` is 2", "a schema this version does not read", lambda t: once(t, "schema = 1", "schema = 2")),
    ("nan-coordinate", "NonFinite: `point[0] `ribs`.x_in`", "a NaN coordinate", lambda t: once(t, "x_in = 3.0", "x_in = nan")),
    ("infinite-hip", "NonFinite: `frame.hip_joint_centre.y_in`", "an infinite hip position", lambda t: once(t, "y_in = -4.2 }", "y_in = inf }")),
    ("negative-area", "OutOfRange: `muscle[0] `erector`.strand[0] `superficial`.area_in2` is -1.8", "a negative area", lambda t: once(t, "area_in2 = 1.8", "area_in2 = -1.8")),
    ("zero-area", "OutOfRange: area_in2` is 0", "a zero area", lambda t: once(t, "area_in2 = 1.22", "area_in2 = 0.0")),
    ("negative-weight", "OutOfRange: `mass[0] `upper_body`.weight_lb` is -92.9", "a negative weight", lambda t: once(t, "weight_lb = 92.9", "weight_lb = -92.9")),
    ("zero-disc-depth", "OutOfRange: disc_depth_in` is 0", "a disc of no depth", lambda t: once(t, "disc_depth_in = 1.5\n", "disc_depth_in = 0.0\n")),
    ("zero-shoulder", "OutOfRange: `load.hip_shoulder_length_in` is 0", "a shoulder at the hip", lambda t: once(t, "hip_shoulder_length_in = 19.4", "hip_shoulder_length_in = 0.0")),
    ("negative-reaction-limit", "OutOfRange: `model.reaction_fraction_limit` is -1", "a negative reaction-fraction limit", lambda t: once(t, "reaction_fraction_limit = 1.5", "reaction_fraction_limit = -1.0")),
    ("steep-disc", "OutOfRange: disc_inclination_deg` is 95", "a disc inclined beyond 80 degrees", lambda t: once(t, "disc_inclination_deg = 27.8", "disc_inclination_deg = 95.0")),
    ("wedge-too-large", "OutOfRange: wedge_initial_deg` is 45", "a wedge half-angle of 45 degrees", lambda t: once(t, "wedge_initial_deg = 7.0", "wedge_initial_deg = 45.0")),
    ("rotation-too-large", "OutOfRange: line_rotation_deg` is 120", "a fascia rotated by 120 degrees", lambda t: once(t, "line_rotation_deg = 15.0", "line_rotation_deg = 120.0")),
    ("unknown-body", "UnknownName: unknown body `T12`", "a point on a body the model does not have", lambda t: once(t, 'body = "thorax"', 'body = "T12"')),
    ("unknown-point", "UnknownName: unknown point `rib`", "a strand naming a point that does not exist", lambda t: once(t, 'from = "ribs"', 'from = "rib"')),
    ("unknown-level", "UnknownName: unknown level `L5/L6`", "a level the lumbar spine does not have", lambda t: once(t, 'levels = ["L5/S1"]', 'levels = ["L5/L6"]')),
    ("unknown-group", "Toml: unknown variant `extensors`", "a muscle group outside Table 5.1", lambda t: once(t, 'group = "erector_spinae"', 'group = "extensors"')),
    ("duplicate-point", "DuplicateName: the name `ribs` is used twice", "two points of one name", lambda t: once(t, 'name = "xiphoid"', 'name = "ribs"')),
    ("duplicate-muscle", "DuplicateName: the name `psoas` is used twice", "two muscles of one name", lambda t: once(t, 'name = "rectus"', 'name = "psoas"')),
    ("duplicate-level-in-strand", "DuplicateName: the name `L5/S1` is used twice", "a strand listing a level twice", lambda t: once(t, 'levels = ["L5/S1"]', 'levels = ["L5/S1", "L5/S1"]')),
    ("level-twice", "LevelTable: L1/L2 is given twice", "two entries for one level", lambda t: once(t, 'level = "L2/L3"', 'level = "L1/L2"')),
    ("four-levels", "LevelTable: found 4 `[[level]]` entries", "a level missing", lambda t: t.replace(t[t.index("[[level]]\nlevel = \"L3/L4\""):t.index("[[level]]\nlevel = \"L4/L5\"")], "")),
    ("coincident-centres", "OutOfRange: level `L4/L5`.center_of_rotation", "two centres of rotation at one place", lambda t: once(t, "center_of_rotation = { x_in = -0.35, y_in = 1.26 }", "center_of_rotation = { x_in = 0.0, y_in = 0.0 }")),
    ("zero-length-strand", "ZeroLengthStrand: has length 0 in", "a strand whose ends are one point", lambda t: once(t, 'from = "xiphoid"\nto = "pubis"', 'from = "pubis"\nto = "pubis"')),
    ("coincident-points", "ZeroLengthStrand: the strand from `ribs` to `iliac_crest`", "two distinct points at one place", lambda t: once(t, "x_in = 2.09\ny_in = -0.01", "x_in = 3.0\ny_in = 9.2")),
    ("level-not-crossed", "LevelNotCrossed: is listed at L4/L5, which it does not cross; it crosses: L5/S1", "a multifidus strand listed above its joint", lambda t: once(t, 'levels = ["L5/S1"]', 'levels = ["L4/L5", "L5/S1"]')),
    ("strand-within-one-body", "LevelNotCrossed: it crosses: none", "a strand between two points of the thorax", lambda t: once(t, 'from = "xiphoid"\nto = "pubis"', 'from = "xiphoid"\nto = "ribs"')),
    ("no-levels", "NoLevels: `levels` is empty", "a strand acting nowhere", lambda t: once(t, 'levels = ["L3/L4"]', "levels = []")),
    ("muscle-without-strand", "MuscleWithoutStrand: muscle `fascia` has no strand", "a muscle with no strand", lambda t: t[:t.index("[[muscle.strand]]\nname = \"L3\"")] + t[t.index("[ligament]"):]),
    ("empty-group", "EmptyGroup: muscle group `psoas` (Table 5.1, group 5) has no strand", "no psoas", lambda t: t[:t.index("[[muscle]]\nname = \"psoas\"")] + t[t.index("[[muscle]]\nname = \"rectus\""):]),
    ("ligament-four-strands", "LigamentPattern: found 4 strands", "a midline ligament of four strands", lambda t: t[:t.index("[[ligament.strand]]\nname = \"ML5\"")]),
    ("ligament-not-at-own-level", "LigamentPattern: strand 2 does not act at its own level L2/L3", "strand 2 acting at level 3 only", lambda t: once(t, 'to = "L3_tip"\nlevels = ["L2/L3"]', 'to = "sacrum"\nlevels = ["L3/L4"]')),
    ("ligament-through-centre", "LigamentLeverArm: `ligament `midline`.strand[0] `ML1``: the strand's line passes 5.000e-4 in from the centre of rotation of L1/L2", "strand 1's line 0.0005 in from the L1/L2 centre of rotation", lambda t: once(once(t, "x_in = 2.47\ny_in = 4.48", "x_in = 2.47\ny_in = 5.0905"), "x_in = 1.99\ny_in = 3.29", "x_in = 1.99\ny_in = 5.0905")),
    ("stature-in-metres", "OutOfRange: `anthropometry.stature_mm` is 1.758", "a stature given in metres", lambda t: once(t, "stature_mm = 1758.0", "stature_mm = 1.758")),
    ("nan-body-mass", "NonFinite: `anthropometry.body_mass_kg`", "a NaN body mass", lambda t: once(t, "body_mass_kg = 77.0", "body_mass_kg = nan")),
    ("ligament-above-own-level", "LigamentPattern: strand 4 acts at L3/L4, above its own level L4/L5", "strand 4 acting above its level", lambda t: once(t, 'from = "L4_tip"\nto = "sacrum"\nlevels = ["L4/L5", "L5/S1"]', 'from = "L3_tip"\nto = "sacrum"\nlevels = ["L3/L4", "L4/L5", "L5/S1"]')),
]

for old in OUT.glob("subject-*.toml"):
    old.unlink()
for name, expect, what, edit in CASES:
    text = edit(BASE)
    assert text != BASE, name
    (OUT / f"subject-{name}.toml").write_text(f"# expect: {expect}\n# defect: {what}\n{text}")
print(f"wrote {len(CASES)} files")
