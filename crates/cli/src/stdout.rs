//! Text for standard output. `println!` panics when stdout is a pipe whose reader has gone
//! (`quadgait map … | head`); these end the process quietly instead, with the status a shell gives a
//! command killed by SIGPIPE (141), as `cat` and `ls` do. Results files are written before anything
//! is printed, so nothing is lost.

use std::io::{ErrorKind, Write};

/// The exit status of a process that wrote to a closed pipe (128 + SIGPIPE).
pub const BROKEN_PIPE_STATUS: i32 = 141;

/// Writes `args` (and a newline if `newline`) to stdout; a closed pipe ends the process with status
/// [`BROKEN_PIPE_STATUS`], another write error with status 1 and a message on stderr.
pub fn write(args: std::fmt::Arguments<'_>, newline: bool) {
    let mut out = std::io::stdout().lock();
    let written = out.write_fmt(args).and_then(|()| if newline { out.write_all(b"\n") } else { Ok(()) }).and_then(|()| out.flush());
    match written {
        Ok(()) => {}
        Err(e) if e.kind() == ErrorKind::BrokenPipe => std::process::exit(BROKEN_PIPE_STATUS),
        Err(e) => {
            eprintln!("error: writing to standard output: {e}");
            std::process::exit(1);
        }
    }
}

/// `print!` to stdout, ending quietly on a closed pipe ([`write`]).
macro_rules! out {
    ($($arg:tt)*) => { $crate::stdout::write(format_args!($($arg)*), false) };
}

/// `println!` to stdout, ending quietly on a closed pipe ([`write`]).
macro_rules! outln {
    () => { $crate::stdout::write(format_args!(""), true) };
    ($($arg:tt)*) => { $crate::stdout::write(format_args!($($arg)*), true) };
}
