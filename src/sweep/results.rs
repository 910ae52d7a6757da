//! Sweep results as JSON lines: which cases a file already holds (for resuming), appending,
//! and merging shards. A line is identified by its case key — leg, cost, r, V, D, N, L_min and
//! transcription, compared bit for bit (serde_json writes floats so that they read back
//! exactly) — and carries the settings it was solved with (`sweep_settings`). A line is a
//! result (the fields of `stride solve --json`) or a failure record (the key fields and an
//! `error`); the last line of a case is what the file says about it, so a case solved again
//! (`--retry-failed`) supersedes its earlier line.

use crate::gait::{GaitProblem, Transcription};
use crate::solve::Status;
use crate::solve::format::short;
use serde_json::{Map, Value};
use std::collections::HashMap;
use std::io::{Read, Write};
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
    /// Another process holds the file's lock.
    #[error(
        "{0}: in use by another stride sweep (it holds the file's lock); wait for it to finish or give another --out"
    )]
    Locked(PathBuf),
    /// The path is not a regular file (a device, a pipe, a directory).
    #[error(
        "{0}: not a regular file; a sweep appends to and resumes from its --out, so give a file path"
    )]
    NotAFile(PathBuf),
    /// Shards disagree about cases.
    #[error("{0}")]
    Conflicts(String),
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

    /// The key fields as JSON (those of a result line).
    pub fn fields(&self) -> Map<String, Value> {
        let [ratio, speed, step, lmin] = self.numbers.map(f64::from_bits);
        let mut m = Map::new();
        m.insert("leg".into(), self.leg.clone().into());
        m.insert("ratio".into(), ratio.into());
        m.insert("speed".into(), speed.into());
        m.insert("step".into(), step.into());
        m.insert("cost_kind".into(), self.cost_kind.clone().into());
        m.insert("nodes".into(), self.nodes.into());
        m.insert("lmin".into(), lmin.into());
        m.insert("transcription".into(), self.transcription.clone().into());
        m
    }

    /// A short description for messages:
    /// `serial r = 2 V = 0.7 D = 0.5 tcot N = 40 L_min = 0.8 multiple`.
    pub fn describe(&self) -> String {
        let [ratio, speed, step, lmin] = self.numbers.map(|b| short(f64::from_bits(b)));
        format!(
            "{} r = {ratio} V = {speed} D = {step} {} N = {} L_min = {lmin} {}",
            self.leg, self.cost_kind, self.nodes, self.transcription
        )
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

/// What a file's last line for a case says.
#[derive(Debug, Clone, PartialEq)]
pub struct Recorded {
    /// The `sweep_settings` the case was solved with (`Null` for a line that has none).
    pub settings: Value,
    /// The case failed: a failure record, or a status that is not a success.
    pub failed: bool,
    /// The line, without its newline.
    line: String,
}

impl Recorded {
    /// What the line says in a few words: `cost 1.23e-1 (optimal)` or the error.
    pub fn outcome(&self) -> String {
        let v: Value = serde_json::from_str(&self.line).unwrap_or(Value::Null);
        match v.get("error").and_then(Value::as_str) {
            Some(error) => format!("error: {error}"),
            None => format!(
                "cost {} ({})",
                v.get("cost").map_or("?".into(), Value::to_string),
                v.get("status").and_then(Value::as_str).unwrap_or("?")
            ),
        }
    }

    /// The line without its timing (`solve_seconds`), which differs between identical runs.
    fn content(&self) -> Value {
        let mut v: Value = serde_json::from_str(&self.line).unwrap_or(Value::Null);
        if let Some(m) = v.as_object_mut() {
            m.remove("solve_seconds");
        }
        v
    }
}

/// Parses one line: its key and what it records, or why it is not a sweep line.
fn parse_line(content: &str) -> Result<(CaseKey, Recorded), String> {
    let v: Value = serde_json::from_str(content).map_err(|e| e.to_string())?;
    let key = CaseKey::from_json(&v)?;
    let failed = match v.get("error") {
        Some(error) if error.is_string() => true,
        Some(_) => return Err("field 'error' is not a string".into()),
        None => {
            let status = v
                .get("status")
                .ok_or("field 'status' is missing")
                .and_then(|s| {
                    serde_json::from_value::<Status>(s.clone())
                        .map_err(|_| "field 'status' is not a solver status")
                })?;
            if v.get("iterations").and_then(Value::as_u64).is_none() {
                return Err("field 'iterations' is missing or not an integer".into());
            }
            if status.is_success() && v.get("cost").and_then(Value::as_f64).is_none() {
                return Err("field 'cost' is missing or not a number".into());
            }
            !status.is_success()
        }
    };
    let settings = v.get("sweep_settings").cloned().unwrap_or(Value::Null);
    let line = content.to_string();
    Ok((
        key,
        Recorded {
            settings,
            failed,
            line,
        },
    ))
}

/// The lines of a file with their keys, in file order. A last line without its newline that
/// is the beginning of a JSON object is an interrupted write: it is reported in
/// `partial_tail` (its byte offset) rather than as an error; anything else that is not a
/// sweep line is an error naming the line.
struct Lines {
    lines: Vec<(CaseKey, Recorded)>,
    partial_tail: Option<u64>,
    /// File length in bytes.
    len: u64,
    /// The last line is complete but has no newline (a file edited by hand).
    missing_newline: bool,
}

impl Lines {
    /// The last line of each case.
    fn last_per_case(self) -> HashMap<CaseKey, Recorded> {
        self.lines.into_iter().collect()
    }
}

fn cut_off(line: &str) -> bool {
    line.trim_start().starts_with('{')
        && serde_json::from_str::<Value>(line).is_err_and(|e| e.is_eof())
}

fn parse_lines(path: &Path, text: &str) -> Result<Lines, ResultsError> {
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
        match parse_line(content) {
            Ok(parsed) => lines.push(parsed),
            Err(_) if !complete && cut_off(content) => partial_tail = Some(start),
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

fn read_lines(path: &Path) -> Result<Lines, ResultsError> {
    let text = std::fs::read_to_string(path).map_err(io_error(path))?;
    parse_lines(path, &text)
}

/// An existing `path` must be a regular file (following symbolic links: `/dev/stdout` is a
/// pipe or a terminal, `/dev/null` a device).
fn check_regular(path: &Path) -> Result<(), ResultsError> {
    match std::fs::metadata(path) {
        Ok(meta) if !meta.is_file() => Err(ResultsError::NotAFile(path.to_path_buf())),
        _ => Ok(()),
    }
}

/// The results file a sweep appends to, locked for this process, with what it holds.
pub struct ResultsFile {
    file: std::fs::File,
    path: PathBuf,
    recorded: HashMap<CaseKey, Recorded>,
}

impl ResultsFile {
    /// Opens (or creates) `path` for appending and takes its advisory lock (a second sweep on
    /// the same file is refused until the first exits). A partial last line left by an
    /// interrupted run is cut off (returned as `Some(bytes)` in the second value, for a
    /// warning); any other line that is not a sweep line is an error and the file is left
    /// untouched.
    pub fn open(path: &Path) -> Result<(Self, Option<u64>), ResultsError> {
        check_regular(path)?;
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .open(path)
            .map_err(io_error(path))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(ResultsError::Locked(path.to_path_buf()));
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io_error(path)(e)),
        }
        let mut text = String::new();
        file.read_to_string(&mut text).map_err(io_error(path))?;
        let lines = parse_lines(path, &text)?;
        if let Some(tail) = lines.partial_tail {
            file.set_len(tail).map_err(io_error(path))?;
        }
        if lines.missing_newline {
            file.write_all(b"\n").map_err(io_error(path))?;
        }
        let cut = lines.partial_tail.map(|t| lines.len - t);
        let results = Self {
            file,
            path: path.to_path_buf(),
            recorded: lines.last_per_case(),
        };
        Ok((results, cut))
    }

    /// What the file's last line for `key` says, if it has one.
    pub fn recorded(&self, key: &CaseKey) -> Option<&Recorded> {
        self.recorded.get(key)
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends one line (a result or a failure record, with its `sweep_settings`) and flushes
    /// it to the file.
    pub fn append(&mut self, key: CaseKey, line: &str) -> Result<(), ResultsError> {
        let (_, recorded) = parse_line(line).map_err(|reason| ResultsError::BadLine {
            path: self.path.clone(),
            line: 0,
            reason: format!("refusing to append an invalid line: {reason}"),
        })?;
        let mut text = line.to_string();
        text.push('\n');
        self.file
            .write_all(text.as_bytes())
            .and_then(|_| self.file.sync_data())
            .map_err(io_error(&self.path))?;
        self.recorded.insert(key, recorded);
        Ok(())
    }
}

/// Which line wins when shards hold different lines for a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Prefer {
    /// Differences are an error listing them.
    Neither,
    /// The first input (in argument order) holding the case.
    First,
    /// The last input holding the case.
    Last,
}

/// What a merge did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MergeSummary {
    /// Distinct cases written.
    pub cases: usize,
    /// Lines dropped because another input had the same case with the same result.
    pub duplicates: usize,
    /// Cases whose inputs disagreed (resolved by [`Prefer`]).
    pub conflicts: usize,
}

