//! The calibration objective: Σ wᵢ eᵢ² with eᵢ = (achievedᵢ − targetᵢ)/targetᵢ the relative
//! error of each target, the achieved value averaged over the seeds.

use crate::calibrate::spec::Target;
use crate::properties::{Measured, Property};

/// Relative error charged to a target whose property could not be measured (no σcd, a
/// failed Mohr–Coulomb fit, …): as if it were off by 100 %.
pub const MISSING_ERROR: f64 = 1.0;

/// The relative error of each target (`MISSING_ERROR` where it could not be measured).
pub fn relative_errors(targets: &[Target], measured: &Measured) -> Vec<(Property, f64)> {
    targets
        .iter()
        .map(|t| {
            let got = measured.get(t.property);
            let e = if got.is_finite() {
                (got - t.value) / t.value
            } else {
                MISSING_ERROR
            };
            (t.property, e)
        })
        .collect()
}

/// The objective Σ wᵢ eᵢ² (always finite).
pub fn objective(targets: &[Target], measured: &Measured) -> f64 {
    targets
        .iter()
        .zip(relative_errors(targets, measured))
        .map(|(t, (_, e))| t.weight * e * e)
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::properties::Measure;

    #[test]
    fn weighted_squared_relative_errors() {
        let targets = [
            Target {
                property: Property::Ucs,
                value: 10.0,
                weight: 1.0,
            },
            Target {
                property: Property::Young,
                value: 2.0,
                weight: 4.0,
            },
            Target {
                property: Property::Poisson,
                value: 0.25,
                weight: 0.5,
            },
        ];
        let m = |value| Measure {
            value,
            std: 0.0,
            n: 1,
        };
        let measured = Measured {
            values: vec![(Property::Ucs, m(11.0)), (Property::Young, m(1.5))],
            mohr_coulomb: None,
        };
        let e = relative_errors(&targets, &measured);
        assert!((e[0].1 - 0.1).abs() < 1e-15);
        assert!((e[1].1 + 0.25).abs() < 1e-15);
        assert_eq!(e[2].1, MISSING_ERROR);
        let want = 0.01 + 4.0 * 0.0625 + 0.5;
        assert!((objective(&targets, &measured) - want).abs() < 1e-15);
    }
}
