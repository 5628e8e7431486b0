//! Controller settings, each with its unit and default.

use quadgait_gait_core::{GaitId, GaitPeriods, SchedulerConfig};

/// A controller setting that cannot work: the field (as named in [`ControllerConfig`]) and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("controller setting {field}: {reason}")]
pub struct ConfigError {
    /// The field, e.g. `mpc.dt`.
    pub field: &'static str,
    /// Why it cannot work.
    pub reason: String,
}
use quadgait_mpc::{MpcConfig, MpcWeights};

/// How each gait's stride period follows the commanded speed.
///
/// A stance foot sweeps v·β·T under the body; the period is the one that keeps that sweep at
/// `stance_sweep`, bounded by the gait's longest and shortest period: T(v) = clamp(L / (β·v), T_min, T_max).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PeriodRule {
    /// Target stance sweep L (m). Default 0.2.
    pub stance_sweep: f64,
    /// Longest period of each gait (s), used at low speed: walk 0.6, trot 0.4, bound 0.26, run 0.3,
    /// trot-run 0.3 (a pair of feet cannot hold the body up for long).
    #[serde(with = "quadgait_gait_core::per_gait")]
    pub longest: [f64; 5],
    /// Shortest period of each gait (s): walk 0.3, trot 0.17, bound 0.2, run 0.2, trot-run 0.2.
    #[serde(with = "quadgait_gait_core::per_gait")]
    pub shortest: [f64; 5],
}

impl Default for PeriodRule {
    fn default() -> Self {
        PeriodRule { stance_sweep: 0.2, longest: [0.6, 0.4, 0.26, 0.3, 0.3], shortest: [0.3, 0.17, 0.2, 0.2, 0.2] }
    }
}

impl PeriodRule {
    /// The stride period of `gait` at forward speed `speed` (m/s).
    pub fn period(&self, gait: GaitId, speed: f64) -> f64 {
        let i = gait.index();
        let beta = gait.duty_factor();
        let ideal = self.stance_sweep / (beta * speed.abs().max(1e-3));
        ideal.clamp(self.shortest[i], self.longest[i])
    }

    /// The periods at low speed, as a scheduler configuration.
    pub fn base_periods(&self) -> GaitPeriods {
        GaitPeriods::new(self.longest).expect("valid default periods")
    }
}

/// Swing-leg settings.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SwingConfig {
    /// Apex height of the foot above the straight line from lift-off to touch-down (m). Default 0.08.
    pub apex_height: f64,
    /// Cartesian stiffness of the swing foot (N/m), base-frame x, y, z. Default (800, 800, 800).
    pub kp: [f64; 3],
    /// Cartesian damping of the swing foot (N·s/m). Default (20, 20, 20).
    pub kd: [f64; 3],
    /// Raibert velocity-feedback gain k in foothold += k·(v − v_des) (s). Default 0.1.
    pub velocity_feedback: f64,
    /// Largest foothold offset from the hip along x and y (m). Default (0.1, 0.12): a Go2 foot placed
    /// further ahead folds the knee until the calf meets the ground.
    pub max_offset: [f64; 2],
    /// How the foot follows its trajectory, per gait (index: gait id; during a transition, the law of
    /// the scheduler's current gait). Default: [`SwingLaw::JOINT`] for trot-run, [`SwingLaw::Cartesian`]
    /// for the others: per gait the law with fewer falls over the sweeps of `reproduce` (0°, ±6°, ±12°;
    /// ties: the lower mean J_e), except run, whose joint law fails the acceptance matrix's run 2.7 m/s
    /// flat cell (docs/locomotion.md). Trot-run lifts its legs off stretched far behind, where the
    /// Cartesian law straightens the knee.
    #[serde(with = "quadgait_gait_core::per_gait")]
    pub laws: [SwingLaw; 5],
    /// Whether a [`SwingLaw::Joint`] leg's PD runs in its motor drivers: the tick gives each motor the
    /// targets q*, q̇* and the gains K, D ([`MotorCommand`](quadgait_model::MotorCommand)), and the driver closes
    /// the loop on its own encoder at its own rate, instead of the tick closing it on the measured state.
    /// A reading that comes late then delays the trajectory, not the feedback. Default false. (Closed
    /// on a reading up to 16 ms old, as unitree_mujoco's bridge delivers them in real time, the
    /// daemon's swing calf ran to 30 rad/s and out of its range: docs/daemon.md.)
    pub on_motors: bool,
}

