//! The local command socket: JSON lines over TCP on 127.0.0.1 only. Each line is a
//! [`CommandMessage`]; each gets one line back, `{"ok": true}` or `{"ok": false, "error": "…"}`
//! (a command out of range is refused here, with the field and the range, and never reaches the loop).

use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use quadgait_runtime::{CommandLimits, CommandMessage};

/// Binds `addr`, which must be a loopback address.
pub fn bind(addr: SocketAddr) -> Result<TcpListener, String> {
    if !addr.ip().is_loopback() {
        return Err(format!("--listen {addr}: the command socket listens on 127.0.0.1 only"));
    }
    let listener = TcpListener::bind(addr).map_err(|e| format!("--listen {addr}: {e}"))?;
    listener.set_nonblocking(true).map_err(|e| format!("--listen {addr}: {e}"))?;
    Ok(listener)
}

/// The reply to one line, and the message to hand on if it is valid.
pub fn answer(line: &str, limits: &CommandLimits) -> (String, Option<CommandMessage>) {
    let refuse = |e: String| (serde_json::json!({"ok": false, "error": e}).to_string(), None);
    match serde_json::from_str::<CommandMessage>(line) {
        Err(e) => refuse(format!("not a command: {e}")),
        Ok(m) => match limits.check(&m.drive()) {
            Err(e) => refuse(e.to_string()),
            Ok(()) => (serde_json::json!({"ok": true}).to_string(), Some(m)),
        },
    }
}

fn serve_connection(stream: TcpStream, limits: &CommandLimits, out: &mut rtrb::Producer<CommandMessage>, stop: &AtomicBool) {
    let _ = stream.set_read_timeout(Some(Duration::from_millis(100)));
    let mut writer = match stream.try_clone() {
        Ok(w) => w,
        Err(_) => return,
    };
    let mut reader = BufReader::new(stream);
    let mut line = String::new();
    while !stop.load(Ordering::Relaxed) {
        match reader.read_line(&mut line) {
            Ok(0) => return,
            Ok(_) => {
                if !line.trim().is_empty() {
                    let (reply, message) = answer(line.trim(), limits);
                    let reply = match message.map(|m| out.push(m)) {
                        Some(Err(_)) => serde_json::json!({"ok": false, "error": "the loop's command queue is full"}).to_string(),
                        _ => reply,
                    };
                    if writeln!(writer, "{reply}").is_err() {
                        return;
                    }
                }
                line.clear();
            }
            Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {}
            Err(_) => return,
        }
    }
}

/// Serves connections one at a time until `stop`.
pub fn serve(listener: TcpListener, limits: CommandLimits, out: &mut rtrb::Producer<CommandMessage>, stop: &AtomicBool) {
    while !stop.load(Ordering::Relaxed) {
        match listener.accept() {
            Ok((stream, _)) => {
                let _ = stream.set_nonblocking(false);
                serve_connection(stream, &limits, out, stop);
            }
            Err(_) => std::thread::sleep(Duration::from_millis(20)),
        }
    }
}

/// Sends `message` to the daemon at `addr` and returns its reply line (`quadgait drive`).
pub fn send(addr: SocketAddr, message: &CommandMessage) -> Result<String, String> {
    if !addr.ip().is_loopback() {
        return Err(format!("{addr}: the daemon's command socket is on 127.0.0.1 only"));
    }
    // A daemon that is starting may not listen yet: try for a few seconds.
    let deadline = std::time::Instant::now() + Duration::from_secs(5);
    let mut stream = loop {
        match TcpStream::connect_timeout(&addr, Duration::from_secs(2)) {
            Ok(s) => break s,
            Err(e) if std::time::Instant::now() < deadline && e.kind() == std::io::ErrorKind::ConnectionRefused => std::thread::sleep(Duration::from_millis(100)),
            Err(e) => return Err(format!("{addr}: {e} (is `quadgait daemon --listen {addr}` running?)")),
        }
    };
    stream.set_read_timeout(Some(Duration::from_secs(2))).map_err(|e| e.to_string())?;
    let line = serde_json::to_string(message).map_err(|e| e.to_string())?;
    writeln!(stream, "{line}").map_err(|e| format!("{addr}: {e}"))?;
    let mut reply = String::new();
    BufReader::new(stream).read_line(&mut reply).map_err(|e| format!("{addr}: no reply: {e}"))?;
    Ok(reply.trim().to_string())
}
