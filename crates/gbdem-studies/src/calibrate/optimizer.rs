//! The optimizer driver: argmin's Nelder–Mead simplex on the parameters in unit coordinates
//! (each parameter mapped to [0, 1] linearly or logarithmically, see
//! [`Space`](crate::calibrate::spec::Space)), with every evaluation going through the
//! [`EvalCache`] and the caller's [`Evaluator`]. No I/O here: running the lab tests, writing
//! the cache and printing progress are the evaluator's.
//!
//! * **Bounds.** A vertex outside [0, 1]ⁿ is evaluated at the nearest point inside (so no run
//!   is wasted on it: its clamped vector is usually cached already) plus a penalty
//!   [`BOUND_PENALTY`] × Σ (distance outside)².
//! * **Stopping.** When the best objective is ≤ `tolerance`, when the standard deviation of
//!   the simplex's objectives is < `simplex_tolerance`, or when `budget` distinct parameter
//!   vectors have been evaluated (cache hits included, so that a resumed run stops where an
//!   uninterrupted one would). An evaluation error stops the run and is returned.
//! * **Resume.** Nelder–Mead is deterministic: given the same objective values it visits the
//!   same vectors. A re-run with the cache of an interrupted one therefore replays the cached
//!   evaluations exactly and continues where it stopped.

use std::cell::RefCell;

use argmin::core::{
    CostFunction, Error as ArgminError, Executor, IterState, KV, Problem, Solver, State,
    TerminationReason, TerminationStatus,
};
use argmin::solver::neldermead::NelderMead;
use argmin_math::{ArgminAdd, ArgminMul, ArgminSub};

use crate::calibrate::cache::{EvalCache, key_of};
use crate::calibrate::objective::{objective, relative_errors};
use crate::calibrate::spec::CalProblem;
use crate::error::{Result, StudyError};
use crate::parse::fnv1a;
use crate::properties::{Measured, Needs, Property};

/// Weight of the squared distance outside the unit box added to the objective.
pub const BOUND_PENALTY: f64 = 10.0;

/// What the evaluator is asked to do.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalRequest<'a> {
    /// Evaluation number on this path (0-based).
    pub index: usize,
    /// Parameter values (physical).
    pub params: &'a [f64],
    /// The material overrides of the evaluation (the spec's `set`, then the parameters').
    pub overrides: Vec<String>,
    /// A folder name for the evaluation's runs, stable for these exact values:
    /// `e<16 hex digits of a hash of the bits>`.
    pub folder: String,
    /// The tests the targets need.
    pub needs: &'a [Needs],
}

/// One evaluation on the optimizer's path.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalRecord {
    /// Evaluation number on this path.
    pub index: usize,
    /// Parameter values (physical).
    pub params: Vec<f64>,
    /// What was measured.
    pub measured: Measured,
    /// The relative error of each target.
    pub errors: Vec<(Property, f64)>,
    /// The objective.
    pub objective: f64,
    /// Whether it came from the cache (no run).
    pub cached: bool,
    /// The best objective so far (including this one).
    pub best_objective: f64,
}

/// Runs the lab tests of one evaluation and reports progress.
pub trait Evaluator {
    /// Run (or reload) the tests of `request` and measure the properties.
    fn evaluate(&mut self, request: &EvalRequest<'_>) -> Result<Measured>;

    /// Called once per evaluation on the path, cached or not (for progress lines).
    fn on_evaluation(&mut self, _record: &EvalRecord, _problem: &CalProblem) {}

    /// Called after each new evaluation so the cache can be saved.
    fn persist(&mut self, _cache: &EvalCache) -> Result<()> {
        Ok(())
    }
}

/// Why the calibration stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// The best objective reached `tolerance`.
    Tolerance,
    /// The simplex's objectives agree within `simplex_tolerance`.
    SimplexConverged,
    /// `budget` evaluations were made.
    Budget,
    /// The optimizer's iteration limit was reached (iterations that only revisit vectors).
    Iterations,
}

impl StopReason {
    /// A sentence for reports.
    pub fn text(self) -> &'static str {
        match self {
            StopReason::Tolerance => "the objective reached the tolerance",
            StopReason::SimplexConverged => {
                "the simplex converged (its objectives agree within simplex_tolerance)"
            }
            StopReason::Budget => "the budget of evaluations was used up",
            StopReason::Iterations => "the optimizer's iteration limit was reached",
        }
    }
}

/// The result of a calibration.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Every evaluation on the path, in order.
    pub records: Vec<EvalRecord>,
    /// Index (into `records`) of the best evaluation.
    pub best: usize,
    /// Why it stopped.
    pub stop: StopReason,
}

