//! Parameters of the linear contact model: stiffnesses and friction of one contact.

/// Stiffness and friction of one linear contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearParams {
    /// Normal stiffness kₙ (N/m).
    pub kn: f64,
    /// Shear stiffness kₛ (N/m).
    pub ks: f64,
    /// Friction coefficient μ.
    pub fric: f64,
}
