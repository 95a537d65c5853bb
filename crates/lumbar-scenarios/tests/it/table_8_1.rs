//! Table 8.1 against the thesis (being written).
