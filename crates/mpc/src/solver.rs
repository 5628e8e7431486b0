//! The controller: inputs, validation, the solver cache, the solve, the solution.

use std::time::{Duration, Instant};

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus};
use nalgebra::{Matrix3, Vector3};

use crate::config::{ForceRegularization, MpcConfig, MpcWeights};
use crate::dynamics::{discrete_dynamics, DiscreteDynamics};
use crate::layout::{Layout, StepData, NX};

/// State dimension: roll, pitch, yaw, x, y, z, ωx, ωy, ωz, vx, vy, vz.
pub const STATE_DIM: usize = NX;

/// The body's state. Angles are ZYX Euler (pitch positive = nose down); vectors are in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// (roll, pitch, yaw) in rad.
    pub orientation: Vector3<f64>,
    /// COM position (m).
    pub position: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// COM velocity (m/s).
    pub linear_velocity: Vector3<f64>,
}

impl BodyState {
    /// As the 12-vector (Θ, p, ω, v).
    pub fn to_array(&self) -> [f64; NX] {
        let mut x = [0.0; NX];
        for i in 0..3 {
            x[i] = self.orientation[i];
            x[3 + i] = self.position[i];
            x[6 + i] = self.angular_velocity[i];
            x[9 + i] = self.linear_velocity[i];
        }
        x
    }
}

/// One MPC problem. Slices run over the horizon: index k is step k (0 = now).
#[derive(Clone, Copy, Debug)]
pub struct MpcInput<'a> {
    /// The body's state now.
    pub state: BodyState,
    /// Target state after each step: `reference[k]` is the target for x_{k+1} (N entries).
    pub reference: &'a [[f64; NX]],
    /// Foot positions relative to the COM, world frame, during each step (N entries, FR FL RR RL).
    pub feet: &'a [[Vector3<f64>; 4]],
    /// Stance (true) or swing of each foot during each step (N entries).
    pub contacts: &'a [[bool; 4]],
    /// Ground normal under each foot (unit, world frame).
    pub normals: [Vector3<f64>; 4],
    /// Mass (kg).
    pub mass: f64,
    /// Inertia about the COM in the body frame (kg·m²).
    pub inertia: Matrix3<f64>,
    /// Friction coefficient of the pyramid.
    pub mu: f64,
    /// Lower bound on each stance foot's normal force (N).
    pub f_min: f64,
    /// Upper bound on each stance foot's normal force (N).
    pub f_max: f64,
    /// Cost weights.
    pub weights: MpcWeights,
    /// Gravitational acceleration along −z (m/s²).
    pub gravity: f64,
}

/// How a solve of a well-formed problem ended. Only [`Solved`](SolveStatus::Solved) and
/// [`SolvedInaccurately`](SolveStatus::SolvedInaccurately) come with a plan
/// ([`SolveStatus::has_plan`]); for the others the forces are zero and the caller falls back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolveStatus {
    /// Converged to the requested tolerance.
    Solved,
    /// Converged to Clarabel's reduced tolerance only (the forces are usable; flagged for statistics).
    SolvedInaccurately,
    /// Stopped at the iteration (or time) limit without converging.
    IterationLimit,
    /// The constraints cannot all hold (or Clarabel found a certificate that they nearly cannot).
    Infeasible,
    /// The interior-point method broke down numerically (or returned non-finite values).
    NumericalFailure,
}

impl SolveStatus {
    /// True if the solve gave forces to use.
    pub fn has_plan(&self) -> bool {
        matches!(self, SolveStatus::Solved | SolveStatus::SolvedInaccurately)
    }

    fn of(status: SolverStatus) -> SolveStatus {
        match status {
            SolverStatus::Solved => SolveStatus::Solved,
            SolverStatus::AlmostSolved => SolveStatus::SolvedInaccurately,
            SolverStatus::MaxIterations | SolverStatus::MaxTime => SolveStatus::IterationLimit,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible | SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => SolveStatus::Infeasible,
            _ => SolveStatus::NumericalFailure,
        }
    }
}

