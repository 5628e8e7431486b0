//! How messages reach the robot and come back: a receiver and a sender per direction, so that DDS
//! (the `dds` module) and an in-process link for tests ([`local_link`]) are interchangeable. Transports
//! run on their own threads, never in the real-time loop: they may allocate and block.

use std::sync::mpsc;
use std::time::Duration;

use crate::msg::{LowCmd, LowState};

/// A transport failed.
#[derive(Debug, thiserror::Error)]
pub enum TransportError {
    /// The DDS layer refused.
    #[error("DDS: {0}")]
    Dds(String),
    /// The network interface cannot be used.
    #[error("network interface '{name}': {reason}")]
    Interface {
        /// The interface's name.
        name: String,
        /// Why.
        reason: String,
    },
    /// The side behind the link failed (e.g. the simulator diverged).
    #[error("{0}")]
    Endpoint(String),
    /// The other end is gone.
    #[error("the other end of the link closed")]
    Closed,
}

/// Receives messages of type `M`.
pub trait Receiver<M>: Send {
    /// The next message, waiting at most `timeout`; `Ok(None)` if none came.
    fn recv(&mut self, timeout: Duration) -> Result<Option<M>, TransportError>;
}

/// Sends messages of type `M`.
pub trait Sender<M>: Send {
    /// Sends `message` (best effort: a message lost on the way is not an error).
    fn send(&mut self, message: &M) -> Result<(), TransportError>;
}

/// One side of a link: what it receives and what it sends.
pub struct Link<In, Out> {
    /// The incoming direction.
    pub receiver: Box<dyn Receiver<In>>,
    /// The outgoing direction.
    pub sender: Box<dyn Sender<Out>>,
}

/// The robot's side: LowState in, LowCmd out.
pub type RobotLink = Link<LowState, LowCmd>;
/// The simulator's (or robot firmware's) side: LowCmd in, LowState out.
pub type ServerLink = Link<LowCmd, LowState>;

struct ChannelReceiver<M>(mpsc::Receiver<M>);
struct ChannelSender<M>(mpsc::Sender<M>);

impl<M: Send> Receiver<M> for ChannelReceiver<M> {
    fn recv(&mut self, timeout: Duration) -> Result<Option<M>, TransportError> {
        match self.0.recv_timeout(timeout) {
            Ok(m) => Ok(Some(m)),
            Err(mpsc::RecvTimeoutError::Timeout) => Ok(None),
            Err(mpsc::RecvTimeoutError::Disconnected) => Err(TransportError::Closed),
        }
    }
}

impl<M: Send + Clone> Sender<M> for ChannelSender<M> {
    fn send(&mut self, message: &M) -> Result<(), TransportError> {
        self.0.send(message.clone()).map_err(|_| TransportError::Closed)
    }
}

/// An in-process link without a network: the robot's side and the server's side.
pub fn local_link() -> (RobotLink, ServerLink) {
    let (state_tx, state_rx) = mpsc::channel();
    let (cmd_tx, cmd_rx) = mpsc::channel();
    let robot = Link { receiver: Box::new(ChannelReceiver(state_rx)) as Box<dyn Receiver<LowState>>, sender: Box::new(ChannelSender(cmd_tx)) as Box<dyn Sender<LowCmd>> };
    let server = Link { receiver: Box::new(ChannelReceiver(cmd_rx)) as Box<dyn Receiver<LowCmd>>, sender: Box::new(ChannelSender(state_tx)) as Box<dyn Sender<LowState>> };
    (robot, server)
}
