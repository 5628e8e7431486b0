//! The messages over DDS with RustDDS: the robot's side reads `rt/lowstate` best effort and writes
//! `rt/lowcmd` reliably, as Unitree's SDK does; a server's side the other way round.
//!
//! Why RustDDS: it is pure Rust (no C library to build or ship, nothing to install on the robot's
//! computer), it interoperates with the Cyclone DDS that Unitree's SDK and unitree_mujoco use (checked
//! here: `../shared/third_party/README.md`, and this crate's tests against the Python SDK), and it is
//! maintained. Its threads and allocations stay on the transport's side of the lock-free hand-off.
//!
//! DDS discovers peers by multicast on the chosen interface: run it on a robot's own network, or in a
//! private network namespace for tests (`unshare -n`, see the crate's tests), never on a shared LAN.

use std::net::{IpAddr, Ipv4Addr};
use std::time::Duration;

use rustdds::mio1::{Events, Interest, Poll, Token};
use rustdds::no_key::{DataReader, DataWriter};
use rustdds::policy::{History, Reliability};
use rustdds::{CDRDeserializerAdapter, CDRSerializerAdapter, DomainParticipant, DomainParticipantBuilder, QosPolicies, QosPolicyBuilder, TopicKind};
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::msg::{LowCmd, LowState, LOW_CMD_TOPIC, LOW_CMD_TYPE, LOW_STATE_TOPIC, LOW_STATE_TYPE};
use crate::transport::{Link, Receiver, RobotLink, Sender, ServerLink, TransportError};

fn dds<E: std::fmt::Debug>(what: &'static str) -> impl Fn(E) -> TransportError {
    move |e| TransportError::Dds(format!("{what}: {e:?}"))
}

/// The IPv4 address of the interface `name` (e.g. `lo`, `eth0`).
pub fn interface_address(name: &str) -> Result<IpAddr, TransportError> {
    let bad = |reason: String| TransportError::Interface { name: name.to_string(), reason };
    let mut found = None;
    // SAFETY: getifaddrs fills a list that we walk read-only and free once.
    unsafe {
        let mut list: *mut libc::ifaddrs = std::ptr::null_mut();
        if libc::getifaddrs(&mut list) != 0 {
            return Err(bad(format!("getifaddrs failed: {}", std::io::Error::last_os_error())));
        }
        let mut at = list;
        while !at.is_null() {
            let ifa = &*at;
            if !ifa.ifa_addr.is_null() && i32::from((*ifa.ifa_addr).sa_family) == libc::AF_INET {
                let n = std::ffi::CStr::from_ptr(ifa.ifa_name).to_string_lossy();
                if n == name {
                    let sin = &*(ifa.ifa_addr as *const libc::sockaddr_in);
                    found = Some(IpAddr::V4(Ipv4Addr::from(u32::from_be(sin.sin_addr.s_addr))));
                }
            }
            at = ifa.ifa_next;
        }
        libc::freeifaddrs(list);
    }
    found.ok_or_else(|| bad("has no IPv4 address (see `ip addr`)".into()))
}

/// A DDS participant on one domain and interface.
pub struct DdsNetwork {
    participant: DomainParticipant,
    best_effort: QosPolicies,
    reliable: QosPolicies,
}

impl DdsNetwork {
    /// Joins `domain` (the simulator's 1, a robot's 0) on the interface `interface` only.
    pub fn join(domain: u16, interface: &str) -> Result<DdsNetwork, TransportError> {
        let address = interface_address(interface)?;
        let participant = DomainParticipantBuilder::new(domain).with_only_networks([address]).build().map_err(dds("participant"))?;
        let best_effort = QosPolicyBuilder::new().reliability(Reliability::BestEffort).history(History::KeepLast { depth: 1 }).build();
        let reliable = QosPolicyBuilder::new().reliability(Reliability::Reliable { max_blocking_time: rustdds::Duration::ZERO }).history(History::KeepLast { depth: 1 }).build();
        Ok(DdsNetwork { participant, best_effort, reliable })
    }

