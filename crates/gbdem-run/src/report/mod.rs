//! Run outputs: the files a specimen or lab run leaves in its folder (CSV tables, figures,
//! ParaView snapshots). Units at this edge: mm, MPa, s; the column names say so.

pub mod analysis;
pub mod cracks;
pub mod history;
pub mod snapshot;
pub mod specimen;

/// m → mm.
pub const MM: f64 = 1e3;
/// Pa → MPa.
pub const MPA: f64 = 1e-6;
