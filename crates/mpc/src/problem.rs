//! An MPC problem that owns its data: filled from an [`MpcInput`] without allocating (its buffers are
//! sized once for a horizon), read back as one. It lets a problem cross to another thread, e.g. a
//! robot's real-time loop handing its MPC to a solver thread.

use nalgebra::{Matrix3, Vector3};

use crate::config::MpcWeights;
use crate::solver::{BodyState, MpcInput, STATE_DIM};

/// An owned copy of an [`MpcInput`] for a fixed horizon.
#[derive(Clone, Debug, PartialEq)]
pub struct MpcProblem {
    state: BodyState,
    reference: Vec<[f64; STATE_DIM]>,
    feet: Vec<[Vector3<f64>; 4]>,
    contacts: Vec<[bool; 4]>,
    normals: [Vector3<f64>; 4],
    mass: f64,
    inertia: Matrix3<f64>,
    mu: f64,
    f_min: f64,
    f_max: f64,
    weights: MpcWeights,
    gravity: f64,
}

impl MpcProblem {
    /// An empty problem for `horizon` steps (allocates its buffers once).
    pub fn new(horizon: usize) -> MpcProblem {
        MpcProblem {
            state: BodyState { orientation: Vector3::zeros(), position: Vector3::zeros(), angular_velocity: Vector3::zeros(), linear_velocity: Vector3::zeros() },
            reference: vec![[0.0; STATE_DIM]; horizon],
            feet: vec![[Vector3::zeros(); 4]; horizon],
            contacts: vec![[false; 4]; horizon],
            normals: [Vector3::z(); 4],
            mass: 0.0,
            inertia: Matrix3::identity(),
            mu: 0.0,
            f_min: 0.0,
            f_max: 0.0,
            weights: MpcWeights::default(),
            gravity: 0.0,
        }
    }

    /// The horizon the buffers hold.
    pub fn horizon(&self) -> usize {
        self.reference.len()
    }

    /// Copies `input` in; allocates nothing while its horizon is this problem's (a longer or shorter
    /// one resizes the buffers).
    pub fn copy_from(&mut self, input: &MpcInput<'_>) {
        fn fill<T: Copy>(to: &mut Vec<T>, from: &[T]) {
            if to.len() == from.len() {
                to.copy_from_slice(from);
            } else {
                to.clear();
                to.extend_from_slice(from);
            }
        }
        self.state = input.state;
        fill(&mut self.reference, input.reference);
        fill(&mut self.feet, input.feet);
        fill(&mut self.contacts, input.contacts);
        self.normals = input.normals;
        self.mass = input.mass;
        self.inertia = input.inertia;
        self.mu = input.mu;
        self.f_min = input.f_min;
        self.f_max = input.f_max;
        self.weights = input.weights;
        self.gravity = input.gravity;
    }

    /// The problem as an input to [`ConvexMpc::solve`](crate::ConvexMpc::solve).
    pub fn input(&self) -> MpcInput<'_> {
        MpcInput {
            state: self.state,
            reference: &self.reference,
            feet: &self.feet,
            contacts: &self.contacts,
            normals: self.normals,
            mass: self.mass,
            inertia: self.inertia,
            mu: self.mu,
            f_min: self.f_min,
            f_max: self.f_max,
            weights: self.weights,
            gravity: self.gravity,
        }
    }
}
