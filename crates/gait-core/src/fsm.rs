//! The gait state machine of SPEC §4 (the paper's Fig. 3 and its table of transition orders).

use core::fmt;

use crate::gait::GaitId;

/// A single switching action a_ij between two gaits joined by an edge of the gait graph.
///
/// The edges are walk–trot, trot–bound, trot–trot-run and bound–run, in both directions; run ↔ trot-run
/// directly is not an edge.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Action {
    from: GaitId,
    to: GaitId,
}

impl Action {
    /// The eight directed actions.
    pub const ALL: [Action; 8] = [
        Action { from: GaitId::Walk, to: GaitId::Trot },
        Action { from: GaitId::Trot, to: GaitId::Walk },
        Action { from: GaitId::Trot, to: GaitId::Bound },
        Action { from: GaitId::Bound, to: GaitId::Trot },
        Action { from: GaitId::Trot, to: GaitId::TrotRun },
        Action { from: GaitId::TrotRun, to: GaitId::Trot },
        Action { from: GaitId::Bound, to: GaitId::Run },
        Action { from: GaitId::Run, to: GaitId::Bound },
    ];

    /// The action from `from` to `to`, if the two gaits are joined by an edge.
    pub const fn new(from: GaitId, to: GaitId) -> Option<Action> {
        if Action::is_edge(from, to) { Some(Action { from, to }) } else { None }
    }

    /// True if a single action switches `from` into `to`.
    pub const fn is_edge(from: GaitId, to: GaitId) -> bool {
        use GaitId::*;
        matches!(
            (from, to),
            (Walk, Trot) | (Trot, Walk) | (Trot, Bound) | (Bound, Trot) | (Trot, TrotRun) | (TrotRun, Trot) | (Bound, Run) | (Run, Bound)
        )
    }

    /// The gait the action starts from.
    pub const fn from(self) -> GaitId {
        self.from
    }

    /// The gait the action ends in.
    pub const fn to(self) -> GaitId {
        self.to
    }
}

impl fmt::Display for Action {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}→{}", self.from, self.to)
    }
}

/// The sequence of at most three actions that switches one gait into another (SPEC §4 table).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ActionPlan {
    actions: [Option<Action>; 3],
}

impl ActionPlan {
    /// The SPEC §4 action sequence for event E_`to` in state `from`; empty when `from == to` (a_ii: stay).
    pub const fn between(from: GaitId, to: GaitId) -> ActionPlan {
        use GaitId::*;
        // Written out as the table is written in SPEC §4, row by row.
        let path: &[GaitId] = match (from, to) {
            (Walk, Walk) => &[],
            (Walk, Trot) => &[Trot],
            (Walk, Bound) => &[Trot, Bound],
            (Walk, Run) => &[Trot, Bound, Run],
            (Walk, TrotRun) => &[Trot, TrotRun],
            (Trot, Walk) => &[Walk],
            (Trot, Trot) => &[],
            (Trot, Bound) => &[Bound],
            (Trot, Run) => &[Bound, Run],
            (Trot, TrotRun) => &[TrotRun],
            (Bound, Walk) => &[Trot, Walk],
            (Bound, Trot) => &[Trot],
            (Bound, Bound) => &[],
            (Bound, Run) => &[Run],
            (Bound, TrotRun) => &[Trot, TrotRun],
            (Run, Walk) => &[Bound, Trot, Walk],
            (Run, Trot) => &[Bound, Trot],
            (Run, Bound) => &[Bound],
            (Run, Run) => &[],
            (Run, TrotRun) => &[Bound, Trot, TrotRun],
            (TrotRun, Walk) => &[Trot, Walk],
            (TrotRun, Trot) => &[Trot],
            (TrotRun, Bound) => &[Trot, Bound],
            (TrotRun, Run) => &[Trot, Bound, Run],
            (TrotRun, TrotRun) => &[],
        };
        let mut actions = [None; 3];
        let mut at = from;
        let mut i = 0;
        while i < path.len() {
            actions[i] = Some(Action { from: at, to: path[i] });
            at = path[i];
            i += 1;
        }
        ActionPlan { actions }
    }