    fn reader<M: DeserializeOwned + 'static>(&self, topic: &str, type_name: &str, qos: &QosPolicies) -> Result<DdsReceiver<M>, TransportError> {
        let topic = self.participant.create_topic(topic.to_string(), type_name.to_string(), qos, TopicKind::NoKey).map_err(dds("topic"))?;
        let subscriber = self.participant.create_subscriber(qos).map_err(dds("subscriber"))?;
        let mut reader = subscriber.create_datareader_no_key::<M, CDRDeserializerAdapter<M>>(&topic, Some(qos.clone())).map_err(dds("reader"))?;
        let poll = Poll::new().map_err(dds("poll"))?;
        poll.registry().register(&mut reader, Token(0), Interest::READABLE).map_err(dds("register"))?;
        Ok(DdsReceiver { reader, poll, events: Events::with_capacity(4), _participant: self.participant.clone() })
    }

    fn writer<M: Serialize + 'static>(&self, topic: &str, type_name: &str, qos: &QosPolicies) -> Result<DdsSender<M>, TransportError> {
        let topic = self.participant.create_topic(topic.to_string(), type_name.to_string(), qos, TopicKind::NoKey).map_err(dds("topic"))?;
        let publisher = self.participant.create_publisher(qos).map_err(dds("publisher"))?;
        let writer = publisher.create_datawriter_no_key::<M, CDRSerializerAdapter<M>>(&topic, Some(qos.clone())).map_err(dds("writer"))?;
        Ok(DdsSender { writer, _participant: self.participant.clone() })
    }

    /// The robot's side: LowState in (best effort), LowCmd out (reliable), as Unitree's SDK.
    pub fn robot_link(&self) -> Result<RobotLink, TransportError> {
        Ok(Link { receiver: Box::new(self.reader::<LowState>(LOW_STATE_TOPIC, LOW_STATE_TYPE, &self.best_effort)?), sender: Box::new(self.writer::<LowCmd>(LOW_CMD_TOPIC, LOW_CMD_TYPE, &self.reliable)?) })
    }

    /// A server's side (a simulator): LowCmd in, LowState out.
    pub fn server_link(&self) -> Result<ServerLink, TransportError> {
        Ok(Link { receiver: Box::new(self.reader::<LowCmd>(LOW_CMD_TOPIC, LOW_CMD_TYPE, &self.reliable)?), sender: Box::new(self.writer::<LowState>(LOW_STATE_TOPIC, LOW_STATE_TYPE, &self.best_effort)?) })
    }
}

struct DdsReceiver<M: DeserializeOwned + 'static> {
    reader: DataReader<M, CDRDeserializerAdapter<M>>,
    poll: Poll,
    events: Events,
    _participant: DomainParticipant,
}

struct DdsSender<M: Serialize + 'static> {
    writer: DataWriter<M, CDRSerializerAdapter<M>>,
    _participant: DomainParticipant,
}

impl<M: DeserializeOwned + Send + 'static> Receiver<M> for DdsReceiver<M> {
    fn recv(&mut self, timeout: Duration) -> Result<Option<M>, TransportError> {
        if let Some(sample) = self.reader.take_next_sample().map_err(dds("read"))? {
            return Ok(Some(sample.into_value()));
        }
        match self.poll.poll(&mut self.events, Some(timeout)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(TransportError::Dds(format!("poll: {e}"))),
        }
        Ok(self.reader.take_next_sample().map_err(dds("read"))?.map(|s| s.into_value()))
    }
}

impl<M: Serialize + Clone + Send + 'static> Sender<M> for DdsSender<M> {
    fn send(&mut self, message: &M) -> Result<(), TransportError> {
        self.writer.write(message.clone(), None).map_err(|e| TransportError::Dds(format!("write: {e}")))
    }
}

/// The CDR encapsulation header of a little-endian plain-CDR payload (`CDR_LE`).
const CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// `message` as a serialized DDS payload: the encapsulation header, then little-endian CDR (the bytes
/// Cyclone DDS's `serialize()` gives).
pub fn to_cdr<M: Serialize>(message: &M) -> Result<Vec<u8>, TransportError> {
    let body = rustdds::cdr_encoding::to_vec::<M, byteorder::LittleEndian>(message).map_err(dds("encode"))?;
    let mut out = Vec::with_capacity(4 + body.len());
    out.extend_from_slice(&CDR_LE);
    out.extend_from_slice(&body);
    Ok(out)
}

/// A serialized DDS payload (little-endian CDR with its encapsulation header) decoded.
pub fn from_cdr<M: DeserializeOwned>(bytes: &[u8]) -> Result<M, TransportError> {
    if bytes.len() < 4 || bytes[..2] != CDR_LE[..2] {
        return Err(TransportError::Dds(format!("decode: not a little-endian CDR payload (header {:02x?})", &bytes[..bytes.len().min(4)])));
    }
    rustdds::cdr_encoding::from_bytes::<M, byteorder::LittleEndian>(&bytes[4..]).map(|(m, _)| m).map_err(dds("decode"))
}
