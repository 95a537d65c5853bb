//! Integration tests of lumbar-geom: the properties every layer above relies on, stated
//! without reference to how they are computed (a rotation keeps lengths and turns
//! counter-clockwise for a positive angle, an interpolation starts and ends at its ends, a unit
//! vector has length one). Together with the unit tests they catch the crate's mutants
//! (docs/reliability.md, mutation testing).
#![allow(clippy::unwrap_used)]

mod angle;
mod line;
mod point;
mod units;

/// `|a - b| <= tol`, with a message.
#[track_caller]
pub(crate) fn near(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b} (tolerance {tol})");
}