impl SwingConfig {
    /// The swing law of `gait`.
    pub fn law(&self, gait: GaitId) -> SwingLaw {
        self.laws[gait.index()]
    }
}

/// The feedback law of a swing leg.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum SwingLaw {
    /// A Cartesian PD at the foot, τ = Jᵀ(Kp·e + Kd·ė) (the MIT Cheetah software's). It knows nothing
    /// of the knee: a leg that lifts off nearly straight and far behind (a fast trot's rear leg) is
    /// pushed further straight by the force that should lift it, up to the calf's extension limit.
    /// The default.
    #[default]
    Cartesian,
    /// A joint PD about the inverse kinematics of the trajectory, τ = K(q* − q) + D(q̇* − q̇) with
    /// q̇* = J(q*)⁻¹v*, where K and D are the diagonals of JᵀKpJ and JᵀKdJ at the home pose (the
    /// Cartesian gains `kp`, `kd` seen from the joints) times `stiffness` and `damping`: the leg moves
    /// along its own bent-knee branch, inside its limits.
    Joint {
        /// Factor on the joint stiffness (> 0).
        stiffness: f64,
        /// Factor on the joint damping (> 0).
        damping: f64,
    },
}

impl SwingLaw {
    /// The joint law with half the stiffness and all the damping of the Cartesian gains seen from the
    /// joints (at the full stiffness a 2 m/s trot costs a third more energy).
    pub const JOINT: SwingLaw = SwingLaw::Joint { stiffness: 0.5, damping: 1.0 };
}

impl Default for SwingConfig {
    fn default() -> Self {
        SwingConfig { apex_height: 0.08, kp: [800.0; 3], kd: [20.0; 3], velocity_feedback: 0.1, max_offset: [0.1, 0.12], laws: [SwingLaw::Cartesian, SwingLaw::Cartesian, SwingLaw::Cartesian, SwingLaw::Cartesian, SwingLaw::JOINT], on_motors: false }
    }
}

/// Which rotational inertia the MPC's single rigid body gets (its mass is always the robot's total).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum InertiaModel {
    /// The whole robot frozen in the home pose (controller.md's single rigid body). With the feet planted
    /// the legs do not turn with the body, so this overstates the inertia the stance forces meet (about
    /// 5× in roll on the Go2: the legs carry most of it) and the MPC overcorrects at its own rate.
    Composite,
    /// The base body (trunk, head, hip rotors) about the whole robot's COM, plus `leg_fraction` of the
    /// legs' share of the composite inertia.
    Trunk {
        /// Fraction of the legs' contribution kept (0 = trunk only).
        leg_fraction: f64,
    },
}

impl InertiaModel {
    /// The inertia about the COM in base axes for this choice.
    pub fn inertia_about(&self, model: &quadgait_model::RobotModel, composite: &quadgait_model::CompositeInertia) -> nalgebra::Matrix3<f64> {
        match *self {
            InertiaModel::Composite => composite.inertia,
            InertiaModel::Trunk { leg_fraction } => {
                let base = &model.bodies[0];
                let d = base.com - composite.com;
                let trunk = base.inertia + base.mass * (nalgebra::Matrix3::identity() * d.norm_squared() - d * d.transpose());
                trunk + (composite.inertia - trunk) * leg_fraction
            }
        }
    }
}

