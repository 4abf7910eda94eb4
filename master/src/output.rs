//! Result files: the CSV of recorded variables (`time` plus one `instance.variable` column each)
//! and the per-macro-step coupling log. Both are flushed after every macro step, so a run that
//! stops leaves everything recorded so far readable.

use crate::error::MasterError;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

/// An appending text file that tracks its length (for checkpoints).
pub struct OutFile {
    path: PathBuf,
    writer: BufWriter<File>,
    len: u64,
}

impl OutFile {
    /// Creates (truncating) a file.
    pub fn create(path: &Path) -> Result<OutFile, MasterError> {
        let file = File::create(path).map_err(|e| MasterError::io(path, e))?;
        Ok(OutFile {
            path: path.to_path_buf(),
            writer: BufWriter::new(file),
            len: 0,
        })
    }

    /// Opens an existing file, cut to `len` bytes, for appending (resume).
    pub fn reopen(path: &Path, len: u64) -> Result<OutFile, MasterError> {
        let mut file = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| MasterError::io(path, e))?;
        file.set_len(len).map_err(|e| MasterError::io(path, e))?;
        file.seek(std::io::SeekFrom::End(0))
            .map_err(|e| MasterError::io(path, e))?;
        Ok(OutFile {
            path: path.to_path_buf(),
            writer: BufWriter::new(file),
            len,
        })
    }

    /// Appends a line.
    pub fn line(&mut self, text: &str) -> Result<(), MasterError> {
        self.writer
            .write_all(text.as_bytes())
            .and_then(|_| self.writer.write_all(b"\n"))
            .map_err(|e| MasterError::io(&self.path, e))?;
        self.len += text.len() as u64 + 1;
        Ok(())
    }

    /// Flushes to the file.
    pub fn flush(&mut self) -> Result<(), MasterError> {
        self.writer
            .flush()
            .map_err(|e| MasterError::io(&self.path, e))
    }

    /// Bytes written.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether nothing was written.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Formats a real for CSV so that it parses back to the same bits.
pub fn real(x: f64) -> String {
    format!("{x:e}")
}

/// Reads a CSV written by the master: headers and rows (empty cells are NaN).
pub fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), MasterError> {
    let text = std::fs::read_to_string(path).map_err(|e| MasterError::io(path, e))?;
    let mut lines = text.lines();
    let headers: Vec<String> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::to_owned)
        .collect();
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let row = line
            .split(',')
            .map(|c| {
                if c.is_empty() {
                    Ok(f64::NAN)
                } else {
                    c.parse::<f64>()
                }
            })
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| MasterError::io(path, format!("line {}: {e}", i + 2)))?;
        rows.push(row);
    }
    Ok((headers, rows))
}
