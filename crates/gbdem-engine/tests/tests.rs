//! The engine's integration tests: one binary (ripgrep style), one module per theme.

mod suite;
