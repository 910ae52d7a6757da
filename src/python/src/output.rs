//! The solver's log written to Python's `sys.stdout`, line by line, so that it appears in
//! Jupyter and is captured by pytest and `contextlib.redirect_stdout` like any Python output.
//! The writer attaches to the interpreter only to hand over a complete line.

use pyo3::prelude::*;
use std::io::Write;

/// A [`Write`] into `sys.stdout`.
#[derive(Default)]
pub struct PythonStdout {
    pending: Vec<u8>,
}

impl PythonStdout {
    /// A writer with nothing pending.
    pub fn new() -> Self {
        Self::default()
    }

    fn emit(&mut self, upto: usize) {
        let text = String::from_utf8_lossy(&self.pending[..upto]).into_owned();
        self.pending.drain(..upto);
        Python::attach(|py| {
            if let Ok(stdout) = py.import("sys").and_then(|s| s.getattr("stdout")) {
                // A stdout that cannot be written to (closed, None) loses the log, not the solve.
                if !stdout.is_none() {
                    let _ = stdout.call_method1("write", (text,));
                }
            }
        });
    }
}

impl Write for PythonStdout {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.pending.extend_from_slice(buf);
        if let Some(last) = self.pending.iter().rposition(|&b| b == b'\n') {
            self.emit(last + 1);
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if !self.pending.is_empty() {
            self.emit(self.pending.len());
        }
        Ok(())
    }
}

impl Drop for PythonStdout {
    fn drop(&mut self) {
        let _ = self.flush();
    }
}
