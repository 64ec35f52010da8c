//! End-to-end tests of the `gbdem` binary: one test binary (ripgrep style), one module per theme.

mod cli;
