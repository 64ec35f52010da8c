//! Golden-value tests (LAMMPS style): every `tests/data/*.toml` file lists a contact model's
//! parameters, a few canonical motions (sequences of kinematic increments) and the expected
//! forces, moments, stresses, energies and states after each step. The values were derived
//! independently of this code by `tests/data/derive_golden.py` from the formulas of
//! physics.md; this one generic test feeds the inputs to the model functions and compares. It
//! goes over the registered models ([`gbdem_engine::models::registry`]): each has one golden
//! file, run by its [`runner`].
//!
//! A value passes when |actual − expected| ≤ tolerance·|expected| + floor, with the file's
//! relative tolerance and its absolute floor for that kind of quantity (for components that
//! are zero up to round-off); vectors compare by the length of the difference.

use super::common::kinematics;
use gbdem_engine::BreakMode;
use gbdem_engine::Vec3;
use gbdem_engine::materials::{LinearMaterial, MaterialTable, ball_ball_stiffness};
use gbdem_engine::models::Kinematics;
use gbdem_engine::models::flat_joint::{
    self, ElementBond, FlatJointInit, FlatJointParams, FlatJointState,
};
use gbdem_engine::models::linear::{self, LinearParams};
use gbdem_engine::models::parallel_bond::{self, BondOutcome, BondParams, BondState};
use gbdem_engine::models::registry;
use gbdem_engine::models::smooth_joint::{self, JointParams, JointState};
use serde::Deserialize;
use std::path::PathBuf;

type V3 = [f64; 3];

fn v(a: V3) -> Vec3 {
    Vec3::from_array(a)
}

/// Absolute allowances per kind of quantity.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Floor {
    force: f64,
    moment: f64,
    stress: f64,
    energy: f64,
    length: f64,
}

/// Collects mismatches so that one run reports all of them.
struct Checker<'a> {
    file: &'a str,
    tol: f64,
    floor: &'a Floor,
    where_: String,
    checked: usize,
    failures: Vec<String>,
}

#[derive(Clone, Copy)]
enum Kind {
    Force,
    Moment,
    Stress,
    Energy,
    Length,
}

impl Checker<'_> {
    fn allowance(&self, kind: Kind, expected: f64) -> f64 {
        let floor = match kind {
            Kind::Force => self.floor.force,
            Kind::Moment => self.floor.moment,
            Kind::Stress => self.floor.stress,
            Kind::Energy => self.floor.energy,
            Kind::Length => self.floor.length,
        };
        self.tol * expected.abs() + floor
    }

    fn scalar(&mut self, what: &str, kind: Kind, actual: f64, expected: f64) {
        self.checked += 1;
        let err = (actual - expected).abs();
        // written so that NaN fails
        if !(err <= self.allowance(kind, expected)) {
            self.failures.push(format!(
                "{} {}: {what} = {actual:e}, expected {expected:e} (difference {err:e})",
                self.file, self.where_
            ));
        }
    }

    fn vector(&mut self, what: &str, kind: Kind, actual: Vec3, expected: V3) {
        self.checked += 1;
        let e = v(expected);
        let err = (actual - e).length();
        if !(err <= self.allowance(kind, e.length())) {
            self.failures.push(format!(
                "{} {}: {what} = {actual:?}, expected {e:?} (difference {err:e})",
                self.file, self.where_
            ));
        }
    }

    fn same(&mut self, what: &str, actual: &str, expected: &str) {
        self.checked += 1;
        if actual != expected {
            self.failures.push(format!(
                "{} {}: {what} = {actual}, expected {expected}",
                self.file, self.where_
            ));
        }
    }
}

fn mode_name(m: Option<BreakMode>) -> &'static str {
    match m {
        None => "none",
        Some(BreakMode::Tensile) => "tensile",
        Some(BreakMode::Shear) => "shear",
    }
}

fn step_kinematics(
    n: V3,
    n_old: Option<V3>,
    twist: f64,
    gap: f64,
    du: V3,
    dtheta: V3,
) -> Kinematics {
    let n = v(n);
    kinematics(n, n_old.map_or(n, v), twist, gap, v(du), v(dtheta))
}

// ---------------------------------------------------------------------------------------------
// linear

