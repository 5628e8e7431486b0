//! # quadgait-mpc
//!
//! The convex model-predictive controller of Di Carlo et al., "Dynamic Locomotion in the MIT Cheetah 3
//! Through Convex Model-Predictive Control" (IROS 2018), solved with Clarabel. It knows nothing of any
//! simulator: a body state, a reference over the horizon, foot positions and a contact schedule go in;
//! ground reaction forces for every step of the horizon come out.
//!
//! **Model.** The robot is one rigid body of mass m and inertia I. State (12): roll, pitch, yaw (ZYX),
//! COM position, angular velocity and linear velocity (world frame). Over step k of length dt the
//! orientation kinematics are linearised at the reference orientation (Θ̇ = E(Θ_ref)⁻¹ ω), the world
//! inertia is R_ref I Rᵀ_ref, and the forces f_i of the stance feet at r_i (relative to the COM) act as
//! ω̇ = I_w⁻¹ Σ r_i × f_i, v̇ = Σ f_i / m + g. The state transition is exact (its matrix is nilpotent:
//! e^{A dt} = I + A dt), gravity is held exactly, the forces enter as B dt (see [`discrete_dynamics`]).
//!
//! **QP.** minimise Σ_k (x_k − x_ref,k)ᵀ Q (x_k − x_ref,k) + α Σ_k |u_k − u_ref,k|² over states and stance
//! forces (u_ref: the weight shared by the stance feet, or zero as in the paper; see [`ForceRegularization`]),
//! subject to the dynamics and, for each stance foot, the friction pyramid |f·t_j| ≤ μ f·n in the contact
//! frame (normal n, tangents t_1, t_2) and f_min ≤ f·n ≤ f_max. Swing feet have no force variables.
//!
//! **Solving.** The sparse form (states and forces both variables) is built once per contact pattern
//! over the horizon and cached ([`MpcConfig::cache_capacity`] patterns, least recently used evicted);
//! each solve rewrites the matrix and vector values in place with Clarabel's data updating, so the KKT
//! pattern and its symbolic factorisation are reused (presolve off, structural zeros kept). The QP is
//! scaled for the interior-point method without changing its optimum: positions and yaw are measured
//! from the body's own now (so convergence means the same wherever the robot is), and the force
//! variables are in units of the robot's weight m·g₀ (a trot solve then takes ≈ 5.4 iterations instead
//! of 7). The plans returned are in the world frame and newtons.
//!
//! **Outcomes.** Bad settings, dimensions or non-finite inputs are errors ([`MpcError`]), refused before
//! solving. A well-formed problem always gives an [`MpcSolution`] whose [`SolveStatus`] says how the
//! solve ended (solved, solved inaccurately, iteration limit, infeasible, numerical failure); only the
//! first two carry a plan ([`SolveStatus::has_plan`]). Returned forces are always finite.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Per-leg and per-row index loops mirror the equations (leg i, row r of A_k); iterators would hide them.
#![allow(clippy::needless_range_loop)]

mod config;
mod dynamics;
mod layout;
mod problem;
mod solver;

pub use config::{ForceRegularization, MpcConfig, MpcWeights};
pub use dynamics::{discrete_dynamics, euler_rate_inverse, DiscreteDynamics};
pub use problem::MpcProblem;
pub use solver::{BodyState, ConvexMpc, MpcCacheState, MpcError, MpcInput, MpcSolution, SolveStatus, STATE_DIM};