/// The outcome of a solve; the whole plan is available from [`ConvexMpc::plan_forces`] and
/// [`ConvexMpc::plan_states`] until the next solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MpcSolution {
    /// Ground reaction force of each foot for the current step (zero for swing feet, and for every
    /// foot when the status has no plan), world frame (N).
    pub forces: [Vector3<f64>; 4],
    /// Solve status.
    pub status: SolveStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Wall time of the whole call: matrix updates (or setup on a cache miss) and the solve.
    pub solve_time: Duration,
    /// The value of the cost Σ (x − x_ref)ᵀQ(x − x_ref) + α Σ |f − f_ref|² at the solution.
    pub cost: f64,
    /// True if a cached solver for this contact pattern was reused.
    pub cache_hit: bool,
}

/// Why the MPC refused a problem: malformed settings or input, or a solver that could not be set up.
/// A well-formed problem that does not solve is not an error but a [`SolveStatus`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MpcError {
    /// A setting is invalid.
    #[error("MPC setting {field}: {reason}")]
    Config {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// An input has the wrong length.
    #[error("MPC input {field}: {got} entries, the horizon is {expected}")]
    Dimension {
        /// The input.
        field: &'static str,
        /// The horizon.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// An input holds NaN or infinity.
    #[error("MPC input {field} is not finite")]
    NonFinite {
        /// The input.
        field: &'static str,
    },
    /// An input value is out of its range.
    #[error("MPC input {field}: {reason}")]
    InvalidInput {
        /// The input.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// Clarabel refused the problem at setup.
    #[error("Clarabel setup failed: {0}")]
    Setup(String),
}

/// What a cached solver was built from. Clarabel equilibrates the data a solver is built on and
/// applies that scaling to every later data update, so a solver's answers depend (in the last bits) on
/// its first problem; a solver rebuilt from the same seed answers exactly as the original.
#[derive(Clone, Debug)]
struct SolverSeed {
    layout: Layout,
    p: CscMatrix<f64>,
    q: Vec<f64>,
    a: CscMatrix<f64>,
    b: Vec<f64>,
}

/// A cached solver for one contact pattern.
struct Entry {
    key: u128,
    layout: Layout,
    solver: DefaultSolver<f64>,
    last_used: u64,
    seed: std::sync::Arc<SolverSeed>,
}

/// The MPC's solver cache as data: which contact patterns hold a solver, built from which problem,
/// and when each was last used. [`ConvexMpc::cache_state`] takes it, [`ConvexMpc::restore_cache`]
/// rebuilds the solvers from it, so that a restored MPC solves every later problem bit for bit as the
/// original did.
#[derive(Clone, Debug)]
pub struct MpcCacheState {
    entries: Vec<(u128, u64, std::sync::Arc<SolverSeed>)>,
    clock: u64,
}

/// Equal if the same patterns were last used at the same solves (seeds are then the same problems).
impl PartialEq for MpcCacheState {
    fn eq(&self, other: &MpcCacheState) -> bool {
        self.clock == other.clock && self.entries.len() == other.entries.len() && self.entries.iter().zip(&other.entries).all(|(a, b)| a.0 == b.0 && a.1 == b.1)
    }
}

/// The convex MPC with its cache of solvers (one per contact pattern over the horizon).
pub struct ConvexMpc {
    config: MpcConfig,
    cache: Vec<Entry>,
    clock: u64,
    dynamics: Vec<DiscreteDynamics>,
    a_values: Vec<f64>,
    b: Vec<f64>,
    p_values: Vec<f64>,
    q: Vec<f64>,
    plan_forces: Vec<[Vector3<f64>; 4]>,
    plan_states: Vec<[f64; NX]>,
    force_reference: Vec<Vector3<f64>>,
    /// The reference relative to the QP's origin (see [`qp_origin`]).
    reference: Vec<[f64; NX]>,
    setups: u64,
}

/// Standard gravity (m/s²), for the force unit.
const STANDARD_GRAVITY: f64 = 9.80665;

/// Newtons per unit of the QP's force variables: the robot's standard weight. Forces of a few hundred
/// newtons beside states of order one leave the QP badly scaled; in body weights the solve of a 1 m/s
/// trot takes 5.4 interior-point iterations on average instead of 7.0, for the same optimum
/// (Clarabel's own equilibration does not get there).
fn force_unit(mass: f64) -> f64 {
    mass * STANDARD_GRAVITY
}

/// The QP's origin: the body's position and heading now, as an offset on the state. The dynamics do not
/// depend on either (positions and yaw only integrate velocities; the linearisation uses the true
/// angles), so posing the QP relative to them changes no optimum — but it keeps the cost, b and the
/// solution at the same scale wherever the robot is, and with them what Clarabel's relative gap and
/// residual tests allow. Measured from the world origin, their magnitude (and the error they let
/// through) grew with the distance walked: trot problems up to 6 m out came back more than 0.1 N off
/// a tight solve (`tests/mpc_numerics.rs`).
fn qp_origin(state: &BodyState) -> [f64; NX] {
    let mut origin = [0.0; NX];
    origin[2] = state.orientation.z;
    origin[3..6].copy_from_slice(state.position.as_slice());
    origin
}

/// The cache key of the one solver of a fixed structure (every pattern key of a shorter horizon differs;
/// at N = 32 it is the all-stance pattern, whose structure is the same).
const FIXED_STRUCTURE_KEY: u128 = u128::MAX;

fn settings(config: &MpcConfig) -> DefaultSettings<f64> {
    DefaultSettings {
        max_iter: config.max_iterations,
        verbose: false,
        tol_gap_abs: config.tolerance,
        tol_gap_rel: config.tolerance,
        tol_feas: config.tolerance,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        iterative_refinement_enable: false,
        ..DefaultSettings::default()
    }
}

fn finite(field: &'static str, values: impl IntoIterator<Item = f64>) -> Result<(), MpcError> {
    if values.into_iter().all(f64::is_finite) { Ok(()) } else { Err(MpcError::NonFinite { field }) }
}

impl ConvexMpc {
    /// A controller with `config` (checked).
    pub fn new(config: MpcConfig) -> Result<ConvexMpc, MpcError> {
        config.validate().map_err(|(field, reason)| MpcError::Config { field, reason })?;
        let n = config.horizon;
        Ok(ConvexMpc {
            config,
            cache: Vec::new(),
            clock: 0,
            dynamics: Vec::with_capacity(n),
            a_values: Vec::new(),
            b: Vec::new(),
            p_values: Vec::new(),
            q: Vec::new(),
            plan_forces: vec![[Vector3::zeros(); 4]; n],
            plan_states: vec![[0.0; NX]; n],
            force_reference: Vec::with_capacity(n),
            reference: Vec::with_capacity(n),
            setups: 0,
        })
    }

    /// The settings.
    pub fn config(&self) -> &MpcConfig {
        &self.config
    }

    /// How many solvers were set up from scratch (cache misses) so far.
    pub fn setups(&self) -> u64 {
        self.setups
    }

    /// The solver cache as data (see [`MpcCacheState`]); shares the seeds, copies no solver.
    pub fn cache_state(&self) -> MpcCacheState {
        MpcCacheState { entries: self.cache.iter().map(|e| (e.key, e.last_used, e.seed.clone())).collect(), clock: self.clock }
    }

    /// Replaces the solver cache by one rebuilt from `state` (of an MPC with the same settings).
    pub fn restore_cache(&mut self, state: &MpcCacheState) -> Result<(), MpcError> {
        let mut cache = Vec::with_capacity(state.entries.len());
        for (key, last_used, seed) in &state.entries {
            let solver = DefaultSolver::new(&seed.p, &seed.q, &seed.a, &seed.b, &seed.layout.cones(), settings(&self.config)).map_err(|e| MpcError::Setup(e.to_string()))?;
            cache.push(Entry { key: *key, layout: seed.layout.clone(), solver, last_used: *last_used, seed: seed.clone() });
        }
        self.cache = cache;
        self.clock = state.clock;
        Ok(())
    }

    /// Forces of the last solve's plan: `[k][leg]`, zero for swing feet.
    pub fn plan_forces(&self) -> &[[Vector3<f64>; 4]] {
        &self.plan_forces
    }

    /// Predicted states x_1..x_N of the last solve's plan (NaN after a solve without a plan).
    pub fn plan_states(&self) -> &[[f64; NX]] {
        &self.plan_states
    }

    fn validate(&self, input: &MpcInput<'_>) -> Result<(), MpcError> {
        let n = self.config.horizon;
        for (field, got) in [("reference", input.reference.len()), ("feet", input.feet.len()), ("contacts", input.contacts.len())] {
            if got != n {
                return Err(MpcError::Dimension { field, expected: n, got });
            }
        }
        finite("state", input.state.to_array())?;
        finite("reference", input.reference.iter().flatten().copied())?;
        finite("feet", input.feet.iter().flatten().flat_map(|v| v.iter().copied()))?;
        finite("normals", input.normals.iter().flat_map(|v| v.iter().copied()))?;
        finite("inertia", input.inertia.iter().copied())?;
        finite("weights", input.weights.state.iter().copied().chain([input.weights.force]))?;
        finite("mass, mu, f_min, f_max, gravity", [input.mass, input.mu, input.f_min, input.f_max, input.gravity])?;
        let bad = |field, reason: String| Err(MpcError::InvalidInput { field, reason });
        if input.mass <= 0.0 {
            return bad("mass", format!("{} kg is not positive", input.mass));
        }
        if input.mu < 0.0 {
            return bad("mu", format!("{} is negative", input.mu));
        }
        if input.f_min < 0.0 {
            return bad("f_min", format!("{} N is negative", input.f_min));
        }
        if input.weights.force <= 0.0 || input.weights.state.iter().any(|w| *w < 0.0) {
            return bad("weights", "state weights must be ≥ 0 and the force weight > 0".into());
        }
        if input.inertia.symmetric_eigen().eigenvalues.iter().any(|e| *e <= 0.0) {
            return bad("inertia", "not positive definite".into());
        }
        for (leg, n) in input.normals.iter().enumerate() {
            if (n.norm() - 1.0).abs() > 1e-6 {
                return bad("normals", format!("normal of foot {leg} is not a unit vector"));
            }
        }
        Ok(())
    }

    /// Solves the MPC problem of `input`.
    pub fn solve(&mut self, input: &MpcInput<'_>) -> Result<MpcSolution, MpcError> {
        let started = Instant::now();
        self.validate(input)?;
        let n = self.config.horizon;
        // Per-step dynamics, linearised at the current orientation (step 0) and the reference after.
        self.dynamics.clear();
        for k in 0..n {
            let o = if k == 0 { input.state.orientation } else { Vector3::new(input.reference[k - 1][0], input.reference[k - 1][1], input.reference[k - 1][2]) };
            self.dynamics.push(discrete_dynamics(self.config.dt, input.mass, &input.inertia, (o.x, o.y, o.z), &input.feet[k], input.gravity));
        }
        let key = if self.config.fixed_structure {
            FIXED_STRUCTURE_KEY
        } else {
            input.contacts.iter().enumerate().fold(0u128, |acc, (k, c)| {
                acc | c.iter().enumerate().fold(0u128, |a, (leg, s)| a | (u128::from(*s) << (4 * k + leg)))
            })
        };
        // The reference force of each stance foot per step (see `ForceRegularization`).
        self.force_reference.clear();
        for contacts in input.contacts {
            let stance = contacts.iter().filter(|s| **s).count();
            self.force_reference.push(match input.weights.regularization {
                ForceRegularization::WeightShare if stance > 0 => Vector3::new(0.0, 0.0, input.mass * input.gravity / stance as f64),
                _ => Vector3::zeros(),
            });
        }
        let origin = qp_origin(&input.state);
        let unit = force_unit(input.mass);
        let relative = |x: &[f64; NX]| -> [f64; NX] { std::array::from_fn(|i| x[i] - origin[i]) };
        let x0 = relative(&input.state.to_array());
        self.reference.clear();
        self.reference.extend(input.reference.iter().map(relative));
        self.clock += 1;
        let slot = self.cache.iter().position(|e| e.key == key);
        let cache_hit = slot.is_some();
        let index = match slot {
            Some(i) => i,
            None => self.insert(key, input, &x0)?,
        };
        let entry = &mut self.cache[index];
        entry.last_used = self.clock;
        if cache_hit {
            entry.layout.set_stance(input.contacts);
            let layout = &entry.layout;
            let data = StepData { dynamics: &self.dynamics, x0: &x0, normals: &input.normals, mu: input.mu, f_min: input.f_min, f_max: input.f_max, force_unit: unit };
            self.a_values.resize(layout.a.nzval.len(), 0.0);
            self.b.resize(layout.n_eq + layout.n_ineq, 0.0);
            self.p_values.resize(layout.n_vars, 0.0);
            self.q.resize(layout.n_vars, 0.0);
            layout.write_a(&data, &mut self.a_values);
            layout.write_b(&data, &mut self.b);
            layout.write_cost(&input.weights.state, input.weights.force, unit, &self.reference, &self.force_reference, &mut self.p_values, &mut self.q);
            let update = |e: clarabel::solver::DataUpdateError| MpcError::Setup(e.to_string());
            entry.solver.update_P(&self.p_values).map_err(update)?;
            entry.solver.update_q(&self.q).map_err(update)?;
            entry.solver.update_A(&self.a_values).map_err(update)?;
            entry.solver.update_b(&self.b).map_err(update)?;
        }
        entry.solver.solve();
        let solution = &entry.solver.solution;
        let mut status = SolveStatus::of(solution.status);
        let z = &solution.x;
        if status.has_plan() && !z.iter().all(|v| v.is_finite()) {
            status = SolveStatus::NumericalFailure;
        }
        if !status.has_plan() {
            self.plan_forces.iter_mut().for_each(|f| *f = [Vector3::zeros(); 4]);
            self.plan_states.iter_mut().for_each(|x| *x = [f64::NAN; NX]);
            return Ok(MpcSolution { forces: [Vector3::zeros(); 4], status, iterations: solution.iterations, solve_time: started.elapsed(), cost: f64::NAN, cache_hit });
        }
        let layout = &entry.layout;
        for k in 0..n {
            for leg in 0..4 {
                self.plan_forces[k][leg] = match layout.force_offset[k][leg] {
                    Some(o) if layout.stance[k][leg] => Vector3::new(z[o], z[o + 1], z[o + 2]) * unit,
                    _ => Vector3::zeros(),
                };
            }
            let o = Layout::state_offset(k + 1);
            self.plan_states[k] = std::array::from_fn(|i| z[o + i] + origin[i]);
        }
        // Clarabel's objective is ½zᵀPz + qᵀz; the cost adds back the constants Σ x_refᵀ Q x_ref and
        // Σ α |f_ref|² (over stance feet).
        let constant: f64 = self.reference.iter().map(|r| (0..NX).map(|i| input.weights.state[i] * r[i] * r[i]).sum::<f64>()).sum::<f64>()
            + (0..n).map(|k| input.weights.force * layout.stance_count(k) as f64 * self.force_reference[k].norm_squared()).sum::<f64>();
        Ok(MpcSolution {
            forces: self.plan_forces[0],
            status,
            iterations: solution.iterations,
            solve_time: started.elapsed(),
            cost: solution.obj_val + constant,
            cache_hit,
        })
    }

    /// Builds and caches a solver for contact pattern `key`, evicting the least recently used one if
    /// the cache is full. Returns its index.
    fn insert(&mut self, key: u128, input: &MpcInput<'_>, x0: &[f64; NX]) -> Result<usize, MpcError> {
        let mut layout = if self.config.fixed_structure { Layout::new(&vec![[true; 4]; input.contacts.len()]) } else { Layout::new(input.contacts) };
        layout.set_stance(input.contacts);
        let unit = force_unit(input.mass);
        let data = StepData { dynamics: &self.dynamics, x0, normals: &input.normals, mu: input.mu, f_min: input.f_min, f_max: input.f_max, force_unit: unit };
        let mut a: CscMatrix<f64> = layout.a.clone();
        layout.write_a(&data, &mut a.nzval);
        let mut b = vec![0.0; layout.n_eq + layout.n_ineq];
        layout.write_b(&data, &mut b);
        let mut p = layout.p.clone();
        let mut q = vec![0.0; layout.n_vars];
        layout.write_cost(&input.weights.state, input.weights.force, unit, &self.reference, &self.force_reference, &mut p.nzval, &mut q);
        let solver = DefaultSolver::new(&p, &q, &a, &b, &layout.cones(), settings(&self.config)).map_err(|e| MpcError::Setup(e.to_string()))?;
        self.setups += 1;
        let seed = std::sync::Arc::new(SolverSeed { layout: layout.clone(), p, q, a, b });
        let entry = Entry { key, layout, solver, last_used: self.clock, seed };
        if self.cache.len() < self.config.cache_capacity {
            self.cache.push(entry);
            Ok(self.cache.len() - 1)
        } else {
            let oldest = (0..self.cache.len()).min_by_key(|&i| self.cache[i].last_used).expect("the cache is not empty");
            self.cache[oldest] = entry;
            Ok(oldest)
        }
    }
}
