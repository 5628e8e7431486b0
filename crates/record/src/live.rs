//! The live view: a Foxglove WebSocket server on 127.0.0.1, and pacing the simulation to wall time.

use std::sync::Arc;
use std::time::{Duration, Instant};

use foxglove::{Context, WebSocketServer, WebSocketServerHandle};

use super::RecordError;

/// A Foxglove WebSocket server for a context; it stops when dropped (or by [`LiveServer::stop`]).
pub struct LiveServer {
    handle: Option<WebSocketServerHandle>,
    port: u16,
}

impl LiveServer {
    /// Serves `ctx`'s channels on ws://127.0.0.1:`port` (0: any free port).
    pub fn start(ctx: &Arc<Context>, port: u16) -> Result<LiveServer, RecordError> {
        let handle = WebSocketServer::new()
            .name("quadgait")
            .bind("127.0.0.1", port)
            .context(ctx)
            .start_blocking()
            .map_err(|e| RecordError::Live(format!("cannot serve on 127.0.0.1:{port}: {e}")))?;
        let port = handle.port();
        Ok(LiveServer { handle: Some(handle), port })
    }

    /// The port served.
    pub fn port(&self) -> u16 {
        self.port
    }

    /// Stops the server.
    pub fn stop(mut self) {
        if let Some(h) = self.handle.take() {
            let _ = h.stop();
        }
    }
}

impl Drop for LiveServer {
    fn drop(&mut self) {
        if let Some(h) = self.handle.take() {
            let _ = h.stop();
        }
    }
}

/// Keeps simulated time at `time_scale` × wall time by sleeping.
pub struct Pacer {
    start: Instant,
    time_scale: f64,
}

impl Pacer {
    /// A pacer at `time_scale` simulated seconds per wall second (1 = real time).
    pub fn new(time_scale: f64) -> Pacer {
        Pacer { start: Instant::now(), time_scale }
    }

    /// Sleeps until the wall clock has caught up with simulated time `t`.
    pub fn wait(&self, t: f64) {
        let due = Duration::from_secs_f64(t / self.time_scale);
        let now = self.start.elapsed();
        if due > now + Duration::from_millis(2) {
            std::thread::sleep(due - now);
        }
    }
}
