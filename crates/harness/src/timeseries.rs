//! A trial's time series in memory, column by column (for the Python package's numpy arrays and for
//! analysis code): sampled every k-th control tick and always on the last one.

use quadgait_model::{Ground, JOINT_COUNT, LEG_COUNT};
use serde::Serialize;

use crate::trial::{forward_speed, TrialRun};

/// The columns of a trial's time series; row i of every column is sample i.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TrialTimeseries {
    /// Simulated time (s).
    pub time: Vec<f64>,
    /// Base origin in the world (m).
    pub base_position: Vec<[f64; 3]>,
    /// Base orientation (x, y, z, w).
    pub base_orientation: Vec<[f64; 4]>,
    /// Base linear velocity, world frame (m/s).
    pub base_linear_velocity: Vec<[f64; 3]>,
    /// Base angular velocity, world frame (rad/s).
    pub base_angular_velocity: Vec<[f64; 3]>,
    /// Roll, pitch (positive nose down), yaw (rad).
    pub rpy: Vec<[f64; 3]>,
    /// Forward speed along the ground (m/s).
    pub forward_speed: Vec<f64>,
    /// Joint angles, canonical order (rad).
    pub q: Vec<[f64; JOINT_COUNT]>,
    /// Joint velocities (rad/s).
    pub qd: Vec<[f64; JOINT_COUNT]>,
    /// Joint torques applied (N·m).
    pub tau: Vec<[f64; JOINT_COUNT]>,
    /// Foot height above the ground (m), FR FL RR RL.
    pub foot_height: Vec<[f64; LEG_COUNT]>,
    /// Foot touching the ground (measured).
    pub contact: Vec<[bool; LEG_COUNT]>,
    /// Foot scheduled in stance.
    pub scheduled_stance: Vec<[bool; LEG_COUNT]>,
    /// Normal contact force on each foot (N).
    pub foot_force: Vec<[f64; LEG_COUNT]>,
    /// The scheduler's gait (index into `GaitId::ALL`: walk, trot, bound, run, trot-run).
    pub gait_id: Vec<u8>,
    /// True while a transition is in progress.
    pub transition: Vec<bool>,
    /// Instantaneous STB.
    pub stb: Vec<f64>,
}

/// Collects a [`TrialTimeseries`] from a run's ticks.
#[derive(Clone, Debug)]
pub struct TimeseriesCollector {
    every: u64,
    ticks: u64,
    series: TrialTimeseries,
}

impl TimeseriesCollector {
    /// Samples every `every`-th tick (1: every control tick) and the last one.
    pub fn new(every: u64) -> TimeseriesCollector {
        TimeseriesCollector { every: every.max(1), ticks: 0, series: TrialTimeseries::default() }
    }

    /// Offers one tick (see [`quadgait_harness::TrialRun::run_observed`]).
    pub fn tick(&mut self, run: &TrialRun, last: bool) {
        self.ticks += 1;
        if !(self.ticks - 1).is_multiple_of(self.every) && !last {
            return;
        }
        let s = run.sim().state();
        let ts = &mut self.series;
        let q = s.base_orientation;
        let (roll, pitch, yaw) = s.roll_pitch_yaw();
        ts.time.push(s.time);
        ts.base_position.push(s.base_position.into());
        ts.base_orientation.push([q.i, q.j, q.k, q.w]);
        ts.base_linear_velocity.push(s.base_linear_velocity.into());
        ts.base_angular_velocity.push(s.base_angular_velocity.into());
        ts.rpy.push([roll, pitch, yaw]);
        ts.forward_speed.push(forward_speed(run.sim()));
        ts.q.push(s.q);
        ts.qd.push(s.qd);
        ts.tau.push(*run.sim().applied_torques());
        let tel = run.controller().telemetry();
        let model = run.sim().model();
        let terrain = run.sim().terrain();
        let feet = run.sim().foot_positions();
        ts.foot_height.push(std::array::from_fn(|l| terrain.foot_clearance(&feet[l], model.legs[l].foot_radius)));
        let contacts = run.sim().foot_contacts();
        ts.contact.push(contacts.map(|c| c.in_contact));
        ts.foot_force.push(contacts.map(|c| c.normal_force));
        ts.scheduled_stance.push(tel.contacts.map(|c| c.is_stance()));
        let scheduler = run.controller().scheduler();
        ts.gait_id.push(scheduler.gait().index() as u8);
        ts.transition.push(scheduler.action().is_some());
        ts.stb.push(run.stability());
    }

    /// The series collected.
    pub fn finish(self) -> TrialTimeseries {
        self.series
    }
}