impl Outcome {
    /// The best evaluation.
    pub fn best(&self) -> &EvalRecord {
        &self.records[self.best]
    }
}

/// The folder name of an evaluation at exactly these values.
pub fn eval_folder(params: &[f64]) -> String {
    let bytes: Vec<u8> = key_of(params)
        .iter()
        .flat_map(|b| b.to_le_bytes())
        .collect();
    format!("e{:016x}", fnv1a(&bytes))
}

/// A point of the unit box (the optimizer's parameter type).
#[derive(Clone, Debug, PartialEq)]
pub struct UnitPoint(pub Vec<f64>);

impl ArgminAdd<UnitPoint, UnitPoint> for UnitPoint {
    fn add(&self, other: &UnitPoint) -> UnitPoint {
        UnitPoint(self.0.iter().zip(&other.0).map(|(a, b)| a + b).collect())
    }
}

impl ArgminSub<UnitPoint, UnitPoint> for UnitPoint {
    fn sub(&self, other: &UnitPoint) -> UnitPoint {
        UnitPoint(self.0.iter().zip(&other.0).map(|(a, b)| a - b).collect())
    }
}

impl ArgminMul<f64, UnitPoint> for UnitPoint {
    fn mul(&self, other: &f64) -> UnitPoint {
        UnitPoint(self.0.iter().map(|a| a * other).collect())
    }
}

/// The physical parameter values of a point of the unit box (clamped into it) and the
/// squared distance by which it lies outside.
pub fn to_physical(problem: &CalProblem, u: &[f64]) -> (Vec<f64>, f64) {
    let mut outside = 0.0;
    let x = problem
        .parameters
        .iter()
        .zip(u)
        .map(|(p, &ui)| {
            let c = ui.clamp(0.0, 1.0);
            outside += (ui - c) * (ui - c);
            // the ends map exactly onto the bounds
            if c == 0.0 {
                p.min
            } else if c == 1.0 {
                p.max
            } else {
                p.space.from_unit(c, p.min, p.max)
            }
        })
        .collect();
    (x, outside)
}

/// The initial simplex: the start and one vertex per parameter, `initial_step` along its
/// axis (backwards when that would leave the box).
pub fn initial_simplex(problem: &CalProblem) -> Vec<UnitPoint> {
    let u0: Vec<f64> = problem
        .parameters
        .iter()
        .map(|p| p.space.to_unit(p.start, p.min, p.max).clamp(0.0, 1.0))
        .collect();
    let mut out = vec![UnitPoint(u0.clone())];
    for i in 0..u0.len() {
        let mut v = u0.clone();
        let h = problem.initial_step;
        v[i] = if v[i] + h <= 1.0 { v[i] + h } else { v[i] - h };
        out.push(UnitPoint(v));
    }
    out
}

enum Flag {
    Tolerance,
    Budget,
    Failed(StudyError),
}

struct Driver<'a> {
    problem: &'a CalProblem,
    needs: Vec<Needs>,
    cache: &'a mut EvalCache,
    evaluator: &'a mut dyn Evaluator,
    records: Vec<EvalRecord>,
    flag: Option<Flag>,
}

impl Driver<'_> {
    fn cost(&mut self, u: &[f64]) -> f64 {
        if self.flag.is_some() {
            return f64::INFINITY;
        }
        let (x, outside) = to_physical(self.problem, u);
        let penalty = BOUND_PENALTY * outside;
        let key = key_of(&x);
        // already on this path: no new evaluation
        if let Some(r) = self.records.iter().find(|r| key_of(&r.params) == key) {
            return r.objective + penalty;
        }
        if self.records.len() >= self.problem.budget {
            self.flag = Some(Flag::Budget);
            return f64::INFINITY;
        }
        // a cached entry counts only if it measured every target (the targets may have
        // changed since)
        let targets = &self.problem.targets;
        let cached = self
            .cache
            .get(&x)
            .filter(|e| {
                targets
                    .iter()
                    .all(|t| e.measured.measure(t.property).is_some())
            })
            .map(|e| e.measured.clone());
        let (measured, was_cached) = match cached {
            Some(m) => (m, true),
            None => {
                let request = EvalRequest {
                    index: self.records.len(),
                    params: &x,
                    overrides: self.problem.overrides(&x),
                    folder: eval_folder(&x),
                    needs: &self.needs,
                };
                match self.evaluator.evaluate(&request) {
                    Ok(m) => {
                        self.cache.insert(&x, m.clone());
                        if let Err(e) = self.evaluator.persist(self.cache) {
                            self.flag = Some(Flag::Failed(e));
                            return f64::INFINITY;
                        }
                        (m, false)
                    }
                    Err(e) => {
                        self.flag = Some(Flag::Failed(e));
                        return f64::INFINITY;
                    }
                }
            }
        };
        let obj = objective(&self.problem.targets, &measured);
        let best = self.records.iter().map(|r| r.objective).fold(obj, f64::min);
        let record = EvalRecord {
            index: self.records.len(),
            errors: relative_errors(&self.problem.targets, &measured),
            params: x,
            measured,
            objective: obj,
            cached: was_cached,
            best_objective: best,
        };
        self.evaluator.on_evaluation(&record, self.problem);
        self.records.push(record);
        if obj <= self.problem.tolerance {
            self.flag = Some(Flag::Tolerance);
        }
        obj + penalty
    }
}

