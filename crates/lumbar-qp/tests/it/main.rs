//! Integration tests of lumbar-qp: oracles, properties, outcomes, files, Maros-Meszaros.
#![allow(clippy::unwrap_used)]

mod against_quadprog;
mod boundaries;
mod common;
mod files;
mod fuzz_findings;
mod invalid;
mod maros_meszaros;
mod outcomes;
mod owned;
mod problem;
mod properties;
mod small_path;
mod warm_start;
