//! The fallback when the MPC has no valid plan: a balance controller. PD laws on the body's height,
//! attitude and velocity give the wrench the body needs; the stance feet share it by regularised least
//! squares and each force is cut back into its friction cone and force limit. Fixed-size, allocation-free.

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};
use quadgait_model::LEG_COUNT;

/// Stiffness of the height and attitude loops (1/s²): ω = 10 rad/s.
const KP: f64 = 100.0;
/// Damping of the height and attitude loops (1/s): critically damped with [`KP`].
const KD: f64 = 20.0;
/// Damping of the horizontal velocity error (1/s).
const KV: f64 = 5.0;

/// The body's state and what it should do, in the world frame.
pub(crate) struct BalanceInput<'a> {
    pub mass: f64,
    pub gravity: f64,
    /// Body inertia about the COM, body frame.
    pub inertia: &'a Matrix3<f64>,
    pub rotation: &'a Matrix3<f64>,
    pub rpy: (f64, f64, f64),
    pub omega: &'a Vector3<f64>,
    pub com: &'a Vector3<f64>,
    pub com_velocity: &'a Vector3<f64>,
    /// Target COM height (world z), pitch and velocity.
    pub height: f64,
    pub pitch: f64,
    pub velocity: &'a Vector3<f64>,
    pub feet: &'a [Vector3<f64>; LEG_COUNT],
    pub stance: &'a [bool; LEG_COUNT],
    pub normals: &'a [Vector3<f64>; LEG_COUNT],
    pub mu: f64,
    pub f_max: f64,
}

/// The stance-foot forces (world frame, on the robot) that hold the body; swing feet get none.
pub(crate) fn balance_forces(b: &BalanceInput<'_>) -> [Vector3<f64>; LEG_COUNT] {
    let (roll, pitch, _) = b.rpy;
    let v = b.com_velocity;
    let accel = Vector3::new(KV * (b.velocity.x - v.x), KV * (b.velocity.y - v.y), KP * (b.height - b.com.z) + KD * (b.velocity.z - v.z) + b.gravity);
    let force = accel * b.mass;
    let alpha = Vector3::new(KP * (0.0 - roll) - KD * b.omega.x, KP * (b.pitch - pitch) - KD * b.omega.y, -KD * b.omega.z);
    let torque = (b.rotation * b.inertia * b.rotation.transpose()) * alpha;
    let wrench = Vector6::new(force.x, force.y, force.z, torque.x, torque.y, torque.z);

    // Grasp matrix: a stance foot's force f at lever r adds (f, r × f) to the wrench.
    let mut grasp = SMatrix::<f64, 6, 12>::zeros();
    for leg in 0..LEG_COUNT {
        if !b.stance[leg] {
            continue;
        }
        let r = b.feet[leg] - b.com;
        grasp.fixed_view_mut::<3, 3>(0, 3 * leg).copy_from(&Matrix3::identity());
        grasp.fixed_view_mut::<3, 3>(3, 3 * leg).copy_from(&r.cross_matrix());
    }
    let gram: Matrix6<f64> = grasp * grasp.transpose();
    let regularised = gram + Matrix6::identity() * (1e-6 * gram.trace().max(1.0));
    let Some(inverse) = regularised.try_inverse() else { return [Vector3::zeros(); LEG_COUNT] };
    let all = grasp.transpose() * (inverse * wrench);

    std::array::from_fn(|leg| {
        if !b.stance[leg] {
            return Vector3::zeros();
        }
        let f = Vector3::new(all[3 * leg], all[3 * leg + 1], all[3 * leg + 2]);
        let n = b.normals[leg];
        let normal = f.dot(&n).clamp(0.0, b.f_max);
        let tangential = f - n * f.dot(&n);
        let limit = b.mu * normal;
        let t = tangential.norm();
        n * normal + if t > limit { tangential * (limit / t) } else { tangential }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_feet_under_a_level_body_at_its_height_carry_its_weight_evenly() {
        let inertia = Matrix3::from_diagonal(&Vector3::new(0.1, 0.25, 0.3));
        let feet = [Vector3::new(0.2, -0.15, 0.0), Vector3::new(0.2, 0.15, 0.0), Vector3::new(-0.2, -0.15, 0.0), Vector3::new(-0.2, 0.15, 0.0)];
        let input = BalanceInput {
            mass: 15.0,
            gravity: 9.81,
            inertia: &inertia,
            rotation: &Matrix3::identity(),
            rpy: (0.0, 0.0, 0.0),
            omega: &Vector3::zeros(),
            com: &Vector3::new(0.0, 0.0, 0.3),
            com_velocity: &Vector3::zeros(),
            height: 0.3,
            pitch: 0.0,
            velocity: &Vector3::zeros(),
            feet: &feet,
            stance: &[true; 4],
            normals: &[Vector3::z(); 4],
            mu: 0.6,
            f_max: 200.0,
        };
        let forces = balance_forces(&input);
        for f in forces {
            assert!((f - Vector3::new(0.0, 0.0, 15.0 * 9.81 / 4.0)).norm() < 1e-3, "{f}");
        }
        // A body rolled to the right gets more push from the right feet (FR, RR at −y).
        let rolled = BalanceInput { rpy: (0.1, 0.0, 0.0), ..input };
        let f = balance_forces(&rolled);
        assert!(f[0].z > f[1].z && f[2].z > f[3].z, "{f:?}");
        // A swing foot gets nothing, and every force stays in its cone.
        let lifted = BalanceInput { stance: &[true, false, false, true], com_velocity: &Vector3::new(1.0, 0.0, 0.0), ..rolled };
        let f = balance_forces(&lifted);
        assert_eq!(f[1], Vector3::zeros());
        for leg in [0, 3] {
            assert!(f[leg].z >= 0.0 && f[leg].xy().norm() <= 0.6 * f[leg].z + 1e-9);
        }
    }
}