/// Everything the locomotion controller needs to know.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerConfig {
    /// Control period (s): one tick per simulator step. Default 0.001.
    pub dt: f64,
    /// The MPC (horizon, step). Default N = 10, dt_mpc = 0.03 s; dt_mpc must be a whole number of ticks.
    pub mpc: MpcConfig,
    /// MPC cost weights per gait (index: gait id), α = 4e-5, regularised about the weight share.
    /// Default Q on (roll, pitch, yaw, x, y, z, ω, v) = (25, 25, 10, 50, 50, 100, 0.5, 0.5, 0.5, 5, 5, 2)
    /// for walk, trot and trot-run; bound and run have pitch 1 and ω_y 0: they carry the body on one
    /// pair of feet at a time, which they can only do while pitching. During a transition the softer
    /// of the two gaits' weights (elementwise) applies. The MIT weights are far softer still: with them
    /// (and the position reference this controller integrates) the Go2 drifts sideways and rolls over
    /// within seconds of standing.
    #[serde(with = "quadgait_gait_core::per_gait")]
    pub weights: [MpcWeights; 5],
    /// Friction coefficient the MPC plans with (below the ground's, for margin). Default 0.6.
    pub mu: f64,
    /// Largest normal force per stance foot (N). Default 220 (≈ 1.4 m·g for the Go2).
    pub f_max: f64,
    /// Gait transition duration T_s (s). Default 0.5.
    pub transition_duration: f64,
    /// Stride periods as a function of speed.
    pub periods: PeriodRule,
    /// Swing legs.
    pub swing: SwingConfig,
    /// Joint damping added on stance legs (N·m·s/rad). Default 0: the MPC does not know of it, and
    /// 0.5 N·m·s/rad already costs ≈10 % of the commanded speed.
    pub stance_damping: f64,
    /// Height of the COM above the ground, along the ground normal (m), on level ground. Default 0.34.
    pub body_height: f64,
    /// How much lower the COM is carried per radian of incline (m/rad). Default 0.19 (0.04 m lower on a
    /// 12° slope): pushing uphill needs less thigh torque from a lower body, and at 2.3 m/s up 12° the
    /// Go2's 23.7 N·m thighs saturate at the level-ground height.
    pub slope_height_drop: f64,
    /// Largest forward acceleration of the speed command (m/s²). Default 1.0.
    pub max_acceleration: f64,
    /// Gravitational acceleration (m/s²). Default 9.81.
    pub gravity: f64,
    /// Integral action on the body pitch: the MPC's pitch reference is offset by −k·∫(θ − θ_ref) dt
    /// (1/s). Default 2. Swinging legs and the feet's distance below the modelled contact point leave a
    /// steady nose-down moment the single rigid body does not see: without it the Go2 pitches 6° nose
    /// down trotting at 1.2 m/s and 10–14° in a fast trot-run.
    pub pitch_integral_gain: f64,
    /// Largest pitch offset the integral may apply (rad). Default 0.2.
    pub pitch_integral_limit: f64,
    /// The MPC body's rotational inertia. Default: the trunk plus a quarter of the legs.
    pub inertia: InertiaModel,
    /// While standing, hold the COM over the centre of the four feet (the position reference moves
    /// there) instead of where it was when standing began. Both trot diagonals then pass under the
    /// COM when walking starts; the stand-up left it off the centre of the feet (3.7 cm behind it in
    /// quadgait's simulator), and a trot's first stance on one diagonal pushed the body sideways and
    /// back at 0.2 m/s (docs/daemon.md, "The first step"). Default false (the
    /// simulator's studies were measured without it); the robot daemon sets it.
    pub stand_over_feet: bool,
}

fn default_weights() -> [MpcWeights; 5] {
    let firm = MpcWeights { state: [25.0, 25.0, 10.0, 50.0, 50.0, 100.0, 0.5, 0.5, 0.5, 5.0, 5.0, 2.0], ..MpcWeights::default() };
    let pitching = MpcWeights { state: [25.0, 1.0, 10.0, 50.0, 50.0, 100.0, 0.5, 0.0, 0.5, 5.0, 5.0, 2.0], ..firm };
    // walk, trot, bound, run, trot-run
    [firm, firm, pitching, pitching, firm]
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig {
            dt: 0.001,
            mpc: MpcConfig::default(),
            weights: default_weights(),
            mu: 0.6,
            f_max: 220.0,
            transition_duration: 0.5,
            periods: PeriodRule::default(),
            swing: SwingConfig::default(),
            stance_damping: 0.0,
            body_height: 0.34,
            slope_height_drop: 0.19,
            max_acceleration: 1.0,
            gravity: 9.81,
            pitch_integral_gain: 2.0,
            pitch_integral_limit: 0.2,
            stand_over_feet: false,
            inertia: InertiaModel::Trunk { leg_fraction: 0.25 },
        }
    }
}

impl ControllerConfig {
    /// The gait scheduler's configuration.
    pub fn scheduler(&self) -> SchedulerConfig {
        SchedulerConfig { transition_duration: self.transition_duration, periods: self.periods.base_periods() }
    }

