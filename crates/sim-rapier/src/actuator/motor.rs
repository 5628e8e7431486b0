//! One joint's motor: its torque–speed envelope, its losses and its electrical power.

use serde::Serialize;

/// A geared permanent-magnet motor driving one joint, described at the joint (output) side except
/// where a field says otherwise. The Go2's values, with their sources, are in `docs/actuators.md`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MotorParameters {
    /// Largest torque at the joint, the driver's current limit (N·m).
    pub peak_torque: f64,
    /// Joint speed at which the motor's back-EMF reaches the supply voltage: no torque is left for
    /// driving the joint faster (rad/s).
    pub no_load_speed: f64,
    /// Gear reduction N from the rotor to the joint.
    pub gear_ratio: f64,
    /// Reflected rotor inertia about the joint axis, I_rotor·N² (kg·m²).
    pub armature: f64,
    /// Viscous friction at the joint (N·m·s/rad).
    pub viscous: f64,
    /// Coulomb (dry) friction at the joint (N·m): the torque a joint at rest holds without moving.
    pub coulomb: f64,
    /// Motor torque constant at the rotor, K_t = τ_m / I (N·m/A), equal to the back-EMF constant.
    pub torque_constant: f64,
    /// Winding resistance of the DC-equivalent motor (Ω): copper loss I²R.
    pub resistance: f64,
}

/// What a motor did with its electrical power during a step (W).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct MotorPower {
    /// Mechanical power at the joint, τ·q̇ (negative when braking).
    pub mechanical: f64,
    /// Copper loss I²R.
    pub copper: f64,
    /// Electrical power drawn from the battery, τ_m ω_m + I²R, with negative power counted at the
    /// configured regeneration share (0 by default: dissipated).
    pub electrical: f64,
}

/// Rotor inertia of the GO-M8010-6 about its spin axis (kg·m²): the URDF's `*_rotor` links.
const GO2_ROTOR_INERTIA: f64 = 0.000111842;
/// Gear ratio of the hip and thigh motors (GO-M8010-6).
const GO2_GEAR: f64 = 6.33;
/// Gear ratio of the knee: the motor's 6.33 times the linkage's 45.43 / 23.7 = 30.1 / 15.70.
const GO2_KNEE_GEAR: f64 = 6.33 * 45.43 / 23.7;
/// Supply voltage the no-load speeds refer to: the Go2 battery's nominal 28.8 V (V).
const GO2_SUPPLY: f64 = 28.8;
/// Motor constant K_m = K_t / √R of an 80 × 10 mm stator (N·m/√W), from a datasheet of the same
/// frame size (docs/actuators.md); K_m does not depend on the winding.
const GO2_MOTOR_CONSTANT: f64 = 0.307;

/// Back-EMF (= torque) constant from the supply voltage and the no-load rotor speed.
const GO2_KT: f64 = GO2_SUPPLY / (30.1 * GO2_GEAR);
/// Resistance from K_m: R = K_t² / K_m².
const GO2_R: f64 = (GO2_KT * GO2_KT) / (GO2_MOTOR_CONSTANT * GO2_MOTOR_CONSTANT);

impl MotorParameters {
    /// The Go2's hip, thigh and knee motors (docs/actuators.md).
    pub const GO2: [MotorParameters; 3] = [
        MotorParameters::go2(23.7, 30.1, GO2_GEAR),
        MotorParameters::go2(23.7, 30.1, GO2_GEAR),
        MotorParameters::go2(45.43, 15.70, GO2_KNEE_GEAR),
    ];

    const fn go2(peak_torque: f64, no_load_speed: f64, gear_ratio: f64) -> MotorParameters {
        MotorParameters {
            peak_torque,
            no_load_speed,
            gear_ratio,
            armature: GO2_ROTOR_INERTIA * gear_ratio * gear_ratio,
            // unitree_mujoco's go2.xml: damping 0.1, frictionloss 0.2 on every joint.
            viscous: 0.1,
            coulomb: 0.2,
            torque_constant: GO2_KT,
            resistance: GO2_R,
        }
    }

