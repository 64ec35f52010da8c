//! gbdem-studies tests: one test binary, one module per theme (the end-to-end studies runs
//! through the binary live in gbdem-cli's tests).

mod suite;