    /// The MPC weights for the scheduler's state: the gait's own, or during a transition the softer of
    /// the two gaits' weights, elementwise.
    pub fn weights_for(&self, gait: GaitId, action: Option<quadgait_gait_core::Action>) -> MpcWeights {
        let mut w = self.weights[gait.index()];
        if let Some(a) = action {
            let other = self.weights[a.to().index()];
            for i in 0..12 {
                w.state[i] = w.state[i].min(other.state[i]);
            }
            w.force = w.force.min(other.force);
        }
        w
    }

    /// Checks every setting; the error names the field. [`crate::ControllerModel::new`] calls it.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let bad = |field, reason: String| Err(ConfigError { field, reason });
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return bad("dt", format!("{} s is not positive", self.dt));
        }
        if let Err((field, reason)) = self.mpc.validate() {
            return match field {
                "horizon" => bad("mpc.horizon", reason),
                "dt" => bad("mpc.dt", reason),
                "max_iterations" => bad("mpc.max_iterations", reason),
                "tolerance" => bad("mpc.tolerance", reason),
                "cache_capacity" => bad("mpc.cache_capacity", reason),
                other => bad("mpc", format!("{other}: {reason}")),
            };
        }
        for gait in GaitId::ALL {
            if let Err((field, reason)) = self.weights[gait.index()].validate() {
                return bad(if field == "state" { "weights.state" } else { "weights.force" }, format!("{}: {reason}", gait.name()));
            }
            let (longest, shortest) = (self.periods.longest[gait.index()], self.periods.shortest[gait.index()]);
            if !(shortest.is_finite() && shortest > 0.0 && longest.is_finite() && longest >= shortest) {
                return bad("periods", format!("{}: shortest {shortest} s and longest {longest} s are not 0 < shortest <= longest", gait.name()));
            }
        }
        if !(self.periods.stance_sweep.is_finite() && self.periods.stance_sweep > 0.0) {
            return bad("periods.stance_sweep", format!("{} m is not a positive number", self.periods.stance_sweep));
        }
        let swing = &self.swing;
        for (field, values) in [("swing.kp", &swing.kp[..]), ("swing.kd", &swing.kd[..]), ("swing.max_offset", &swing.max_offset[..]), ("swing.apex_height", &[swing.apex_height][..]), ("swing.velocity_feedback", &[swing.velocity_feedback][..])] {
            if let Some(v) = values.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                return bad(field, format!("{v} is not a finite non-negative number"));
            }
        }
        if ((self.mpc.dt / self.dt) - self.ticks_per_mpc() as f64).abs() > 1e-6 {
            return bad("mpc.dt", format!("{} s is not a whole number of {} s ticks", self.mpc.dt, self.dt));
        }
        if !(self.slope_height_drop.is_finite() && self.slope_height_drop >= 0.0) {
            return bad("slope_height_drop", format!("{} m/rad is not a non-negative number", self.slope_height_drop));
        }
        for (field, v) in [("mu", self.mu), ("f_max", self.f_max), ("body_height", self.body_height), ("max_acceleration", self.max_acceleration), ("gravity", self.gravity)] {
            if !(v.is_finite() && v > 0.0) {
                return bad(field, format!("{v} is not a positive number"));
            }
        }
        for (field, v) in [("pitch_integral_gain", self.pitch_integral_gain), ("pitch_integral_limit", self.pitch_integral_limit), ("stance_damping", self.stance_damping)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(field, format!("{v} is not a non-negative number"));
            }
        }
        if !(self.transition_duration.is_finite() && self.transition_duration > 0.0) {
            return bad("transition_duration", format!("{} s is not a finite positive number", self.transition_duration));
        }
        if let InertiaModel::Trunk { leg_fraction } = self.inertia
            && !(leg_fraction.is_finite() && (0.0..=1.0).contains(&leg_fraction))
        {
            return bad("inertia.leg_fraction", format!("{leg_fraction} is outside [0, 1]"));
        }
        for law in self.swing.laws {
            if let SwingLaw::Joint { stiffness, damping } = law {
                for (field, v) in [("swing.laws.stiffness", stiffness), ("swing.laws.damping", damping)] {
                    if !(v.is_finite() && v > 0.0) {
                        return bad(field, format!("{v} is not a positive number"));
                    }
                }
            }
        }
        Ok(())
    }

    /// Control ticks per MPC step.
    pub fn ticks_per_mpc(&self) -> usize {
        (self.mpc.dt / self.dt).round().max(1.0) as usize
    }
}
