//! MPC settings: horizon, step, weights, solver options.

/// What the force term of the cost pulls each stance force toward.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ForceRegularization {
    /// α |f|², as in Di Carlo et al. Over a finite horizon the last steps' forces barely move the
    /// penalised states, so the plan lets them go slack and pushes harder early: at rest with the MIT
    /// weights the first step carries ≈ 1.15 m·g.
    Zero,
    /// α |f − f_w|² with f_w = m·g / (stance feet at that step), vertical: the weight shared by the
    /// stance feet. At rest the optimum is exactly that share, and the horizon-end bias is gone.
    WeightShare,
}

/// Weights of the MPC cost.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MpcWeights {
    /// Diagonal of Q on (roll, pitch, yaw, x, y, z, ωx, ωy, ωz, vx, vy, vz).
    pub state: [f64; 12],
    /// α: weight on the squared force components.
    pub force: f64,
    /// What the force term pulls toward (default: the weight share).
    pub regularization: ForceRegularization,
}

impl Default for MpcWeights {
    /// The MIT Cheetah-Software weights (controller.md): Q = (0.25, 0.25, 10, 2, 2, 50, 0, 0, 0.3, 0.2,
    /// 0.2, 0.1), α = 4e-5, regularised about the weight share.
    fn default() -> Self {
        MpcWeights {
            state: [0.25, 0.25, 10.0, 2.0, 2.0, 50.0, 0.0, 0.0, 0.3, 0.2, 0.2, 0.1],
            force: 4e-5,
            regularization: ForceRegularization::WeightShare,
        }
    }
}

/// Settings fixed when the controller is built.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MpcConfig {
    /// Horizon length N in steps (default 10, at most 32).
    pub horizon: usize,
    /// Step length dt_mpc in seconds (default 0.03).
    pub dt: f64,
    /// Clarabel iteration limit per solve (default 50).
    pub max_iterations: u32,
    /// Clarabel's absolute and relative gap tolerance and feasibility tolerance (default 1e-5).
    pub tolerance: f64,
    /// How many contact patterns keep a solver (default 64).
    pub cache_capacity: usize,
    /// One solver for every contact pattern (every foot's force in the problem, swing feet held at
    /// zero) instead of one per pattern: no solver is ever set up after the first solve, so no tick
    /// allocates or stalls on a new pattern (gait transitions), at the price of a larger problem for
    /// gaits with feet in the air (default false).
    pub fixed_structure: bool,
}

impl Default for MpcConfig {
    fn default() -> Self {
        MpcConfig { horizon: 10, dt: 0.03, max_iterations: 50, tolerance: 1e-5, cache_capacity: 64, fixed_structure: false }
    }
}

impl MpcConfig {
    /// Checks every setting: the field and why, if one cannot work.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        if !(1..=MAX_HORIZON).contains(&self.horizon) {
            return Err(("horizon", format!("{} is outside 1..={MAX_HORIZON}", self.horizon)));
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(("dt", format!("{} s is not a positive number", self.dt)));
        }
        if self.max_iterations == 0 {
            return Err(("max_iterations", "must be at least 1".into()));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(("tolerance", format!("{} is outside (0, 1)", self.tolerance)));
        }
        if self.cache_capacity == 0 {
            return Err(("cache_capacity", "must be at least 1".into()));
        }
        Ok(())
    }
}

impl MpcWeights {
    /// Checks the weights: every one finite and non-negative.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        if let Some(w) = self.state.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
            return Err(("state", format!("{w} is not a finite non-negative weight")));
        }
        if !(self.force.is_finite() && self.force >= 0.0) {
            return Err(("force", format!("{} is not a finite non-negative weight", self.force)));
        }
        Ok(())
    }
}

/// Longest horizon: the contact pattern over the horizon is a 4-bit-per-step key in a `u128`.
pub const MAX_HORIZON: usize = 32;