#[derive(Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct LinearIn {
    r1: f64,
    r2: f64,
    emod: f64,
    kratio: f64,
    fric: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LinearStep {
    n: V3,
    n_old: Option<V3>,
    #[serde(default)]
    twist: f64,
    gap: f64,
    du: V3,
    normal: f64,
    shear: V3,
    slip_energy: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LinearCase {
    name: String,
    #[allow(dead_code)]
    what: String,
    shear0: Option<V3>,
    params: Option<LinearIn>,
    step: Vec<LinearStep>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LinearFile {
    #[allow(dead_code)]
    model: String,
    tolerance: f64,
    floor: Floor,
    params: LinearIn,
    case: Vec<LinearCase>,
}

fn run_linear(c: &mut Checker, f: &LinearFile) {
    for case in &f.case {
        let p = case.params.unwrap_or(f.params);
        // the stiffness rule of physics.md §3.2 through the material table
        let mats = MaterialTable::new(vec![LinearMaterial::new(p.emod, p.kratio, p.fric)]);
        let (kn, ks) = ball_ball_stiffness(p.r1, p.r2, mats.pair(0, 0));
        let lp = LinearParams {
            kn,
            ks,
            fric: mats.pair(0, 0).fric,
        };
        let mut shear = case.shear0.map_or(Vec3::ZERO, v);
        for (i, s) in case.step.iter().enumerate() {
            c.where_ = format!("case {} step {}", case.name, i + 1);
            let k = step_kinematics(s.n, s.n_old, s.twist, s.gap, s.du, [0.0; 3]);
            let out = linear::update(&k, &lp, &mut shear);
            c.scalar("normal", Kind::Force, out.normal, s.normal);
            c.vector("shear", Kind::Force, out.shear, s.shear);
            c.vector("stored shear", Kind::Force, shear, s.shear);
            c.scalar("slip energy", Kind::Energy, out.slip_energy, s.slip_energy);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// parallel bond

#[derive(Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct BondIn {
    emod: f64,
    kratio: f64,
    rmul: f64,
    r1: f64,
    r2: f64,
    ten: f64,
    coh: f64,
    fa_deg: f64,
    mcf: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BondStep {
    n: V3,
    n_old: Option<V3>,
    #[serde(default)]
    twist: f64,
    du: V3,
    dtheta: V3,
    outcome: String,
    normal: f64,
    shear: V3,
    twist_moment: f64,
    bend: V3,
    sigma: f64,
    tau: f64,
    tau_c: f64,
    energy: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BondCase {
    name: String,
    #[allow(dead_code)]
    what: String,
    params: Option<BondIn>,
    step: Vec<BondStep>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BondFile {
    #[allow(dead_code)]
    model: String,
    tolerance: f64,
    floor: Floor,
    params: BondIn,
    case: Vec<BondCase>,
}

fn run_bond(c: &mut Checker, f: &BondFile) {
    for case in &f.case {
        let q = case.params.unwrap_or(f.params);
        let p = BondParams::from_deformability(
            q.emod, q.kratio, q.rmul, q.r1, q.r2, q.ten, q.coh, q.fa_deg, q.mcf,
        );
        let mut state = BondState::default();
        let last = case.step.len();
        for (i, s) in case.step.iter().enumerate() {
            c.where_ = format!("case {} step {}", case.name, i + 1);
            let k = step_kinematics(s.n, s.n_old, s.twist, 0.0, s.du, s.dtheta);
            let (outcome, shown, energy) = match parallel_bond::update(&k, &p, &mut state) {
                BondOutcome::Intact => ("intact", state, parallel_bond::strain_energy(&p, &state)),
                BondOutcome::Broken {
                    mode,
                    before,
                    energy,
                } => {
                    c.same(
                        "state after a break",
                        &format!("{state:?}"),
                        &format!("{:?}", BondState::default()),
                    );
                    c.same(
                        "break on the last step",
                        &(i + 1).to_string(),
                        &last.to_string(),
                    );
                    (mode_name(Some(mode)), before, energy)
                }
            };
            c.same("outcome", outcome, &s.outcome);
            c.scalar("normal", Kind::Force, shown.normal, s.normal);
            c.vector("shear", Kind::Force, shown.shear, s.shear);
            c.scalar("twist moment", Kind::Moment, shown.twist, s.twist_moment);
            c.vector("bending moment", Kind::Moment, shown.bend, s.bend);
            let (sigma, tau) = parallel_bond::rim_stresses(&p, &shown);
            c.scalar("sigma", Kind::Stress, sigma, s.sigma);
            c.scalar("tau", Kind::Stress, tau, s.tau);
            c.scalar(
                "tau_c",
                Kind::Stress,
                parallel_bond::shear_strength(&p, &shown),
                s.tau_c,
            );
            c.scalar("energy", Kind::Energy, energy, s.energy);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// smooth joint

#[derive(Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointIn {
    kn: f64,
    ks: f64,
    rmul: f64,
    r1: f64,
    r2: f64,
    ten: f64,
    coh: f64,
    fa_deg: f64,
    fric: f64,
    da_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointStep {
    du: V3,
    normal: f64,
    shear: V3,
    slip_energy: f64,
    broke: String,
    break_normal: Option<f64>,
    break_shear: Option<V3>,
    break_energy: Option<f64>,
    normal_elastic: f64,
    slip: f64,
    bonded: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointCase {
    name: String,
    #[allow(dead_code)]
    what: String,
    joint_normal: V3,
    force0: V3,
    bonded: bool,
    params: Option<JointIn>,
    step: Vec<JointStep>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointFile {
    #[allow(dead_code)]
    model: String,
    tolerance: f64,
    floor: Floor,
    params: JointIn,
    case: Vec<JointCase>,
}

fn run_joint(c: &mut Checker, f: &JointFile) {
    for case in &f.case {
        let q = case.params.unwrap_or(f.params);
        let p = JointParams {
            kn: q.kn,
            ks: q.ks,
            radius: q.rmul * q.r1.min(q.r2),
            ten: q.ten,
            coh: q.coh,
            tan_fa: q.fa_deg.to_radians().tan(),
            fric: q.fric,
            tan_da: q.da_deg.to_radians().tan(),
        };
        let mut state = JointState::install(v(case.joint_normal), v(case.force0), case.bonded);
        for (i, s) in case.step.iter().enumerate() {
            c.where_ = format!("case {} step {}", case.name, i + 1);
            let out = smooth_joint::update(v(s.du), &p, &mut state);
            c.scalar("normal", Kind::Force, out.normal, s.normal);
            c.vector("shear", Kind::Force, out.shear, s.shear);
            c.scalar("slip energy", Kind::Energy, out.slip_energy, s.slip_energy);
            c.same("broke", mode_name(out.broke.map(|b| b.0)), &s.broke);
            if let Some((_, fn_b, fs_b, e_b)) = out.broke {
                c.scalar(
                    "break normal",
                    Kind::Force,
                    fn_b,
                    s.break_normal.unwrap_or(f64::NAN),
                );
                c.vector(
                    "break shear",
                    Kind::Force,
                    fs_b,
                    s.break_shear.unwrap_or([f64::NAN; 3]),
                );
                c.scalar(
                    "break energy",
                    Kind::Energy,
                    e_b,
                    s.break_energy.unwrap_or(f64::NAN),
                );
            }
            c.scalar(
                "elastic normal",
                Kind::Force,
                state.normal_elastic,
                s.normal_elastic,
            );
            c.vector("stored shear", Kind::Force, state.shear, s.shear);
            c.scalar("slip", Kind::Length, state.slip, s.slip);
            c.same("bonded", &state.bonded.to_string(), &s.bonded.to_string());
            c.same(
                "joint normal kept",
                &format!("{:?}", state.normal),
                &format!("{:?}", v(case.joint_normal)),
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// flat joint

#[derive(Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct FlatIn {
    emod: f64,
    kratio: f64,
    rmul: f64,
    r1: f64,
    r2: f64,
    nr: u8,
    nal: u8,
    ten: f64,
    coh: f64,
    fa_deg: f64,
    fric: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FlatStep {
    n: V3,
    n_old: Option<V3>,
    twist: f64,
    gap: f64,
    du: V3,
    dtheta: V3,
    force: V3,
    moment: V3,
    slip_energy: f64,
    broken: Vec<usize>,
    modes: Vec<String>,
    break_normal: Vec<f64>,
    break_shear: Vec<V3>,
    break_energy: Vec<f64>,
    surface_gap: f64,
    bend: V3,
    bonds: Vec<String>,
    energy: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FlatCase {
    name: String,
    #[allow(dead_code)]
    what: String,
    n0: V3,
    gap0: f64,
    force0: V3,
    bonded: bool,
    step: Vec<FlatStep>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FlatFile {
    #[allow(dead_code)]
    model: String,
    tolerance: f64,
    floor: Floor,
    params: FlatIn,
    case: Vec<FlatCase>,
}

fn element_bond_name(b: ElementBond) -> &'static str {
    match b {
        ElementBond::Bonded => "bonded",
        ElementBond::Unbonded => "unbonded",
        ElementBond::BrokenTension => "broken_tensile",
        ElementBond::BrokenShear => "broken_shear",
    }
}

fn run_flat(c: &mut Checker, f: &FlatFile) {
    let q = f.params;
    let p = FlatJointParams::from_deformability(
        q.emod, q.kratio, q.rmul, q.r1, q.r2, q.nr, q.nal, q.ten, q.coh, q.fa_deg, q.fric,
    );
    for case in &f.case {
        let init = if case.bonded {
            FlatJointInit::Bonded
        } else {
            FlatJointInit::Slit
        };
        let mut state = FlatJointState::install(&p, v(case.n0), case.gap0, v(case.force0), init);
        for (i, s) in case.step.iter().enumerate() {
            c.where_ = format!("case {} step {}", case.name, i + 1);
            let k = step_kinematics(s.n, s.n_old, s.twist, s.gap, s.du, s.dtheta);
            let mut breaks = Vec::new();
            let out = flat_joint::update(&k, &p, &mut state, |b| breaks.push(b));
            c.vector("force", Kind::Force, out.force, s.force);
            c.vector("moment", Kind::Moment, out.moment, s.moment);
            c.scalar("slip energy", Kind::Energy, out.slip_energy, s.slip_energy);
            let ids: Vec<usize> = breaks.iter().map(|b| b.element).collect();
            c.same(
                "broken elements",
                &format!("{ids:?}"),
                &format!("{:?}", s.broken),
            );
            if ids == s.broken {
                for (j, b) in breaks.iter().enumerate() {
                    c.same("break mode", mode_name(Some(b.mode)), &s.modes[j]);
                    c.scalar(
                        "break normal",
                        Kind::Force,
                        b.normal_force,
                        s.break_normal[j],
                    );
                    c.vector("break shear", Kind::Force, b.shear_force, s.break_shear[j]);
                    c.scalar("break energy", Kind::Energy, b.energy, s.break_energy[j]);
                }
            }
            c.scalar("surface gap", Kind::Length, state.gap, s.surface_gap);
            c.vector("bend rotation", Kind::Length, state.bend, s.bend);
            let bonds: Vec<&str> = state
                .elements
                .iter()
                .map(|e| element_bond_name(e.bond))
                .collect();
            c.same(
                "element bonds",
                &format!("{bonds:?}"),
                &format!("{:?}", s.bonds),
            );
            c.scalar(
                "strain energy",
                Kind::Energy,
                flat_joint::strain_energy(&p, &state, k.n),
                s.energy,
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------

/// What running one golden file gives: the number of values checked and the mismatches.
pub(super) struct GoldenRun {
    pub checked: usize,
    pub failures: Vec<String>,
}

/// Runs a golden file's text (`name` for messages) through the model functions.
pub(super) type GoldenRunner = fn(name: &str, text: &str) -> GoldenRun;

/// The runner of the golden files of the registered model `model`, or None when this suite has
/// none (the registry test then fails: every registered model must be covered).
pub(super) fn runner(model: &str) -> Option<GoldenRunner> {
    macro_rules! runner {
        ($ty:ty, $run:ident) => {
            Some(|name: &str, text: &str| {
                let f: $ty = toml::from_str(text).unwrap_or_else(|e| panic!("{name}: {e}"));
                assert!(
                    f.tolerance > 0.0 && f.tolerance <= 1e-9,
                    "{name}: tolerance"
                );
                let mut c = Checker {
                    file: name,
                    tol: f.tolerance,
                    floor: &f.floor,
                    where_: String::new(),
                    checked: 0,
                    failures: Vec::new(),
                };
                $run(&mut c, &f);
                assert!(c.checked > 50, "{name}: only {} values checked", c.checked);
                GoldenRun {
                    checked: c.checked,
                    failures: c.failures,
                }
            })
        };
    }
    match model {
        "linear" => runner!(LinearFile, run_linear),
        "parallel_bond" => runner!(BondFile, run_bond),
        "smooth_joint" => runner!(JointFile, run_joint),
        "flat_joint" => runner!(FlatFile, run_flat),
        _ => None,
    }
}

/// The workspace root (the golden files' and doc pages' paths in the registry are relative to
/// it).
pub(super) fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every registered model's golden file matches the model functions, and every golden file in
/// `tests/data/` belongs to a registered model.
#[test]
fn model_functions_match_golden_files() {
    let root = workspace_root();
    let mut failures = Vec::new();
    let mut checked = 0;
    let mut run_files = Vec::new();
    for m in registry::MODELS {
        let path = root.join(m.golden_file);
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: golden file {}: {e}", m.name, path.display()));
        let table: toml::Table = toml::from_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let model = table["model"].as_str().expect("a `model` key");
        assert_eq!(
            model, m.name,
            "{name}: the `model` key names the registered model"
        );
        let run = runner(m.name).unwrap_or_else(|| panic!("{}: no golden runner", m.name));
        let out = run(&name, &text);
        checked += out.checked;
        failures.extend(out.failures);
        run_files.push(path.canonicalize().unwrap());
    }
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            assert!(
                run_files.contains(&p.canonicalize().unwrap()),
                "{}: a golden file of no registered model",
                p.display()
            );
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {checked} golden values differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
