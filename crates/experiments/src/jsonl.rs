//! Append-only JSON Lines files: a header line that says what the file is, then one record per line,
//! each appended and flushed the moment it exists. A kill loses at most a last line cut short, which
//! the reader ignores; damage anywhere else is an error naming the line.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::Serialize;

/// A JSON Lines file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum JsonlError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not what it should be (another program's, another format or version, empty).
    #[error("{path}: not a {kind} ({reason})")]
    Foreign {
        /// The file.
        path: String,
        /// What it should have been, e.g. "quadgait sweep results file".
        kind: &'static str,
        /// Why.
        reason: String,
    },
    /// A line in the middle of the file is damaged.
    #[error("{path}: line {line} is corrupted ({reason})")]
    Corrupted {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// Why.
        reason: String,
    },
}

/// What a JSON Lines file holds.
#[derive(Clone, Debug)]
pub struct JsonlFile<H, R> {
    /// The header.
    pub header: H,
    /// The records, in file order.
    pub records: Vec<R>,
    /// Bytes of complete lines: a last line cut short (an interrupted write) lies beyond this.
    pub valid_len: u64,
}

/// Reads a file of `kind`. `check` accepts or refuses the header (format, version) with a reason.
pub fn read_jsonl<H: DeserializeOwned, R: DeserializeOwned>(
    path: &Path,
    kind: &'static str,
    check: impl Fn(&H) -> Result<(), String>,
) -> Result<JsonlFile<H, R>, JsonlError> {
    let name = path.display().to_string();
    let io = |source| JsonlError::Io { path: name.clone(), source };
    let mut reader = BufReader::new(File::open(path).map_err(io)?);
    let foreign = |reason: String| JsonlError::Foreign { path: name.clone(), kind, reason };
    let mut header: Option<H> = None;
    let mut records = Vec::new();
    let mut valid_len = 0u64;
    let mut line = Vec::new();
    let mut number = 0;
    loop {
        line.clear();
        let n = reader.read_until(b'\n', &mut line).map_err(io)?;
        if n == 0 {
            break;
        }
        number += 1;
        if line.last() != Some(&b'\n') {
            break; // an interrupted last write
        }
        let text = std::str::from_utf8(&line).map_err(|e| match header {
            None => foreign(format!("first line: {e}")),
            Some(_) => JsonlError::Corrupted { path: name.clone(), line: number, reason: e.to_string() },
        })?;
        let text = text.trim_end();
        match &header {
            None => {
                let h: H = serde_json::from_str(text).map_err(|e| foreign(format!("first line: {e}")))?;
                check(&h).map_err(foreign)?;
                header = Some(h);
            }
            Some(_) => {
                let record: R = serde_json::from_str(text).map_err(|e| JsonlError::Corrupted { path: name.clone(), line: number, reason: e.to_string() })?;
                records.push(record);
            }
        }
        valid_len += n as u64;
    }
    let header = header.ok_or_else(|| foreign("the file is empty".into()))?;
    Ok(JsonlFile { header, records, valid_len })
}

/// Appends records to a JSON Lines file.
pub struct JsonlWriter {
    file: File,
    path: PathBuf,
}

impl JsonlWriter {
    /// Creates a new file with `header`; refuses to overwrite one.
    pub fn create<H: Serialize>(path: &Path, header: &H) -> Result<JsonlWriter, JsonlError> {
        let file = OpenOptions::new().write(true).create_new(true).open(path).map_err(|source| JsonlError::Io { path: path.display().to_string(), source })?;
        let mut writer = JsonlWriter { file, path: path.to_path_buf() };
        writer.append(header)?;
        Ok(writer)
    }

    /// Opens an existing file for appending after its last complete line (`valid_len` from [`read_jsonl`]).
    pub fn append_to(path: &Path, valid_len: u64) -> Result<JsonlWriter, JsonlError> {
        let io = |source| JsonlError::Io { path: path.display().to_string(), source };
        let file = OpenOptions::new().write(true).open(path).map_err(io)?;
        file.set_len(valid_len).map_err(io)?;
        drop(file);
        let file = OpenOptions::new().append(true).open(path).map_err(io)?;
        Ok(JsonlWriter { file, path: path.to_path_buf() })
    }

    /// Appends one record as a single write, then flushes it to the OS.
    pub fn append<R: Serialize>(&mut self, record: &R) -> Result<(), JsonlError> {
        let mut text = serde_json::to_string(record).expect("records serialise");
        text.push('\n');
        let io = |source| JsonlError::Io { path: self.path.display().to_string(), source };
        self.file.write_all(text.as_bytes()).map_err(io)?;
        self.file.flush().map_err(io)
    }
}
