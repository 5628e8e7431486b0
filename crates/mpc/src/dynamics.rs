//! The single-rigid-body dynamics, linearised and discretised for one MPC step.

use nalgebra::{Matrix3, Rotation3, SMatrix, SVector, Vector3};

/// The inverse of the ZYX Euler-rate matrix: Θ̇ = E⁻¹(roll, pitch, yaw) ω for a world-frame ω.
///
/// ω = E Θ̇ with E = [[cψ cθ, −sψ, 0], [sψ cθ, cψ, 0], [−sθ, 0, 1]] (columns: roll, pitch and yaw rates).
/// Singular at pitch ±90°.
pub fn euler_rate_inverse(_roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    // Solved by hand: rows give roll, pitch, yaw rates.
    Matrix3::new(
        cy / cp, sy / cp, 0.0, //
        -sy, cy, 0.0, //
        cy * sp / cp, sy * sp / cp, 1.0,
    )
}

/// x_{k+1} = A x_k + Σ_i B_i f_i + c for one step.
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteDynamics {
    /// State transition (12 × 12).
    pub a: SMatrix<f64, 12, 12>,
    /// Input matrix of each foot (12 × 3), FR FL RR RL.
    pub b: [SMatrix<f64, 12, 3>; 4],
    /// Affine term (gravity).
    pub c: SVector<f64, 12>,
}

/// Discretises the single-rigid-body model over `dt` under a zero-order hold on the forces, linearised
/// at the orientation (`roll`, `pitch`, `yaw`), with feet at `feet` relative to the COM (world frame).
pub fn discrete_dynamics(
    dt: f64,
    mass: f64,
    body_inertia: &Matrix3<f64>,
    (roll, pitch, yaw): (f64, f64, f64),
    feet: &[Vector3<f64>; 4],
    gravity: f64,
) -> DiscreteDynamics {
    let t = euler_rate_inverse(roll, pitch, yaw);
    let r = Rotation3::from_euler_angles(roll, pitch, yaw);
    let world_inertia = r.matrix() * body_inertia * r.matrix().transpose();
    let inv_inertia = world_inertia.try_inverse().unwrap_or_else(Matrix3::zeros);
    // Continuous A: Θ̇ = T ω, ṗ = v. A² = 0, so e^{A dt} = I + A dt exactly. The forces and gravity
    // enter as B dt and g dt (forward Euler, as in Di Carlo et al.): the dt²/2 terms by which they would
    // move Θ and p within their own step are left out, which halves B's non-zeros and the KKT fill
    // (≈10 % of the solve) at f·dt²/(2m) ≈ 0.3 mm of position per step for a 100 N force. Forces and
    // gravity are treated alike, so a stance force of m·g holds the body exactly still.
    let mut a_c = SMatrix::<f64, 12, 12>::zeros();
    a_c.fixed_view_mut::<3, 3>(0, 6).copy_from(&t);
    a_c.fixed_view_mut::<3, 3>(3, 9).copy_from(&Matrix3::identity());
    let a = SMatrix::<f64, 12, 12>::identity() + a_c * dt;
    let b = feet.map(|foot| {
        let mut b_c = SMatrix::<f64, 12, 3>::zeros();
        b_c.fixed_view_mut::<3, 3>(6, 0).copy_from(&(inv_inertia * foot.cross_matrix()));
        b_c.fixed_view_mut::<3, 3>(9, 0).copy_from(&(Matrix3::identity() / mass));
        b_c * dt
    });
    let mut g = SVector::<f64, 12>::zeros();
    g[11] = -gravity;
    DiscreteDynamics { a, b, c: g * dt }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_rate_inverse_inverts_the_rate_matrix() {
        let (roll, pitch, yaw): (f64, f64, f64) = (0.1, -0.2, 0.7);
        let (sy, cy) = yaw.sin_cos();
        let (sp, cp) = pitch.sin_cos();
        let e = Matrix3::new(cy * cp, -sy, 0.0, sy * cp, cy, 0.0, -sp, 0.0, 1.0);
        assert!((euler_rate_inverse(roll, pitch, yaw) * e - Matrix3::identity()).norm() < 1e-12);
    }

    #[test]
    fn free_fall_follows_the_euler_steps() {
        let dt = 0.03;
        let d = discrete_dynamics(dt, 15.0, &Matrix3::identity(), (0.0, 0.0, 0.0), &[Vector3::zeros(); 4], 9.81);
        let mut x = SVector::<f64, 12>::zeros();
        x[11] = 1.0; // rising at 1 m/s
        for _ in 0..10 {
            x = d.a * x + d.c;
        }
        // p_N = v0·N·dt − g·dt²·N(N−1)/2, v_N = v0 − g·N·dt.
        assert!((x[5] - (0.3 - 9.81 * dt * dt * 45.0)).abs() < 1e-12, "height {}", x[5]);
        assert!((x[11] - (1.0 - 9.81 * 0.3)).abs() < 1e-12);
    }

    #[test]
    fn the_weight_on_the_feet_holds_the_body_still() {
        let feet = [Vector3::new(0.2, -0.1, -0.3), Vector3::new(0.2, 0.1, -0.3), Vector3::new(-0.2, -0.1, -0.3), Vector3::new(-0.2, 0.1, -0.3)];
        let d = discrete_dynamics(0.03, 15.0, &Matrix3::identity(), (0.0, 0.0, 0.0), &feet, 9.81);
        let mut x = SVector::<f64, 12>::zeros();
        x[5] = 0.3;
        let mut next = d.a * x + d.c;
        for b in &d.b {
            next += b * Vector3::new(0.0, 0.0, 15.0 * 9.81 / 4.0);
        }
        assert!((next - x).norm() < 1e-12);
    }
}
