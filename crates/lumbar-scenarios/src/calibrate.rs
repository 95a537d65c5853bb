//! Calibration of the reference subject against Table 8.1 (being written).
