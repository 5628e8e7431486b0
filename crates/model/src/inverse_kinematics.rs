//! Leg inverse kinematics: the joint angles that put a foot at a point of the base frame, found by
//! damped Newton steps from a guess and kept inside the joint limits, so that a leg never changes its
//! knee branch (the Go2's calf limits exclude the straight and the reversed knee).

use nalgebra::{Matrix3, Vector3};

use crate::kinematics::LegKinematics;
use crate::robot::RobotModel;

/// Result of [`RobotModel::leg_inverse_kinematics`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegInverse {
    /// Joint angles (hip, thigh, calf) inside the joint limits.
    pub q: [f64; 3],
    /// Distance from the foot at `q` to the target (m): 0 up to the tolerance where the target is
    /// reachable, the shortfall where it is not (the leg as close as its limits let it).
    pub residual: f64,
    /// The leg's kinematics at `q` (foot, Jacobians).
    pub kinematics: LegKinematics,
}

/// Newton steps at most; from a swing leg's measured angles (the target a few mm to cm away) 2–4
/// suffice.
const MAX_ITERATIONS: usize = 12;
/// Damping λ² of the least-squares step (m²): bounds the step at a singular (straight) leg.
const DAMPING: f64 = 1e-4;
/// Convergence tolerance on the foot position (m).
const TOLERANCE: f64 = 1e-7;

impl RobotModel {
    /// The joint angles of leg `leg` (0..3, FR FL RR RL) that put its foot-sphere centre at `target`
    /// (base frame), by damped least-squares Newton steps Δq = Jᵀ(JJᵀ + λ²I)⁻¹ e from `guess`, each
    /// iterate clamped to the joint limits (a joint held at a limit leaves the step to the others) and
    /// halved until it brings the foot closer. A target out of reach gives the closest pose the limits
    /// allow, with its `residual`. Deterministic and allocation-free.
    pub fn leg_inverse_kinematics(&self, leg: usize, target: &Vector3<f64>, guess: [f64; 3]) -> LegInverse {
        let joints = self.legs[leg].joints.map(|j| &self.joints[j]);
        let clamp = |q: [f64; 3]| -> [f64; 3] { std::array::from_fn(|k| q[k].clamp(joints[k].lower, joints[k].upper)) };
        let mut q = clamp(guess);
        let mut kin = self.leg_kinematics(leg, q);
        let mut residual = (target - kin.foot).norm();
        for _ in 0..MAX_ITERATIONS {
            if residual < TOLERANCE {
                break;
            }
            let e = target - kin.foot;
            // A joint at a limit that the step would push through is held there: its column is dropped
            // and the others take the step.
            let mut j = kin.jacobian;
            let mut step = damped_least_squares(&j, &e, DAMPING);
            for k in 0..3 {
                let pushed_out = (q[k] <= joints[k].lower && step[k] < 0.0) || (q[k] >= joints[k].upper && step[k] > 0.0);
                if pushed_out {
                    j.set_column(k, &Vector3::zeros());
                    step = damped_least_squares(&j, &e, DAMPING);
                }
            }
            // Backtrack until the step brings the foot closer.
            let mut scale = 1.0;
            let mut accepted = None;
            for _ in 0..6 {
                let next = clamp([q[0] + scale * step.x, q[1] + scale * step.y, q[2] + scale * step.z]);
                let next_kin = self.leg_kinematics(leg, next);
                let next_residual = (target - next_kin.foot).norm();
                if next_residual < residual {
                    accepted = Some((next, next_kin, next_residual));
                    break;
                }
                scale *= 0.5;
            }
            let Some((next, next_kin, next_residual)) = accepted else { break };
            (q, kin, residual) = (next, next_kin, next_residual);
        }
        LegInverse { q, residual, kinematics: kin }
    }
}

/// The damped least-squares solution Jᵀ(JJᵀ + λ²I)⁻¹e of J·x = e (`damping` = λ², > 0): bounded where
/// J is singular (a straight leg). Zero if the system cannot be factored.
pub fn damped_least_squares(j: &Matrix3<f64>, e: &Vector3<f64>, damping: f64) -> Vector3<f64> {
    let jjt = j * j.transpose() + Matrix3::identity() * damping;
    jjt.cholesky().map_or(Vector3::zeros(), |c| j.transpose() * c.solve(e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::HOME_LEG;

    fn go2() -> RobotModel {
        RobotModel::go2()
    }

    #[test]
    fn recovers_the_joint_angles_of_reachable_feet_on_the_bent_knee_branch() {
        let robot = go2();
        // Postures across a stride: far behind and nearly straight, under the hip, folded ahead.
        let postures = [[0.0, 0.8, -1.5], [0.1, 1.4, -1.0], [-0.2, 0.2, -2.2], [0.3, -0.4, -1.2], [0.0, 1.6, -0.9]];
        for leg in 0..4 {
            for q in postures {
                let target = robot.leg_kinematics(leg, q).foot;
                let solution = robot.leg_inverse_kinematics(leg, &target, HOME_LEG);
                assert!(solution.residual < 1e-6, "leg {leg} {q:?}: residual {}", solution.residual);
                for k in 0..3 {
                    assert!((solution.q[k] - q[k]).abs() < 1e-4, "leg {leg} {q:?}: found {:?}", solution.q);
                }
            }
        }
    }

    #[test]
    fn a_target_out_of_reach_leaves_the_leg_inside_its_limits_and_reports_the_shortfall() {
        let robot = go2();
        let home = robot.leg_kinematics(2, HOME_LEG).foot;
        // 0.3 m below the home foot: beyond the 0.40 m reach of the leg.
        let target = home - Vector3::new(0.0, 0.0, 0.3);
        let solution = robot.leg_inverse_kinematics(2, &target, HOME_LEG);
        let calf = &robot.joints[robot.legs[2].joints[2]];
        assert!(solution.q[2] <= calf.upper && solution.q[2] >= calf.lower);
        // The closest pose by brute force over a grid of the joint ranges (0.02 rad): no better.
        let ranges = robot.legs[2].joints.map(|j| (robot.joints[j].lower, robot.joints[j].upper));
        let grid = |k: usize, i: usize| (ranges[k].0 + 0.02 * i as f64).min(ranges[k].1);
        let count = |k: usize| ((ranges[k].1 - ranges[k].0) / 0.02).ceil() as usize + 1;
        let mut best = f64::INFINITY;
        for a in 0..count(0) {
            for b in 0..count(1) {
                for c in 0..count(2) {
                    best = best.min((robot.leg_kinematics(2, [grid(0, a), grid(1, b), grid(2, c)]).foot - target).norm());
                }
            }
        }
        assert!(solution.residual > 0.15 && solution.residual <= best + 1e-4, "{solution:?}, grid best {best}");
        let reached = robot.leg_kinematics(2, solution.q).foot;
        assert!(((reached - target).norm() - solution.residual).abs() < 1e-12, "the residual is the final pose's");
    }
}