struct Cost<'d, 'a> {
    driver: &'d RefCell<Driver<'a>>,
}

impl CostFunction for Cost<'_, '_> {
    type Param = UnitPoint;
    type Output = f64;

    fn cost(&self, p: &UnitPoint) -> std::result::Result<f64, ArgminError> {
        Ok(self.driver.borrow_mut().cost(&p.0))
    }
}

/// Nelder–Mead that also stops when the driver raised a flag (tolerance, budget, error).
struct Guarded<'d, 'a> {
    inner: NelderMead<UnitPoint, f64>,
    driver: &'d RefCell<Driver<'a>>,
}

type St = IterState<UnitPoint, (), (), (), (), f64>;

impl<'d, 'a> Solver<Cost<'d, 'a>, St> for Guarded<'d, 'a> {
    fn name(&self) -> &str {
        "Nelder-Mead (gbdem calibration)"
    }

    fn init(
        &mut self,
        problem: &mut Problem<Cost<'d, 'a>>,
        state: St,
    ) -> std::result::Result<(St, Option<KV>), ArgminError> {
        self.inner.init(problem, state)
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<Cost<'d, 'a>>,
        state: St,
    ) -> std::result::Result<(St, Option<KV>), ArgminError> {
        self.inner.next_iter(problem, state)
    }

    fn terminate(&mut self, state: &St) -> TerminationStatus {
        if let Some(flag) = &self.driver.borrow().flag {
            let why = match flag {
                Flag::Tolerance => "tolerance",
                Flag::Budget => "budget",
                Flag::Failed(_) => "error",
            };
            return TerminationStatus::Terminated(TerminationReason::SolverExit(why.into()));
        }
        <NelderMead<UnitPoint, f64> as Solver<Cost<'d, 'a>, St>>::terminate(&mut self.inner, state)
    }
}

/// Run the calibration: Nelder–Mead from the problem's start, every evaluation through
/// `cache` (hits replay, misses go to `evaluator`), until a stopping rule holds.
pub fn calibrate(
    problem: &CalProblem,
    cache: &mut EvalCache,
    evaluator: &mut dyn Evaluator,
) -> Result<Outcome> {
    let driver = RefCell::new(Driver {
        problem,
        needs: problem.needs(),
        cache,
        evaluator,
        records: Vec::new(),
        flag: None,
    });
    let nm = NelderMead::new(initial_simplex(problem))
        .with_sd_tolerance(problem.simplex_tolerance)
        .map_err(|e| StudyError::Run(format!("Nelder–Mead: {e}")))?;
    let solver = Guarded {
        inner: nm,
        driver: &driver,
    };
    let cost = Cost { driver: &driver };
    // every iteration evaluates at least one new vertex or stops, so the budget bounds it;
    // the extra factor covers iterations that revisit cached vertices only
    let max_iters = (problem.budget as u64 + 1) * 4;
    let result = Executor::new(cost, solver)
        .configure(|s| s.max_iters(max_iters))
        .run()
        .map_err(|e| StudyError::Run(format!("Nelder–Mead: {e}")))?;
    let reason = result.state().get_termination_reason().cloned();
    let d = driver.into_inner();
    let stop = match d.flag {
        Some(Flag::Failed(e)) => return Err(e),
        Some(Flag::Tolerance) => StopReason::Tolerance,
        Some(Flag::Budget) => StopReason::Budget,
        None => match reason {
            Some(TerminationReason::SolverConverged) => StopReason::SimplexConverged,
            _ => StopReason::Iterations,
        },
    };
    if d.records.is_empty() {
        return Err(StudyError::Run("the calibration made no evaluation".into()));
    }
    let best = d
        .records
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.objective.total_cmp(&b.1.objective).then(a.0.cmp(&b.0)))
        .map_or(0, |(i, _)| i);
    Ok(Outcome {
        records: d.records,
        best,
        stop,
    })
}
