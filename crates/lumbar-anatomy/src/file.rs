//! The subject file format (TOML, schema 1) and its validation into a [`Subject`].
//!
//! The file mirrors the format exactly: plain numbers with units in their names, names instead
//! of ids, a `source` on every item that carries numbers. Coordinates are inches on the
//! thesis's axes (+x posterior, +y superior) with any origin; `[frame] hip_joint_centre` gives
//! the hip joint centre in the same coordinates, and validation moves the origin there.

use serde::{Deserialize, Serialize};

use lumbar_geom::{Angle, COINCIDENT_IN, Inches, Point2, Pounds, SquareInches};

use crate::error::AnatomyError;
use crate::ids::{
    Body, Level, LevelSet, MuscleGroup, MuscleId, PerLevel, PointId, StrandId, crosses,
};
use crate::subject::{
    Anthropometry, AttachmentPoint, LevelGeometry, Ligament, LigamentStrand, LoadModel,
    MIN_LIGAMENT_LEVER_ARM_IN, Mass, ModelLimits, Muscle, Strand, Subject,
};

/// The schema this version reads and writes.
pub const SCHEMA: u32 = 1;

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SubjectFile {
    schema: u32,
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    anthropometry: Option<AnthropometryEntry>,
    frame: FrameEntry,
    model: ModelEntry,
    load: LoadEntry,
    level: Vec<LevelEntry>,
    point: Vec<PointEntry>,
    mass: Vec<MassEntry>,
    muscle: Vec<MuscleEntry>,
    ligament: LigamentEntry,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct XyIn {
    x_in: f64,
    y_in: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct AnthropometryEntry {
    stature_mm: f64,
    body_mass_kg: f64,
    source: String,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct FrameEntry {
    hip_joint_centre: XyIn,
    source: String,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct ModelEntry {
    reaction_fraction_limit: f64,
    source: String,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct LoadEntry {
    hip_shoulder_length_in: f64,
    source: String,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct LevelEntry {
    level: String,
    center_of_rotation: XyIn,
    disc_inclination_deg: f64,
    wedge_initial_deg: f64,
    wedge_terminal_deg: f64,
    disc_depth_in: f64,
    source: String,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct PointEntry {
    name: String,
    body: String,
    x_in: f64,
    y_in: f64,
    source: String,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct MassEntry {
    name: String,
    point: String,
    weight_lb: f64,
    source: String,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct MuscleEntry {
    name: String,
    group: MuscleGroup,
    source: String,
    #[serde(default)]
    strand: Vec<StrandEntry>,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct StrandEntry {
    name: String,
    from: String,
    to: String,
    area_in2: f64,
    levels: Vec<String>,
    #[serde(default, skip_serializing_if = "is_zero")]
    line_rotation_deg: f64,
    source: String,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct LigamentEntry {
    name: String,
    source: String,
    strand: Vec<LigamentStrandEntry>,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct LigamentStrandEntry {
    name: String,
    from: String,
    to: String,
    levels: Vec<String>,
    source: String,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// Largest |angle| accepted for a disc inclination, in degrees: a disc bisector steeper than
/// this is not a lumbar disc in the erect stance.
const MAX_DISC_INCLINATION_DEG: f64 = 80.0;
/// Largest |angle| accepted for a disc wedge half-angle, in degrees.
const MAX_WEDGE_DEG: f64 = 30.0;
/// Largest |rotation| of a strand's line of action (eq. B.33b), in degrees.
const MAX_LINE_ROTATION_DEG: f64 = 89.0;
/// The statures a subject file may state, mm: beyond any adult's (the scaling command asks for
/// a plausible one, `crate::scale`).
const FILE_STATURE_MM: (f64, f64) = (500.0, 2500.0);
/// The body masses a subject file may state, kg.
const FILE_BODY_MASS_KG: (f64, f64) = (10.0, 400.0);

impl Subject {
    /// Parses and validates a subject file (TOML, schema 1).
    ///
    /// ```
    /// let text = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/subjects/reference.toml"));
    /// let subject = lumbar_anatomy::Subject::from_toml_str(text).unwrap();
    /// assert_eq!(subject.muscles().len(), 11);
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Subject, AnatomyError> {
        let file: SubjectFile = toml::from_str(text)?;
        file.validate()
    }

    /// Writes the subject as a subject file that [`Subject::from_toml_str`] reads back into an
    /// equal subject. Coordinates are written with the hip joint centre as origin.
    pub fn to_toml_string(&self) -> String {
        // Serialising plain data with string keys cannot fail.
        toml::to_string(&SubjectFile::from_subject(self)).unwrap_or_default()
    }
}

struct Checker;

impl Checker {
    fn finite(field: impl Fn() -> String, value: f64) -> Result<f64, AnatomyError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(AnatomyError::NonFinite {
                field: field(),
                value,
            })
        }
    }

    fn positive(field: impl Fn() -> String, value: f64) -> Result<f64, AnatomyError> {
        let value = Self::finite(&field, value)?;
        if value > 0.0 {
            Ok(value)
        } else {
            Err(AnatomyError::OutOfRange {
                field: field(),
                value,
                valid: "a number > 0",
            })
        }
    }

    fn within(
        field: impl Fn() -> String,
        value: f64,
        range: (f64, f64),
        valid: &'static str,
    ) -> Result<f64, AnatomyError> {
        let value = Self::finite(&field, value)?;
        if (range.0..=range.1).contains(&value) {
            Ok(value)
        } else {
            Err(AnatomyError::OutOfRange {
                field: field(),
                value,
                valid,
            })
        }
    }

    fn non_negative(field: impl Fn() -> String, value: f64) -> Result<f64, AnatomyError> {
        let value = Self::finite(&field, value)?;
        if value >= 0.0 {
            Ok(value)
        } else {
            Err(AnatomyError::OutOfRange {
                field: field(),
                value,
                valid: "a number >= 0",
            })
        }
    }

    fn angle(
        field: impl Fn() -> String,
        deg: f64,
        max: f64,
        valid: &'static str,
    ) -> Result<Angle, AnatomyError> {
        let deg = Self::finite(&field, deg)?;
        if deg.abs() <= max {
            Ok(Angle::from_degrees(deg))
        } else {
            Err(AnatomyError::OutOfRange {
                field: field(),
                value: deg,
                valid,
            })
        }
    }

    fn point(field: impl Fn() -> String, xy: XyIn, origin: Point2) -> Result<Point2, AnatomyError> {
        let x = Self::finite(|| format!("{}.x_in", field()), xy.x_in)?;
        let y = Self::finite(|| format!("{}.y_in", field()), xy.y_in)?;
        Ok(Point2::new(x - origin.x, y - origin.y))
    }
}

fn level_names() -> String {
    Level::ALL.map(Level::name).join(", ")
}

fn parse_levels(field: &str, names: &[String]) -> Result<LevelSet, AnatomyError> {
    let mut set = LevelSet::EMPTY;
    for (i, name) in names.iter().enumerate() {
        let level = Level::from_name(name).ok_or_else(|| AnatomyError::UnknownName {
            field: format!("{field}.levels[{i}]"),
            kind: "level",
            name: name.clone(),
            known: level_names(),
        })?;
        if set.contains(level) {
            return Err(AnatomyError::DuplicateName {
                field: format!("{field}.levels[{i}]"),
                name: name.clone(),
            });
        }
        set = set.with(level);
    }
    if set.is_empty() {
        return Err(AnatomyError::NoLevels {
            field: field.to_owned(),
        });
    }
    Ok(set)
}

impl SubjectFile {
    pub(crate) fn validate(self) -> Result<Subject, AnatomyError> {
        if self.schema != SCHEMA {
            return Err(AnatomyError::UnsupportedSchema { found: self.schema });
        }
        let origin = Checker::point(
            || "frame.hip_joint_centre".into(),
            self.frame.hip_joint_centre,
            Point2::ORIGIN,
        )?;

        let reaction_fraction_limit = Checker::positive(
            || "model.reaction_fraction_limit".into(),
            self.model.reaction_fraction_limit,
        )?;
        let hip_shoulder_length = Checker::positive(
            || "load.hip_shoulder_length_in".into(),
            self.load.hip_shoulder_length_in,
        )?;

        let levels = self.validate_levels(origin)?;
        let points = self.validate_points(origin)?;
        let find_point = |field: String, name: &str| -> Result<PointId, AnatomyError> {
            points
                .iter()
                .position(|p: &AttachmentPoint| p.name == name)
                .map(|i| PointId(i as u16))
                .ok_or_else(|| AnatomyError::UnknownName {
                    field,
                    kind: "point",
                    name: name.to_owned(),
                    known: known_list(points.iter().map(|p| p.name.as_str())),
                })
        };

        let mut masses = Vec::with_capacity(self.mass.len());
        for (i, m) in self.mass.iter().enumerate() {
            let field = || format!("mass[{i}] `{}`", m.name);
            if masses.iter().any(|x: &Mass| x.name == m.name) {
                return Err(AnatomyError::DuplicateName {
                    field: format!("mass[{i}].name"),
                    name: m.name.clone(),
                });
            }
            let weight = Checker::non_negative(|| format!("{}.weight_lb", field()), m.weight_lb)?;
            masses.push(Mass {
                name: m.name.clone(),
                center_of_mass: find_point(format!("{}.point", field()), &m.point)?,
                weight: Pounds(weight),
                source: m.source.clone(),
            });
        }

        // A strand's ends, checked for distinctness, and its level pattern against the bodies.
        let strand_ends = |field: &str,
                           from: &str,
                           to: &str,
                           levels: &[String]|
         -> Result<(PointId, PointId, LevelSet), AnatomyError> {
            let a = find_point(format!("{field}.from"), from)?;
            let b = find_point(format!("{field}.to"), to)?;
            let (pa, pb) = (&points[a.index()], &points[b.index()]);
            let length_in = pa.upright.distance(pb.upright);
            if length_in < COINCIDENT_IN {
                return Err(AnatomyError::ZeroLengthStrand {
                    field: field.to_owned(),
                    from: from.to_owned(),
                    to: to.to_owned(),
                    length_in,
                });
            }
            let set = parse_levels(field, levels)?;
            for level in set.iter() {
                if !crosses(pa.body, pb.body, level) {
                    let crossed: Vec<&str> = Level::ALL
                        .into_iter()
                        .filter(|&l| crosses(pa.body, pb.body, l))
                        .map(Level::name)
                        .collect();
                    return Err(AnatomyError::LevelNotCrossed {
                        field: field.to_owned(),
                        ends: format!(
                            "from `{from}` ({}) to `{to}` ({})",
                            pa.body.name(),
                            pb.body.name()
                        ),
                        level: level.name(),
                        crossed: if crossed.is_empty() {
                            "none".to_owned()
                        } else {
                            crossed.join(", ")
                        },
                    });
                }
            }
            Ok((a, b, set))
        };

        let mut muscles: Vec<Muscle> = Vec::with_capacity(self.muscle.len());
        let mut strands: Vec<Strand> = Vec::new();
        for (mi, m) in self.muscle.iter().enumerate() {
            let mfield = format!("muscle[{mi}] `{}`", m.name);
            if muscles.iter().any(|x| x.name == m.name) {
                return Err(AnatomyError::DuplicateName {
                    field: format!("muscle[{mi}].name"),
                    name: m.name.clone(),
                });
            }
            if m.strand.is_empty() {
                return Err(AnatomyError::MuscleWithoutStrand {
                    field: mfield,
                    muscle: m.name.clone(),
                });
            }
            let muscle_id = MuscleId(mi as u16);
            let mut ids = Vec::with_capacity(m.strand.len());
            for (si, s) in m.strand.iter().enumerate() {
                let field = format!("{mfield}.strand[{si}] `{}`", s.name);
                if m.strand[..si].iter().any(|x| x.name == s.name) {
                    return Err(AnatomyError::DuplicateName {
                        field: format!("{mfield}.strand[{si}].name"),
                        name: s.name.clone(),
                    });
                }
                let area = Checker::positive(|| format!("{field}.area_in2"), s.area_in2)?;
                let line_rotation = Checker::angle(
                    || format!("{field}.line_rotation_deg"),
                    s.line_rotation_deg,
                    MAX_LINE_ROTATION_DEG,
                    "|angle| <= 89 degrees (the fascia's epsilon is 10-20, eq. B.33b)",
                )?;
                let (from, to, levels) = strand_ends(&field, &s.from, &s.to, &s.levels)?;
                ids.push(StrandId(strands.len() as u16));
                strands.push(Strand {
                    name: s.name.clone(),
                    muscle: muscle_id,
                    from,
                    to,
                    area: SquareInches(area),
                    levels,
                    line_rotation,
                    source: s.source.clone(),
                });
            }
            muscles.push(Muscle {
                name: m.name.clone(),
                group: m.group,
                strands: ids,
                source: m.source.clone(),
            });
        }
        for group in MuscleGroup::ALL {
            if !muscles.iter().any(|m| m.group == group) {
                return Err(AnatomyError::EmptyGroup {
                    group,
                    number: group.thesis_number(),
                });
            }
        }

        let ligament = self.validate_ligament(&strand_ends)?;
        // Strand k's tension comes from the moment at level k divided by its lever arm there
        // (eqs. B.47-B.63): a line through that level's centre of rotation leaves nothing to
        // divide by at the disc centre in the erect stance.
        for (k, strand) in ligament.strands.iter().enumerate() {
            let (a, b) = (
                points[strand.from.index()].upright,
                points[strand.to.index()].upright,
            );
            let Some(unit) = (b - a).normalized() else {
                unreachable!("strand ends were checked distinct")
            };
            let lever_arm_in = (a - levels[Level::ALL[k]].center_of_rotation).cross(unit);
            if lever_arm_in.abs() < MIN_LIGAMENT_LEVER_ARM_IN || !lever_arm_in.is_finite() {
                return Err(AnatomyError::LigamentLeverArm {
                    field: format!("ligament `{}`.strand[{k}] `{}`", ligament.name, strand.name),
                    level: Level::ALL[k].name(),
                    lever_arm_in,
                    minimum_in: MIN_LIGAMENT_LEVER_ARM_IN,
                });
            }
        }

        let anthropometry = match self.anthropometry {
            None => None,
            Some(a) => Some(Anthropometry {
                stature_mm: Checker::within(
                    || "anthropometry.stature_mm".into(),
                    a.stature_mm,
                    FILE_STATURE_MM,
                    "a stature of 500 to 2500 mm",
                )?,
                body_mass_kg: Checker::within(
                    || "anthropometry.body_mass_kg".into(),
                    a.body_mass_kg,
                    FILE_BODY_MASS_KG,
                    "a body mass of 10 to 400 kg",
                )?,
                source: a.source,
            }),
        };

        Ok(Subject {
            name: self.name,
            description: self.description,
            anthropometry,
            frame_source: self.frame.source,
            levels,
            points,
            muscles,
            strands,
            ligament,
            masses,
            load: LoadModel {
                hip_shoulder_length: Inches(hip_shoulder_length),
                source: self.load.source,
            },
            model: ModelLimits {
                reaction_fraction_limit,
                source: self.model.source,
            },
        })
    }

    fn validate_levels(&self, origin: Point2) -> Result<PerLevel<LevelGeometry>, AnatomyError> {
        if self.level.len() != 5 {
            return Err(AnatomyError::LevelTable {
                problem: format!("found {} `[[level]]` entries", self.level.len()),
            });
        }
        let mut found: [Option<LevelGeometry>; 5] = Default::default();
        for (i, e) in self.level.iter().enumerate() {
            let level = Level::from_name(&e.level).ok_or_else(|| AnatomyError::UnknownName {
                field: format!("level[{i}].level"),
                kind: "level",
                name: e.level.clone(),
                known: level_names(),
            })?;
            let field = |f: &str| format!("level[{i}] `{}`.{f}", e.level);
            if found[level.index()].is_some() {
                return Err(AnatomyError::LevelTable {
                    problem: format!("{} is given twice", level.name()),
                });
            }
            found[level.index()] = Some(LevelGeometry {
                center_of_rotation: Checker::point(
                    || field("center_of_rotation"),
                    e.center_of_rotation,
                    origin,
                )?,
                disc_inclination: Checker::angle(
                    || field("disc_inclination_deg"),
                    e.disc_inclination_deg,
                    MAX_DISC_INCLINATION_DEG,
                    "|angle| <= 80 degrees",
                )?,
                wedge_initial: Checker::angle(
                    || field("wedge_initial_deg"),
                    e.wedge_initial_deg,
                    MAX_WEDGE_DEG,
                    "|angle| <= 30 degrees",
                )?,
                wedge_terminal: Checker::angle(
                    || field("wedge_terminal_deg"),
                    e.wedge_terminal_deg,
                    MAX_WEDGE_DEG,
                    "|angle| <= 30 degrees",
                )?,
                disc_depth: Inches(Checker::positive(
                    || field("disc_depth_in"),
                    e.disc_depth_in,
                )?),
                source: e.source.clone(),
            });
        }
        // Five entries, no repeats, all known: every slot is filled.
        let levels = found.map(|g| g.unwrap_or_else(|| unreachable!("five distinct levels")));
        // Neighbouring centres of rotation must be distinct: appendix A divides by D_i.
        for l in Level::ALL.into_iter().take(4) {
            let below = l.below().unwrap_or(l);
            let d = levels[l.index()]
                .center_of_rotation
                .distance(levels[below.index()].center_of_rotation);
            if d < COINCIDENT_IN {
                return Err(AnatomyError::OutOfRange {
                    field: format!("level `{l}`.center_of_rotation"),
                    value: d,
                    valid: "a distance > 0.0001 in from the centre of rotation below (eq. A.1)",
                });
            }
        }
        Ok(PerLevel(levels))
    }

    fn validate_points(&self, origin: Point2) -> Result<Vec<AttachmentPoint>, AnatomyError> {
        let mut points: Vec<AttachmentPoint> = Vec::with_capacity(self.point.len());
        for (i, p) in self.point.iter().enumerate() {
            if points.iter().any(|q| q.name == p.name) {
                return Err(AnatomyError::DuplicateName {
                    field: format!("point[{i}].name"),
                    name: p.name.clone(),
                });
            }
            let body = Body::from_name(&p.body).ok_or_else(|| AnatomyError::UnknownName {
                field: format!("point[{i}] `{}`.body", p.name),
                kind: "body",
                name: p.body.clone(),
                known: Body::ALL.map(Body::name).join(", "),
            })?;
            let upright = Checker::point(
                || format!("point[{i}] `{}`", p.name),
                XyIn {
                    x_in: p.x_in,
                    y_in: p.y_in,
                },
                origin,
            )?;
            points.push(AttachmentPoint {
                name: p.name.clone(),
                body,
                upright,
                source: p.source.clone(),
            });
        }
        Ok(points)
    }

    fn validate_ligament(
        &self,
        strand_ends: &impl Fn(
            &str,
            &str,
            &str,
            &[String],
        ) -> Result<(PointId, PointId, LevelSet), AnatomyError>,
    ) -> Result<Ligament, AnatomyError> {
        let lig = &self.ligament;
        if lig.strand.len() != 5 {
            return Err(AnatomyError::LigamentPattern {
                field: format!("ligament `{}`.strand", lig.name),
                problem: format!("found {} strands", lig.strand.len()),
            });
        }
        let mut strands = Vec::with_capacity(5);
        for (k, s) in lig.strand.iter().enumerate() {
            let field = format!("ligament `{}`.strand[{k}] `{}`", lig.name, s.name);
            let (from, to, levels) = strand_ends(&field, &s.from, &s.to, &s.levels)?;
            let own = Level::ALL[k];
            if !levels.contains(own) {
                return Err(AnatomyError::LigamentPattern {
                    field,
                    problem: format!("strand {} does not act at its own level {own}", k + 1),
                });
            }
            if let Some(above) = levels.iter().find(|l| l.index() < k) {
                return Err(AnatomyError::LigamentPattern {
                    field,
                    problem: format!(
                        "strand {} acts at {above}, above its own level {own}",
                        k + 1
                    ),
                });
            }
            strands.push(LigamentStrand {
                name: s.name.clone(),
                from,
                to,
                levels,
                source: s.source.clone(),
            });
        }
        let strands: [LigamentStrand; 5] = strands
            .try_into()
            .unwrap_or_else(|_| unreachable!("five strands were checked"));
        Ok(Ligament {
            name: lig.name.clone(),
            strands,
            source: lig.source.clone(),
        })
    }

    fn from_subject(s: &Subject) -> SubjectFile {
        let xy = |p: Point2| XyIn {
            x_in: p.x,
            y_in: p.y,
        };
        let names = |set: LevelSet| set.iter().map(|l| l.name().to_owned()).collect();
        let point_name = |id: PointId| s.point(id).name.clone();
        SubjectFile {
            schema: SCHEMA,
            name: s.name.clone(),
            description: s.description.clone(),
            anthropometry: s.anthropometry.as_ref().map(|a| AnthropometryEntry {
                stature_mm: a.stature_mm,
                body_mass_kg: a.body_mass_kg,
                source: a.source.clone(),
            }),
            frame: FrameEntry {
                hip_joint_centre: XyIn {
                    x_in: 0.0,
                    y_in: 0.0,
                },
                source: s.frame_source.clone(),
            },
            model: ModelEntry {
                reaction_fraction_limit: s.model.reaction_fraction_limit,
                source: s.model.source.clone(),
            },
            load: LoadEntry {
                hip_shoulder_length_in: s.load.hip_shoulder_length.0,
                source: s.load.source.clone(),
            },
            level: s
                .levels
                .iter()
                .map(|(l, g)| LevelEntry {
                    level: l.name().to_owned(),
                    center_of_rotation: xy(g.center_of_rotation),
                    disc_inclination_deg: g.disc_inclination.degrees_for_round_trip(),
                    wedge_initial_deg: g.wedge_initial.degrees_for_round_trip(),
                    wedge_terminal_deg: g.wedge_terminal.degrees_for_round_trip(),
                    disc_depth_in: g.disc_depth.0,
                    source: g.source.clone(),
                })
                .collect(),
            point: s
                .points
                .iter()
                .map(|p| PointEntry {
                    name: p.name.clone(),
                    body: p.body.name().to_owned(),
                    x_in: p.upright.x,
                    y_in: p.upright.y,
                    source: p.source.clone(),
                })
                .collect(),
            mass: s
                .masses
                .iter()
                .map(|m| MassEntry {
                    name: m.name.clone(),
                    point: point_name(m.center_of_mass),
                    weight_lb: m.weight.0,
                    source: m.source.clone(),
                })
                .collect(),
            muscle: s
                .muscles
                .iter()
                .map(|m| MuscleEntry {
                    name: m.name.clone(),
                    group: m.group,
                    source: m.source.clone(),
                    strand: m
                        .strands
                        .iter()
                        .map(|&id| {
                            let st = s.strand(id);
                            StrandEntry {
                                name: st.name.clone(),
                                from: point_name(st.from),
                                to: point_name(st.to),
                                area_in2: st.area.0,
                                levels: names(st.levels),
                                line_rotation_deg: st.line_rotation.degrees_for_round_trip(),
                                source: st.source.clone(),
                            }
                        })
                        .collect(),
                })
                .collect(),
            ligament: LigamentEntry {
                name: s.ligament.name.clone(),
                source: s.ligament.source.clone(),
                strand: s
                    .ligament
                    .strands
                    .iter()
                    .map(|st| LigamentStrandEntry {
                        name: st.name.clone(),
                        from: point_name(st.from),
                        to: point_name(st.to),
                        levels: names(st.levels),
                        source: st.source.clone(),
                    })
                    .collect(),
            },
        }
    }
}

fn known_list<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let names: Vec<&str> = names.collect();
    const SHOWN: usize = 12;
    if names.len() > SHOWN {
        format!(
            "{}, ... ({} in all)",
            names[..SHOWN].join(", "),
            names.len()
        )
    } else {
        names.join(", ")
    }
}

/// A subject being edited: its file form, with coordinates in the subject's frame (origin at
/// the hip joint centre). [`Subject::edit`] validates the result like any subject file, so an
/// edit cannot produce a subject that a file could not.
#[derive(Clone, Debug)]
pub struct SubjectDraft {
    file: SubjectFile,
}

impl SubjectDraft {
    /// Moves the hip joint centre by `delta` (inches) relative to the rest of the anatomy;
    /// the origin moves with it, so every other location changes by `-delta`.
    pub fn move_hip_joint_centre(&mut self, delta: lumbar_geom::Vec2) {
        let h = &mut self.file.frame.hip_joint_centre;
        h.x_in += delta.x;
        h.y_in += delta.y;
    }

    /// The upright location of the point named `name`, if there is one.
    pub fn point(&self, name: &str) -> Option<Point2> {
        let hip = self.file.frame.hip_joint_centre;
        self.file
            .point
            .iter()
            .find(|p| p.name == name)
            .map(|p| Point2::new(p.x_in - hip.x_in, p.y_in - hip.y_in))
    }

    /// Moves the point named `name` to `upright` (in the subject's frame). Returns whether
    /// such a point exists.
    pub fn set_point(&mut self, name: &str, upright: Point2) -> bool {
        let hip = self.file.frame.hip_joint_centre;
        match self.file.point.iter_mut().find(|p| p.name == name) {
            Some(p) => {
                p.x_in = upright.x + hip.x_in;
                p.y_in = upright.y + hip.y_in;
                true
            }
            None => false,
        }
    }

    /// Sets the weight of the mass named `name`. Returns whether such a mass exists.
    pub fn set_mass_weight(&mut self, name: &str, weight: Pounds) -> bool {
        match self.file.mass.iter_mut().find(|m| m.name == name) {
            Some(m) => {
                m.weight_lb = weight.0;
                true
            }
            None => false,
        }
    }

    /// The names of the masses.
    pub fn mass_names(&self) -> Vec<String> {
        self.file.mass.iter().map(|m| m.name.clone()).collect()
    }

    /// Sets the distance from the hip to the shoulder along the hip-shoulder line.
    pub fn set_hip_shoulder_length(&mut self, length: Inches) {
        self.file.load.hip_shoulder_length_in = length.0;
    }

    /// Multiplies every length by `factor` about the hip joint centre (the frame's origin):
    /// points, centres of rotation, disc depths and the hip-shoulder length. Angles keep
    /// their values, so the shape is the same at another size.
    pub fn scale_lengths(&mut self, factor: f64) {
        let f = &mut self.file;
        let h = f.frame.hip_joint_centre;
        let scaled = |p: XyIn| XyIn {
            x_in: h.x_in + factor * (p.x_in - h.x_in),
            y_in: h.y_in + factor * (p.y_in - h.y_in),
        };
        for p in &mut f.point {
            let q = scaled(XyIn {
                x_in: p.x_in,
                y_in: p.y_in,
            });
            (p.x_in, p.y_in) = (q.x_in, q.y_in);
        }
        for l in &mut f.level {
            l.center_of_rotation = scaled(l.center_of_rotation);
            l.disc_depth_in *= factor;
        }
        f.load.hip_shoulder_length_in *= factor;
    }

    /// Multiplies every mass's weight by `factor` (each keeps its fraction of the body mass),
    /// and the body mass of `[anthropometry]` with them.
    pub fn scale_masses(&mut self, factor: f64) {
        for m in &mut self.file.mass {
            m.weight_lb *= factor;
        }
        if let Some(a) = &mut self.file.anthropometry {
            a.body_mass_kg *= factor;
        }
    }

    /// Multiplies every muscle strand's cross-sectional area by `factor`.
    pub fn scale_areas(&mut self, factor: f64) {
        for st in self.file.muscle.iter_mut().flat_map(|m| &mut m.strand) {
            st.area_in2 *= factor;
        }
    }

    /// Sets the subject's stature and body mass, with their source.
    pub fn set_anthropometry(&mut self, stature_mm: f64, body_mass_kg: f64, source: &str) {
        self.file.anthropometry = Some(AnthropometryEntry {
            stature_mm,
            body_mass_kg,
            source: source.to_owned(),
        });
    }

    /// Sets the subject's name.
    pub fn set_name(&mut self, name: &str) {
        self.file.name = name.to_owned();
    }

    /// Appends `note` to the `source` of every item that carries numbers, so that each says
    /// how it was derived.
    pub fn note_in_every_source(&mut self, note: &str) {
        let f = &mut self.file;
        let sources = std::iter::once(&mut f.frame.source)
            .chain(std::iter::once(&mut f.load.source))
            .chain(f.level.iter_mut().map(|l| &mut l.source))
            .chain(f.point.iter_mut().map(|p| &mut p.source))
            .chain(f.mass.iter_mut().map(|m| &mut m.source))
            .chain(
                f.muscle
                    .iter_mut()
                    .flat_map(|m| &mut m.strand)
                    .map(|s| &mut s.source),
            );
        for s in sources {
            s.push_str("; ");
            s.push_str(note);
        }
    }

    /// Appends a note to the subject's description (say what was calibrated and how).
    pub fn note(&mut self, text: &str) {
        if !self.file.description.is_empty() {
            self.file.description.push_str("; ");
        }
        self.file.description.push_str(text);
    }
}

impl Subject {
    /// A copy of this subject with edits applied, validated as a subject file is.
    ///
    /// ```
    /// # let text = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/subjects/minimal.toml"));
    /// # let subject = lumbar_anatomy::Subject::from_toml_str(text).unwrap();
    /// use lumbar_geom::{Inches, Vec2};
    /// let taller = subject.edit(|d| d.set_hip_shoulder_length(Inches(20.5)))?;
    /// assert_eq!(taller.load().hip_shoulder_length, Inches(20.5));
    /// // Moving the hip 0.5 in down moves everything else 0.5 in up in the subject's frame.
    /// let moved = subject.edit(|d| d.move_hip_joint_centre(Vec2::new(0.0, -0.5)))?;
    /// let (a, b) = (subject.points()[0].upright, moved.points()[0].upright);
    /// assert!((b.y - a.y - 0.5).abs() < 1e-12);
    /// # Ok::<(), lumbar_anatomy::AnatomyError>(())
    /// ```
    pub fn edit(&self, f: impl FnOnce(&mut SubjectDraft)) -> Result<Subject, AnatomyError> {
        let mut draft = SubjectDraft {
            file: SubjectFile::from_subject(self),
        };
        f(&mut draft);
        draft.file.validate()
    }
}
