//! Sweep results as JSON lines: which cases a file already holds (for resuming), appending,
//! and merging shards. A line is identified by its case key — leg, cost, r, V, D, N, L_min and
//! transcription, compared bit for bit (serde_json writes floats so that they read back
//! exactly).

use crate::gait::{GaitProblem, Transcription};
use serde_json::Value;
use std::collections::HashSet;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A results file cannot be read, repaired or written.
#[derive(Debug, thiserror::Error)]
pub enum ResultsError {
    /// An I/O error on a file.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        reason: String,
    },
    /// A line is not a sweep result.
    #[error("{path}:{line}: {reason}")]
    BadLine {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// The merge output exists already.
    #[error("{0}: exists already; merge writes a new file (remove it or pick another name)")]
    Exists(PathBuf),
}

fn io_error(path: &Path) -> impl Fn(std::io::Error) -> ResultsError + '_ {
    move |e| ResultsError::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

/// What identifies a case in a results file.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct CaseKey {
    leg: String,
    cost_kind: String,
    transcription: String,
    nodes: u64,
    /// Bits of r, V, D, L_min.
    numbers: [u64; 4],
}

impl CaseKey {
    /// The key of `problem` solved with `transcription`, as its result line will carry it.
    pub fn of(problem: &GaitProblem, transcription: Transcription) -> Self {
        let transcription = serde_json::to_value(transcription)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        Self {
            leg: problem.leg_kind().name().into(),
            cost_kind: problem.biped.cost.name().into(),
            transcription,
            nodes: problem.nodes as u64,
            numbers: [
                problem.biped.leg.ratio(),
                problem.speed,
                problem.step,
                problem.lmin,
            ]
            .map(f64::to_bits),
        }
    }

    /// The key of a result line (`stride solve --json` fields), or what is missing.
    pub fn from_json(v: &Value) -> Result<Self, String> {
        let text = |name: &str| {
            v.get(name)
                .and_then(Value::as_str)
                .map(String::from)
                .ok_or_else(|| format!("field '{name}' is missing or not a string"))
        };
        let number = |name: &str| {
            v.get(name)
                .and_then(Value::as_f64)
                .map(f64::to_bits)
                .ok_or_else(|| format!("field '{name}' is missing or not a number"))
        };
        Ok(Self {
            leg: text("leg")?,
            cost_kind: text("cost_kind")?,
            transcription: text("transcription")?,
            nodes: v
                .get("nodes")
                .and_then(Value::as_u64)
                .ok_or("field 'nodes' is missing or not an integer")?,
            numbers: [
                number("ratio")?,
                number("speed")?,
                number("step")?,
                number("lmin")?,
            ],
        })
    }

    /// A total order for merged files: leg, cost, then r, V, D, N, L_min, transcription.
    fn order(&self, other: &Self) -> std::cmp::Ordering {
        let num = |k: &Self, i: usize| f64::from_bits(k.numbers[i]);
        self.leg
            .cmp(&other.leg)
            .then_with(|| self.cost_kind.cmp(&other.cost_kind))
            .then_with(|| num(self, 0).total_cmp(&num(other, 0)))
            .then_with(|| num(self, 1).total_cmp(&num(other, 1)))
            .then_with(|| num(self, 2).total_cmp(&num(other, 2)))
            .then_with(|| self.nodes.cmp(&other.nodes))
            .then_with(|| num(self, 3).total_cmp(&num(other, 3)))
            .then_with(|| self.transcription.cmp(&other.transcription))
    }
}

/// The result lines of a file with their keys. A last line without its newline is an
/// interrupted write: it is reported in `partial_tail` (its byte offset) rather than as an
/// error.
struct Lines {
    lines: Vec<(CaseKey, String)>,
    partial_tail: Option<u64>,
    /// File length in bytes.
    len: u64,
    /// The last line is complete but has no newline (a file edited by hand).
    missing_newline: bool,
}

