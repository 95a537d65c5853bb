//! Lines and circles: where they meet, including the tangent case and a line that misses.

use lumbar_geom::{
    ANTERIOR, Circle, Line, LineCircle, MM_PER_IN, Point2, SUPERIOR, Vec2, from_anterior_mm,
};

use crate::near;

#[test]
fn a_line_through_the_centre_meets_at_plus_and_minus_the_radius() {
    let line = Line::new(Point2::new(-10.0, 2.0), Vec2::new(3.0, 0.0)).unwrap();
    assert_eq!(line.direction, Vec2::new(1.0, 0.0));
    let circle = Circle {
        centre: Point2::new(0.0, 2.0),
        radius: 4.0,
    };
    assert_eq!(
        line.intersect(&circle),
        LineCircle::Meet {
            t_low: 6.0,
            t_high: 14.0
        }
    );
    assert_eq!(line.at(6.0), Point2::new(-4.0, 2.0));
    assert_eq!(line.at(14.0), Point2::new(4.0, 2.0));
}

#[test]
fn an_off_centre_chord_by_hand() {
    // The line y = 3 through (0, 3) along +x and the circle of radius 5 about the origin:
    // x = +-4.
    let line = Line::new(Point2::new(0.0, 3.0), Vec2::new(1.0, 0.0)).unwrap();
    let circle = Circle {
        centre: Point2::ORIGIN,
        radius: 5.0,
    };
    assert_eq!(
        line.intersect(&circle),
        LineCircle::Meet {
            t_low: -4.0,
            t_high: 4.0
        }
    );
    // Seen from below (y = -3, going -x) the same chord.
    let line = Line::new(Point2::new(2.0, -3.0), Vec2::new(-1.0, 0.0)).unwrap();
    assert_eq!(
        line.intersect(&circle),
        LineCircle::Meet {
            t_low: -2.0,
            t_high: 6.0
        }
    );
}

#[test]
fn a_tangent_line_meets_once_and_a_line_outside_misses() {
    let circle = Circle {
        centre: Point2::new(1.0, 1.0),
        radius: 2.0,
    };
    let tangent = Line::new(Point2::new(-4.0, 3.0), Vec2::new(1.0, 0.0)).unwrap();
    assert_eq!(
        tangent.intersect(&circle),
        LineCircle::Meet {
            t_low: 5.0,
            t_high: 5.0
        }
    );
    let outside = Line::new(Point2::new(-4.0, 4.5), Vec2::new(1.0, 0.0)).unwrap();
    assert_eq!(outside.intersect(&circle), LineCircle::Miss { gap: 1.5 });
    let below = Line::new(Point2::new(7.0, -2.0), Vec2::new(-2.0, 0.0)).unwrap();
    assert_eq!(below.intersect(&circle), LineCircle::Miss { gap: 1.0 });
}

#[test]
fn a_line_needs_a_direction() {
    assert_eq!(Line::new(Point2::ORIGIN, Vec2::ZERO), None);
    let l = Line::new(Point2::new(1.0, 1.0), Vec2::new(0.0, -2.0)).unwrap();
    assert_eq!(l.at(3.0), Point2::new(1.0, -2.0));
}

#[test]
fn the_frame_constants() {
    assert_eq!(MM_PER_IN, 25.4);
    assert_eq!(ANTERIOR, Vec2::new(-1.0, 0.0));
    assert_eq!(SUPERIOR, Vec2::new(0.0, 1.0));
    assert_eq!(ANTERIOR.perp(), Vec2::new(0.0, -1.0));
    let p = from_anterior_mm(-50.8, 127.0);
    near(p.x, 2.0, 1e-15);
    near(p.y, 5.0, 1e-15);
}
