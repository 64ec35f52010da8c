//! What a lab command says about its model and results beyond the numbers: the note on a
//! material whose joints all lie on one plane, and the warnings for a specimen that had not
//! failed and a disc that did not split.

use gbdem_lab::TestKind;

use super::LabCommand;
use crate::failure;
use crate::model::Model;
use crate::observe::Observer;
use crate::summary::RunSummary;

/// With `interface.joint_normal = "global"` every grain-boundary smooth joint lies on one
/// plane, so the material is transversely isotropic and each test of `command` loads it at one
/// angle to the planes (docs/fidelity.md §6): a note that says so, or None for any other model.
pub fn one_joint_plane_note(command: LabCommand, model: &Model) -> Option<String> {
    use gbdem_specimen::gbm::{BoundaryModel, JointNormal};
    let interface = &model.config.gbm.interface;
    let JointNormal::Global(normal) = interface.joint_normal else {
        return None;
    };
    if interface.boundary != BoundaryModel::SmoothJoint {
        return None;
    }
    let tests: &[TestKind] = match command {
        LabCommand::Characterize => &[TestKind::Ucs, TestKind::Brazilian],
        c => c.tests(),
    };
    let angles: Vec<String> = tests
        .iter()
        .map(|t| {
            let a = t.loading_angle_to_plane_deg(normal);
            format!("the {} test at {a:.0}°", t.name())
        })
        .collect();
    Some(format!(
        "note: every grain-boundary joint lies on one plane (interface.joint_normal = \"global\"), so the material is transversely isotropic. Angle between the loading axis and the planes (90° = across them): {}. Its strength in other directions differs (docs/fidelity.md §6)",
        angles.join(", ")
    ))
}

/// A warning when the run's peak came at the strain limit (the specimen had not failed).
pub(super) fn warn_if_unfailed(s: &RunSummary, model: &Model, observer: &dyn Observer) {
    let max = model.config.loading.max_axial_strain;
    if failure::peak_at_strain_limit(s, max) {
        observer.warning(&format!(
            "the {} peak came at {:.2} % strain, at the {:.2} % strain limit: the specimen had not failed, so the peak is a lower bound on its strength (raise it with --set loading.max_axial_strain={})",
            s.test,
            s.peak_axial_strain * 100.0,
            max * 100.0,
            max * 2.0
        ));
    }
}

/// A warning when a Brazilian disc did not split (too few of its cracks in the central fifth
/// of the loaded diameter).
pub(super) fn warn_if_unsplit(s: &RunSummary, observer: &dyn Observer) {
    if s.test != "brazilian" {
        return;
    }
    if let Some(share) = failure::central_crack_share(s)
        && share < failure::SPLIT_MIN_CENTRAL_SHARE
    {
        observer.warning(&format!(
            "the disc did not split: {:.1} % of its cracks lie in the central fifth of the loaded diameter (a split needs {:.0} %); it crushed under the platens, so the tensile strength is a crushing stress",
            share * 100.0,
            failure::SPLIT_MIN_CENTRAL_SHARE * 100.0
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;

    fn preset_model(name: &str) -> Model {
        let text = gbdem_config::preset(name).unwrap();
        Model::from_text(text, true, 1, &gbdem_config::preset_origin(name)).unwrap()
    }

    /// `mudstone-lab` puts every joint on PFC's default plane (dip 0): the cylinder is loaded
    /// across it and the disc along it; the facet-normal `mudstone` gets no note.
    #[test]
    fn a_global_joint_plane_is_noted_with_each_tests_angle() {
        let c = LabCommand::Characterize;
        let note = one_joint_plane_note(c, &preset_model("mudstone-lab")).unwrap();
        assert!(
            note.contains("the ucs test at 90°, the brazilian test at 0°"),
            "{note}"
        );
        assert_eq!(one_joint_plane_note(c, &preset_model("mudstone")), None);
    }
}