    /// Checks every field; the error names the field and the reason.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let fields = [
            ("peak_torque", self.peak_torque, true),
            ("no_load_speed", self.no_load_speed, true),
            ("gear_ratio", self.gear_ratio, true),
            ("armature", self.armature, false),
            ("viscous", self.viscous, false),
            ("coulomb", self.coulomb, false),
            ("torque_constant", self.torque_constant, true),
            ("resistance", self.resistance, false),
        ];
        for (field, v, positive) in fields {
            if !v.is_finite() || v < 0.0 || (positive && v == 0.0) {
                let need = if positive { "a finite positive number" } else { "a finite non-negative number" };
                return Err((field, format!("{v} is not {need}")));
            }
        }
        if self.coulomb > 0.0 && self.armature == 0.0 {
            return Err(("armature", "0 with Coulomb friction: the friction model needs the armature as the joint's inertia bound".to_string()));
        }
        if self.peak_torque >= self.stall_torque() {
            return Err(("peak_torque", format!("{} N·m is not below the stall torque {:.2} N·m the supply allows", self.peak_torque, self.stall_torque())));
        }
        Ok(())
    }

    /// Supply voltage implied by the no-load speed: K_t · N · ω₀ (V).
    pub fn supply_voltage(&self) -> f64 {
        self.torque_constant * self.gear_ratio * self.no_load_speed
    }

    /// Joint torque at zero speed that the supply voltage alone would allow, N K_t V / R (N·m);
    /// infinite for a motor without resistance.
    pub fn stall_torque(&self) -> f64 {
        if self.resistance == 0.0 {
            return f64::INFINITY;
        }
        self.gear_ratio * self.torque_constant * self.supply_voltage() / self.resistance
    }

    /// Largest torque magnitude the motor can apply in the direction of `sign` (±1) at joint speed `qd`:
    /// the current limit, and, while driving the joint (torque and speed of one sign), the voltage
    /// limit `stall · (1 − |q̇| / ω₀)`, zero beyond the no-load speed. Braking is bounded by the current
    /// limit only (the back-EMF helps the current).
    pub fn available_torque(&self, sign: f64, qd: f64) -> f64 {
        if sign * qd <= 0.0 {
            return self.peak_torque;
        }
        let voltage_limited = self.stall_torque() * (1.0 - qd.abs() / self.no_load_speed);
        voltage_limited.clamp(0.0, self.peak_torque)
    }

    /// `tau` limited to the envelope at joint speed `qd`, and whether it was limited: asked for beyond
    /// the envelope by more than a command's precision. (A torque a controller holds at the envelope
    /// reaches the motor as LowCmd's f32, which rounds above it in about half the steps; that is at
    /// the envelope, not beyond it.)
    pub fn limit(&self, tau: f64, qd: f64) -> (f64, bool) {
        let max = self.available_torque(tau.signum(), qd);
        if tau.abs() > max {
            (max.copysign(tau), tau.abs() > max * (1.0 + f64::from(f32::EPSILON)))
        } else {
            (tau, false)
        }
    }

    /// The Coulomb friction torque for a step of `dt` on a joint moving at `qd` whose motor applies `tau`
    /// (N·m), stiction-aware and without chatter:
    /// - sliding (|q̇| at least the speed friction can take away in one step, F_c dt / I_a): −F_c sign(q̇);
    /// - sticking (slower): the torque that holds the joint against its motor and takes its remaining
    ///   speed away in the step, −(τ + I_a q̇ / dt), bounded by ±F_c.
    ///
    /// The armature I_a bounds the joint's effective inertia from below (it is the joint's diagonal
    /// term; the rest of the robot only adds to it), so friction can never reverse a joint within a
    /// step. A joint loaded by its motor below F_c does not creep; above it, it breaks away.
    pub fn coulomb_torque(&self, tau: f64, qd: f64, dt: f64) -> f64 {
        if self.coulomb == 0.0 {
            return 0.0;
        }
        let bleed = self.armature * qd / dt;
        if bleed.abs() >= self.coulomb {
            return -self.coulomb.copysign(qd);
        }
        -(tau + bleed).clamp(-self.coulomb, self.coulomb)
    }

    /// Current in the DC-equivalent winding for joint torque `tau` (A).
    pub fn current(&self, tau: f64) -> f64 {
        tau / (self.gear_ratio * self.torque_constant)
    }

    /// Electrical power of the motor applying joint torque `tau` at joint speed `qd`, with `regeneration`
    /// the share of negative power recovered.
    pub fn electrical_power(&self, tau: f64, qd: f64, regeneration: f64) -> MotorPower {
        let mechanical = tau * qd;
        let i = self.current(tau);
        let copper = i * i * self.resistance;
        let total = mechanical + copper;
        let electrical = if total < 0.0 { regeneration * total } else { total };
        MotorPower { mechanical, copper, electrical }
    }
}

/// Serde for the three motors of a leg (`[MotorParameters; 3]`: hip, thigh, calf) as a table keyed by
/// joint name. A joint, or a field of one, that the table leaves out takes the Go2's value
/// ([`MotorParameters::GO2`]); a settings file laid over a base keeps the base's instead.
pub(crate) mod per_joint {
    use serde::ser::SerializeMap;
    use serde::{Deserialize, Deserializer, Serializer};

    use super::MotorParameters;

    const JOINTS: [&str; 3] = ["hip", "thigh", "calf"];

    /// Some of a motor's fields.
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Partial {
        peak_torque: Option<f64>,
        no_load_speed: Option<f64>,
        gear_ratio: Option<f64>,
        armature: Option<f64>,
        viscous: Option<f64>,
        coulomb: Option<f64>,
        torque_constant: Option<f64>,
        resistance: Option<f64>,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Leg {
        hip: Option<Partial>,
        thigh: Option<Partial>,
        calf: Option<Partial>,
    }

    pub fn serialize<S: Serializer>(motors: &[MotorParameters; 3], s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(3))?;
        for (name, m) in JOINTS.iter().zip(motors) {
            map.serialize_entry(name, m)?;
        }
        map.end()
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[MotorParameters; 3], D::Error> {
        let leg = Leg::deserialize(d)?;
        let fill = |p: Option<Partial>, base: MotorParameters| match p {
            None => base,
            Some(p) => MotorParameters {
                peak_torque: p.peak_torque.unwrap_or(base.peak_torque),
                no_load_speed: p.no_load_speed.unwrap_or(base.no_load_speed),
                gear_ratio: p.gear_ratio.unwrap_or(base.gear_ratio),
                armature: p.armature.unwrap_or(base.armature),
                viscous: p.viscous.unwrap_or(base.viscous),
                coulomb: p.coulomb.unwrap_or(base.coulomb),
                torque_constant: p.torque_constant.unwrap_or(base.torque_constant),
                resistance: p.resistance.unwrap_or(base.resistance),
            },
        };
        let go2 = MotorParameters::GO2;
        Ok([fill(leg.hip, go2[0]), fill(leg.thigh, go2[1]), fill(leg.calf, go2[2])])
    }
}
