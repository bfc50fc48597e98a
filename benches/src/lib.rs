//! Shared inputs of the hfdem criterion benches (see `benches/`).