fn read_lines(path: &Path) -> Result<Lines, ResultsError> {
    let text = std::fs::read_to_string(path).map_err(io_error(path))?;
    let mut lines = Vec::new();
    let mut offset = 0u64;
    let mut partial_tail = None;
    for (k, line) in text.split_inclusive('\n').enumerate() {
        let complete = line.ends_with('\n');
        let content = line.trim();
        let start = offset;
        offset += line.len() as u64;
        if content.is_empty() {
            continue;
        }
        let parsed = serde_json::from_str::<Value>(content)
            .map_err(|e| e.to_string())
            .and_then(|v| CaseKey::from_json(&v));
        match parsed {
            Ok(key) => lines.push((key, content.to_string())),
            Err(_) if !complete => partial_tail = Some(start),
            Err(reason) => {
                return Err(ResultsError::BadLine {
                    path: path.to_path_buf(),
                    line: k + 1,
                    reason,
                });
            }
        }
    }
    let missing_newline = partial_tail.is_none() && !text.is_empty() && !text.ends_with('\n');
    Ok(Lines {
        lines,
        partial_tail,
        len: text.len() as u64,
        missing_newline,
    })
}

/// The results file a sweep appends to, with the keys it already holds.
pub struct ResultsFile {
    file: std::fs::File,
    path: PathBuf,
    done: HashSet<CaseKey>,
}

impl ResultsFile {
    /// Opens (or creates) `path` for appending. A partial last line left by an interrupted
    /// run is cut off (returned as `Some(bytes)` in the second value, for a warning); any
    /// other line that is not a result is an error and the file is left untouched.
    pub fn open(path: &Path) -> Result<(Self, Option<u64>), ResultsError> {
        let (done, cut, missing_newline) = if path.exists() {
            let lines = read_lines(path)?;
            if let Some(tail) = lines.partial_tail {
                let f = std::fs::OpenOptions::new()
                    .write(true)
                    .open(path)
                    .map_err(io_error(path))?;
                f.set_len(tail).map_err(io_error(path))?;
            }
            let cut = lines.partial_tail.map(|t| lines.len - t);
            let keys = lines.lines.into_iter().map(|(k, _)| k).collect();
            (keys, cut, lines.missing_newline)
        } else {
            (HashSet::new(), None, false)
        };
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(io_error(path))?;
        if missing_newline {
            file.write_all(b"\n").map_err(io_error(path))?;
        }
        let results = Self {
            file,
            path: path.to_path_buf(),
            done,
        };
        Ok((results, cut))
    }

    /// Whether the file holds a result for `key`.
    pub fn contains(&self, key: &CaseKey) -> bool {
        self.done.contains(key)
    }

    /// Appends one result line and flushes it to the file.
    pub fn append(&mut self, key: CaseKey, line: &str) -> Result<(), ResultsError> {
        let mut text = line.to_string();
        text.push('\n');
        self.file
            .write_all(text.as_bytes())
            .and_then(|_| self.file.sync_data())
            .map_err(io_error(&self.path))?;
        self.done.insert(key);
        Ok(())
    }
}

/// What a merge did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MergeSummary {
    /// Distinct cases written.
    pub cases: usize,
    /// Lines dropped because an earlier input had the same case.
    pub duplicates: usize,
}

/// Merges result files into a new file `out`, one line per case (the first input holding a
/// case wins), sorted by case. Any line that is not a result, in any input, is an error
/// naming its file and line; `out` is written to a temporary file and renamed, so a failed
/// merge leaves nothing behind.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<MergeSummary, ResultsError> {
    if out.exists() {
        return Err(ResultsError::Exists(out.to_path_buf()));
    }
    let mut seen = HashSet::new();
    let mut merged = Vec::new();
    let mut duplicates = 0;
    for input in inputs {
        let lines = read_lines(input)?;
        if lines.partial_tail.is_some() {
            return Err(ResultsError::BadLine {
                path: input.clone(),
                line: lines.lines.len() + 1,
                reason: "the last line is cut off (an interrupted run: resume it first)".into(),
            });
        }
        for (key, line) in lines.lines {
            if seen.insert(key.clone()) {
                merged.push((key, line));
            } else {
                duplicates += 1;
            }
        }
    }
    merged.sort_by(|a, b| a.0.order(&b.0));
    let mut text = String::new();
    for (_, line) in &merged {
        text.push_str(line);
        text.push('\n');
    }
    let name = out
        .file_name()
        .map_or("merge".into(), |n| n.to_string_lossy());
    let tmp = out.with_file_name(format!("{name}.merging"));
    std::fs::write(&tmp, text).map_err(io_error(&tmp))?;
    std::fs::rename(&tmp, out).map_err(io_error(out))?;
    Ok(MergeSummary {
        cases: merged.len(),
        duplicates,
    })
}
