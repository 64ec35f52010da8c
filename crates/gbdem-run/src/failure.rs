//! Did a lab run fail? Two readings of a run's summary that tell a strength from the stress a
//! specimen happened to carry when the test stopped.
//!
//! * **Peak at the strain limit**: the run stopped at `loading.max_axial_strain`
//!   (`stop_reason = "MaxStrain"`) with its peak in the last [`LIMIT_WINDOW`] of that strain.
//!   The specimen was still carrying more load, so its "strength" is a lower bound.
//! * **Central crack share** of a Brazilian disc: the share of its cracks in the middle fifth
//!   of the loaded diameter (the `middle` height zone). A split runs through the centre; a
//!   disc crushed under the platens leaves the centre without cracks. A disc with a share
//!   below [`SPLIT_MIN_CENTRAL_SHARE`] did not split.

use crate::summary::RunSummary;

/// The last part of the strain limit (fraction of it) in which a peak counts as "at the
/// limit": 0.1, i.e. a peak above 90 % of the limit.
pub const LIMIT_WINDOW: f64 = 0.1;

/// The central crack share (fraction 0–1) below which a Brazilian disc did not split: 0.05.
/// A disc whose cracks were spread evenly along the loaded diameter has 0.2; the quick 20 mm
/// mudstone disc, which splits, has 0.16; of the three 50 mm discs of the paper-scale
/// reproduction, the one that split has 0.094 and the two crushed under the platens 0 and 0.001.
pub const SPLIT_MIN_CENTRAL_SHARE: f64 = 0.05;

/// Whether a run that stopped at the strain limit (`stopped_at_limit`) had its peak, at
/// `peak_axial_strain` (–), in the last [`LIMIT_WINDOW`] of the limit `max_axial_strain` (–).
pub fn peak_at_limit(
    stopped_at_limit: bool,
    peak_axial_strain: f64,
    max_axial_strain: f64,
) -> bool {
    stopped_at_limit && peak_axial_strain >= (1.0 - LIMIT_WINDOW) * max_axial_strain
}

/// [`peak_at_limit`] of a run's summary: its stop reason, peak strain and strain limit
/// (`max_axial_strain` (–) stands in for summaries written before it was recorded). Summaries
/// without a stop reason or peak strain are taken as failed (false).
pub fn peak_at_strain_limit(summary: &RunSummary, max_axial_strain: f64) -> bool {
    peak_at_limit(
        summary.stop_reason == Some(gbdem_lab::StopReason::MaxStrain),
        summary.peak_axial_strain,
        summary.max_axial_strain.unwrap_or(max_axial_strain),
    )
}

/// The share (0–1) of a run's cracks in the middle fifth of its loaded axis (the `middle`
/// zone of `crack_analysis.height_zones`), or None without zones or cracks.
pub fn central_crack_share(summary: &RunSummary) -> Option<f64> {
    let zones = &summary.crack_analysis.height_zones;
    let total: f64 = zones.iter().map(|z| z.total as f64).sum();
    let middle = zones.iter().find(|z| z.zone == "middle")?;
    (total > 0.0).then(|| middle.total as f64 / total)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// Tests read JSON as the readers do: through the typed summary, missing keys defaulted.
    fn summary(v: serde_json::Value) -> RunSummary {
        serde_json::from_value(v).unwrap()
    }

    #[test]
    fn a_peak_in_the_last_tenth_of_the_limit_is_at_the_limit() {
        let s = |reason: &str, peak: f64| {
            summary(json!({"stop_reason": reason, "peak_axial_strain": peak}))
        };
        assert!(peak_at_strain_limit(&s("MaxStrain", 0.0296), 0.03));
        assert!(peak_at_strain_limit(&s("MaxStrain", 0.027), 0.03));
        // a real peak early, then a residual plateau above the post-peak fraction
        assert!(!peak_at_strain_limit(&s("MaxStrain", 0.0062), 0.03));
        assert!(!peak_at_strain_limit(&s("PostPeak", 0.0296), 0.03));
        assert!(!peak_at_strain_limit(&summary(json!({})), 0.03));
        // the summary's own limit wins over the fallback
        let own = summary(
            json!({"stop_reason": "MaxStrain", "peak_axial_strain": 0.0145, "max_axial_strain": 0.015}),
        );
        assert!(peak_at_strain_limit(&own, 0.03));
    }

    #[test]
    fn the_central_share_is_the_middle_zone_over_all_zones() {
        let z = |name: &str, total: u64| json!({"zone": name, "total": total});
        let s = summary(json!({"crack_analysis": {"height_zones": [
            z("top", 1315), z("upper-middle", 72), z("middle", 0),
            z("lower-middle", 120), z("bottom", 1329)
        ]}}));
        assert_eq!(central_crack_share(&s), Some(0.0));
        let s = summary(json!({"crack_analysis": {"height_zones": [
            z("top", 68), z("upper-middle", 45), z("middle", 34),
            z("lower-middle", 33), z("bottom", 36)
        ]}}));
        assert!((central_crack_share(&s).unwrap() - 34.0 / 216.0).abs() < 1e-12);
        let none = summary(json!({"crack_analysis": {"height_zones": [z("middle", 0)]}}));
        assert_eq!(central_crack_share(&none), None);
        assert_eq!(central_crack_share(&summary(json!({}))), None);
    }
}