/// Merges result files into a new file `out`, one line per case (each input's last line for
/// it), sorted by case. Inputs holding the same result for a case (timings aside) are
/// duplicates; different results are conflicts, listed in the error unless `prefer` says
/// which input wins. Any line that is not a sweep line, in any input, is an error naming its
/// file and line; `out` is written to a temporary file and renamed, so a failed merge leaves
/// nothing behind.
pub fn merge(inputs: &[PathBuf], out: &Path, prefer: Prefer) -> Result<MergeSummary, ResultsError> {
    if out.exists() {
        return Err(ResultsError::Exists(out.to_path_buf()));
    }
    let mut merged: HashMap<CaseKey, (usize, Recorded)> = HashMap::new();
    let (mut duplicates, mut conflicts) = (0, Vec::new());
    for (k, input) in inputs.iter().enumerate() {
        let lines = read_lines(input)?;
        if lines.partial_tail.is_some() {
            return Err(ResultsError::BadLine {
                path: input.clone(),
                line: lines.lines.len() + 1,
                reason: "the last line is cut off (an interrupted run: resume it first)".into(),
            });
        }
        for (key, recorded) in lines.last_per_case() {
            match merged.get_mut(&key) {
                None => {
                    merged.insert(key, (k, recorded));
                }
                Some((_, held)) if held.content() == recorded.content() => duplicates += 1,
                Some((from, held)) => {
                    conflicts.push(format!(
                        "  {}: {} in {} but {} in {}",
                        key.describe(),
                        held.outcome(),
                        inputs[*from].display(),
                        recorded.outcome(),
                        input.display()
                    ));
                    if prefer == Prefer::Last {
                        (*from, *held) = (k, recorded);
                    }
                }
            }
        }
    }
    if prefer == Prefer::Neither && !conflicts.is_empty() {
        conflicts.sort();
        return Err(ResultsError::Conflicts(format!(
            "the inputs hold different results for {} cases (pass --prefer first or --prefer last to choose):\n{}",
            conflicts.len(),
            conflicts.join("\n")
        )));
    }
    let mut merged: Vec<(CaseKey, Recorded)> =
        merged.into_iter().map(|(k, (_, r))| (k, r)).collect();
    merged.sort_by(|a, b| a.0.order(&b.0));
    let mut text = String::new();
    for (_, recorded) in &merged {
        text.push_str(&recorded.line);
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
        conflicts: conflicts.len(),
    })
}