    /// Number of actions (0..=3).
    pub fn len(&self) -> usize {
        self.actions.iter().filter(|a| a.is_some()).count()
    }

    /// True for the empty plan (the requested gait is the current one).
    pub fn is_empty(&self) -> bool {
        self.actions[0].is_none()
    }

    /// The first action, if any.
    pub fn first(&self) -> Option<Action> {
        self.actions[0]
    }

    /// The actions in order.
    pub fn iter(&self) -> impl Iterator<Item = Action> + '_ {
        self.actions.iter().flatten().copied()
    }
}

/// The gait finite state machine: a state (the last gait reached), the action in progress, and the
/// requested gait.
///
/// An action in progress always completes; an event that arrives during an action re-plans from the
/// state that action ends in. Pure and allocation-free; usable without a simulator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GaitFsm {
    state: GaitId,
    active: Option<Action>,
    target: GaitId,
}

impl GaitFsm {
    /// An idle FSM in `gait`.
    pub const fn new(gait: GaitId) -> GaitFsm {
        GaitFsm { state: gait, active: None, target: gait }
    }

    /// The last gait reached (the state an action in progress started from).
    pub const fn state(&self) -> GaitId {
        self.state
    }

    /// The action in progress, if any.
    pub const fn active(&self) -> Option<Action> {
        self.active
    }

    /// The gait requested by the latest event.
    pub const fn target(&self) -> GaitId {
        self.target
    }

    /// The gait the FSM will be in once the action in progress completes.
    pub fn settling_state(&self) -> GaitId {
        self.active.map_or(self.state, Action::to)
    }

    /// The actions still to be carried out after the one in progress, planned from where it ends.
    pub fn remaining_plan(&self) -> ActionPlan {
        ActionPlan::between(self.settling_state(), self.target)
    }

    /// Event E_`target`: request a gait. If no action is in progress, the first action of the plan
    /// starts now and is returned; otherwise the action in progress goes on and `None` is returned.
    pub fn request(&mut self, target: GaitId) -> Option<Action> {
        self.target = target;
        if self.active.is_none() {
            self.active = ActionPlan::between(self.state, target).first();
            self.active
        } else {
            None
        }
    }

    /// Marks the action in progress as completed, entering its end state, and starts the next action
    /// of the plan toward the target (returned). Does nothing when no action is in progress.
    pub fn complete(&mut self) -> Option<Action> {
        let done = self.active.take()?;
        self.state = done.to();
        self.active = ActionPlan::between(self.state, self.target).first();
        self.active
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plans_only_use_edges_and_arrive() {
        for from in GaitId::ALL {
            for to in GaitId::ALL {
                let plan = ActionPlan::between(from, to);
                let mut at = from;
                for a in plan.iter() {
                    assert_eq!(a.from(), at);
                    assert!(Action::is_edge(a.from(), a.to()));
                    at = a.to();
                }
                assert_eq!(at, to);
                assert!(plan.len() <= 3);
            }
        }
    }

    #[test]
    fn an_event_during_an_action_replans_from_its_end() {
        let mut fsm = GaitFsm::new(GaitId::Trot);
        assert_eq!(fsm.request(GaitId::Bound), Action::new(GaitId::Trot, GaitId::Bound));
        // While trot→bound runs, ask for walk: the action completes, then bound→trot→walk.
        assert_eq!(fsm.request(GaitId::Walk), None);
        assert_eq!(fsm.active(), Action::new(GaitId::Trot, GaitId::Bound));
        assert_eq!(fsm.complete(), Action::new(GaitId::Bound, GaitId::Trot));
        assert_eq!(fsm.state(), GaitId::Bound);
        assert_eq!(fsm.complete(), Action::new(GaitId::Trot, GaitId::Walk));
        assert_eq!(fsm.complete(), None);
        assert_eq!(fsm.state(), GaitId::Walk);
    }
}
