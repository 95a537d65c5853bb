//! SVG pictures of a subject (like the thesis's figures 5.1-5.3 and B.3-B.13) and, later, of
//! its motion. Hand-written SVG: a few lines, circles and labels need no plotting crate.

use std::fmt::Write as _;

use lumbar_anatomy::{Level, MuscleGroup, Subject};
use lumbar_geom::{Angle, Point2, Vec2};

use crate::error::CliError;

/// Pixels per inch.
const SCALE: f64 = 36.0;
/// Margin around the drawing, in pixels.
const MARGIN: f64 = 40.0;
/// Width of the legend column, in pixels.
const LEGEND_W: f64 = 230.0;

/// A colour per muscle group (Table 5.1 order), readable on white and distinct in greyscale.
const GROUP_COLOURS: [&str; 7] = [
    "#c0392b", "#8e44ad", "#2471a3", "#17a589", "#d68910", "#7d6608", "#566573",
];
const LIGAMENT_COLOUR: &str = "#000000";
const JOINT_COLOUR: &str = "#1b4f72";

#[derive(Default)]
pub(crate) struct Scene {
    lines: Vec<(Point2, Point2, &'static str, f64, bool)>,
    dots: Vec<(Point2, &'static str, f64, Option<String>)>,
    title: String,
    notes: Vec<String>,
}

impl Scene {
    fn line(&mut self, a: Point2, b: Point2, colour: &'static str, width: f64, dashed: bool) {
        self.lines.push((a, b, colour, width, dashed));
    }

    fn dot(&mut self, p: Point2, colour: &'static str, r: f64, label: Option<String>) {
        self.dots.push((p, colour, r, label));
    }

    fn bounds(&self) -> (f64, f64, f64, f64) {
        let mut b = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        let mut take = |p: Point2| {
            b.0 = b.0.min(p.x);
            b.1 = b.1.min(p.y);
            b.2 = b.2.max(p.x);
            b.3 = b.3.max(p.y);
        };
        for (a, c, ..) in &self.lines {
            take(*a);
            take(*c);
        }
        for (p, ..) in &self.dots {
            take(*p);
        }
        b
    }

    pub(crate) fn render(&self) -> String {
        let (x0, y0, x1, y1) = self.bounds();
        let w = ((x1 - x0) * SCALE + 2.0 * MARGIN + LEGEND_W)
            .max(2.0 * MARGIN + 8.6 * self.title.len() as f64);
        let h = (y1 - y0) * SCALE + 2.0 * MARGIN + 40.0;
        // +x posterior is drawn to the right, so the subject faces left; +y is drawn up.
        let px = |p: Point2| {
            (
                MARGIN + (p.x - x0) * SCALE,
                40.0 + MARGIN + (y1 - p.y) * SCALE,
            )
        };
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif">"#
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            s,
            r#"<text x="{MARGIN}" y="24" font-size="16" font-weight="bold">{}</text>"#,
            escape(&self.title)
        );
        for (a, b, colour, width, dashed) in &self.lines {
            let (ax, ay) = px(*a);
            let (bx, by) = px(*b);
            let dash = if *dashed {
                r#" stroke-dasharray="5,3""#
            } else {
                ""
            };
            let _ = writeln!(
                s,
                r#"<line x1="{ax:.1}" y1="{ay:.1}" x2="{bx:.1}" y2="{by:.1}" stroke="{colour}" stroke-width="{width}" stroke-opacity="0.8"{dash}/>"#
            );
        }
        for (p, colour, r, label) in &self.dots {
            let (x, y) = px(*p);
            let _ = writeln!(
                s,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="{r}" fill="{colour}"/>"#
            );
            if let Some(label) = label {
                let _ = writeln!(
                    s,
                    r##"<text x="{:.1}" y="{:.1}" font-size="7" fill="#333">{}</text>"##,
                    x + r + 1.5,
                    y - 1.5,
                    escape(label)
                );
            }
        }
        // Legend.
        let lx = w - LEGEND_W + 10.0;
        let mut ly = 40.0 + MARGIN;
        for (g, colour) in MuscleGroup::ALL.iter().zip(GROUP_COLOURS) {
            let _ = writeln!(
                s,
                r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{colour}" stroke-width="2"/><text x="{}" y="{}" font-size="11">{} {}</text>"#,
                lx + 24.0,
                lx + 30.0,
                ly + 4.0,
                g.thesis_number(),
                g.name()
            );
            ly += 18.0;
        }
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{LIGAMENT_COLOUR}" stroke-width="2" stroke-dasharray="5,3"/><text x="{}" y="{}" font-size="11">midline ligament</text>"#,
            lx + 24.0,
            lx + 30.0,
            ly + 4.0
        );
        ly += 18.0;
        let _ = writeln!(
            s,
            r#"<circle cx="{}" cy="{ly}" r="4" fill="{JOINT_COLOUR}"/><text x="{}" y="{}" font-size="11">centre of rotation, disc bisector</text>"#,
            lx + 12.0,
            lx + 30.0,
            ly + 4.0
        );
        ly += 26.0;
        for note in &self.notes {
            let _ = writeln!(
                s,
                r##"<text x="{lx}" y="{ly}" font-size="10" fill="#444">{}</text>"##,
                escape(note)
            );
            ly += 14.0;
        }
        // Scale bar: 1 inch.
        let (sx, sy) = (MARGIN, h - 14.0);
        let _ = writeln!(
            s,
            r#"<line x1="{sx}" y1="{sy}" x2="{}" y2="{sy}" stroke="black" stroke-width="2"/><text x="{}" y="{}" font-size="10">1 in</text>"#,
            sx + SCALE,
            sx + SCALE + 4.0,
            sy + 4.0
        );
        s.push_str("</svg>\n");
        s
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Adds a subject drawn at the given point locations (upright, or a posture's) to a scene.
pub(crate) fn add_subject(
    scene: &mut Scene,
    subject: &Subject,
    locate: &dyn Fn(usize) -> Point2,
    joints: &[(Level, Point2, Angle)],
    labels: bool,
) {
    for st in subject.strands() {
        let colour = GROUP_COLOURS[subject.muscle(st.muscle).group.index()];
        scene.line(
            locate(st.from.index()),
            locate(st.to.index()),
            colour,
            1.2,
            false,
        );
    }
    for st in &subject.ligament().strands {
        scene.line(
            locate(st.from.index()),
            locate(st.to.index()),
            LIGAMENT_COLOUR,
            1.6,
            true,
        );
    }
    for (i, p) in subject.points().iter().enumerate() {
        scene.dot(locate(i), "#555", 1.8, labels.then(|| p.name.clone()));
    }
    for &(level, c, inclination) in joints {
        let depth = subject.levels()[level].disc_depth.0;
        // The bisector, anterior is (-cos DA, -sin DA); drawn across the disc.
        let s = Vec2::new(-inclination.radians().cos(), -inclination.radians().sin());
        let centre = c + s * (depth / 6.0);
        scene.line(
            centre - s * (depth / 2.0),
            centre + s * (depth / 2.0),
            JOINT_COLOUR,
            2.0,
            false,
        );
        scene.dot(
            c,
            JOINT_COLOUR,
            3.0,
            labels.then(|| level.name().to_owned()),
        );
    }
}

/// The subject in the erect stance, with every point labelled.
pub(crate) fn subject_svg(subject: &Subject) -> String {
    let mut scene = Scene {
        title: format!(
            "Subject `{}` in the erect stance (sagittal plane, facing left)",
            subject.name()
        ),
        notes: vec![
            "+x posterior (right), +y superior (up)".into(),
            "origin: hip joint centre (cross)".into(),
            "large dots: centres of mass".into(),
        ],
        ..Scene::default()
    };
    let joints: Vec<(Level, Point2, Angle)> = subject
        .levels()
        .iter()
        .map(|(l, g)| (l, g.center_of_rotation, g.disc_inclination))
        .collect();
    add_subject(
        &mut scene,
        subject,
        &|i| subject.points()[i].upright,
        &joints,
        true,
    );
    for m in subject.masses() {
        scene.dot(
            subject.point(m.center_of_mass).upright,
            "#000",
            3.5 + m.weight.0.sqrt() * 0.3,
            None,
        );
    }
    // The hip joint centre: a cross at the origin.
    scene.line(
        Point2::new(-0.3, 0.0),
        Point2::new(0.3, 0.0),
        "#000",
        1.5,
        false,
    );
    scene.line(
        Point2::new(0.0, -0.3),
        Point2::new(0.0, 0.3),
        "#000",
        1.5,
        false,
    );
    scene.render()
}

/// Horizontal spacing of the images of figure 5.20, in inches.
const SPACING_IN: f64 = 24.0;

/// Figure 5.20: the subject at flexion 0, 10, ..., 70 degrees, side by side.
pub(crate) fn motion_svg(subject: &Subject, alpha0: Angle) -> Result<String, CliError> {
    let mut scene = Scene {
        title: format!(
            "Subject `{}` flexing, ALPHA_0 = {} deg: flexion 0, 10, ..., 70 deg (figure 5.20)",
            subject.name(),
            (alpha0.degrees() * 1e6).round() / 1e6
        ),
        notes: vec![
            format!("each image shifted {SPACING_IN} in to the right"),
            "+x posterior, +y superior".into(),
            "cross: hip joint centre of each image".into(),
        ],
        ..Scene::default()
    };
    for i in 0..8 {
        let deg = 10.0 * f64::from(i);
        let posture = lumbar_kinematics::flex(subject, alpha0, Angle::from_degrees(deg))?;
        let shift = Vec2::new(SPACING_IN * f64::from(i), 0.0);
        let joints: Vec<(Level, Point2, Angle)> = Level::ALL
            .iter()
            .map(|&l| {
                (
                    l,
                    posture.center_of_rotation(l) + shift,
                    posture.disc_inclination(l),
                )
            })
            .collect();
        add_subject(
            &mut scene,
            subject,
            &|k| posture.points()[k] + shift,
            &joints,
            false,
        );
        let hip = Point2::ORIGIN + shift;
        scene.line(
            hip - Vec2::new(0.3, 0.0),
            hip + Vec2::new(0.3, 0.0),
            "#000",
            1.5,
            false,
        );
        scene.line(
            hip - Vec2::new(0.0, 0.3),
            hip + Vec2::new(0.0, 0.3),
            "#000",
            1.5,
            false,
        );
        scene.line(hip, posture.shoulder() + shift, "#999", 1.0, true);
        scene.dot(
            posture.shoulder() + shift,
            "#000",
            2.5,
            Some(format!("{deg:.0} deg")),
        );
    }
    Ok(scene.render())
}
