//! The 10-line `.nl` header (always text, for both the text `g` and the binary `b` format):
//! problem dimensions, nonlinearity and integrality counts, nonzeros, common expressions.

use super::error::{ErrorKind, Fault, Location, NlError};
use super::source::{Source, TextSource};

/// The header of a `.nl` file. Field names follow Gay, "Writing .nl Files", §2.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Header {
    /// Binary (`b`) rather than text (`g`) format.
    pub binary: bool,
    /// The options AMPL reserves for itself (echoed back in the `.sol` file).
    pub options: Vec<i64>,
    /// The variable-bound tolerance that follows the options when `options[1] == 3`.
    pub vbtol: Option<f64>,
    /// Number of variables.
    pub n_var: usize,
    /// Number of (algebraic) constraints.
    pub n_con: usize,
    /// Number of objectives.
    pub n_obj: usize,
    /// Number of range constraints.
    pub n_ranges: usize,
    /// Number of equality constraints.
    pub n_eqns: usize,
    /// Number of logical constraints.
    pub n_lcons: usize,
    /// Number of nonlinear constraints.
    pub nlc: usize,
    /// Number of nonlinear objectives.
    pub nlo: usize,
    /// Complementarity conditions: linear, nonlinear, double inequalities, nonzero lower bounds.
    pub complementarity: [usize; 4],
    /// Network constraints: nonlinear, linear.
    pub network: [usize; 2],
    /// Nonlinear variables in constraints, objectives, both.
    pub nl_vars: [usize; 3],
    /// Linear network variables.
    pub nwv: usize,
    /// Number of imported functions.
    pub n_funcs: usize,
    /// Floating-point arithmetic kind of a binary file (1 IEEE little endian, 2 big endian).
    pub arith: usize,
    /// Flags (1: the writer wants output suffixes).
    pub flags: usize,
    /// Discrete variables: linear binary, linear integer, nonlinear integer in both, in
    /// constraints only, in objectives only.
    pub discrete: [usize; 5],
    /// Nonzeros in the Jacobian.
    pub nzc: usize,
    /// Nonzeros in the objective gradients.
    pub nzo: usize,
    /// Longest constraint and variable names.
    pub max_name_len: [usize; 2],
    /// Common expressions (defined variables): in both, constraints, objectives, a single
    /// constraint, a single objective.
    pub common: [usize; 5],
}

impl Header {
    /// Total number of defined variables (common expressions).
    pub fn n_common(&self) -> usize {
        self.common.iter().sum()
    }

    /// Number of integer variables of any kind.
    pub fn n_integer(&self) -> usize {
        self.discrete.iter().sum()
    }
}

/// Reads the header from the start of `data`; returns it and the byte offset and line number
/// where the segments begin.
pub(crate) fn read_header(data: &[u8], file: &str) -> Result<(Header, usize, usize), NlError> {
    let mut src = TextSource::new(data, 1);
    let mut h = Header::default();
    let mut line = 1;
    let wrap = |f: Fault, line: usize| NlError {
        file: file.to_string(),
        location: f.location,
        segment: format!("header line {line}"),
        kind: if f.kind == ErrorKind::Token {
            ErrorKind::Header
        } else {
            f.kind
        },
        message: f.message,
    };
    let result = (|| -> Result<(), Fault> {
        match src.read_key()? {
            Some(b'g') => h.binary = false,
            Some(b'b') => h.binary = true,
            Some(c) => {
                return Err(Fault::new(
                    Location::Line(1),
                    ErrorKind::Header,
                    format!(
                        "not a .nl file: it must start with 'g' (text) or 'b' (binary), found '{}'",
                        char::from(c).escape_default()
                    ),
                ));
            }
            None => {
                return Err(Fault::new(
                    Location::Line(1),
                    ErrorKind::Truncated,
                    "the file is empty",
                ));
            }
        }
        let n_opts = src.read_opt_uint()?.unwrap_or(0);
        if n_opts > 9 {
            return Err(Fault::new(
                src.location(),
                ErrorKind::Header,
                format!("{n_opts} AMPL options: at most 9 are allowed"),
            ));
        }
        for _ in 0..n_opts {
            match src.read_opt_f64()? {
                Some(v) if v.fract() == 0.0 && v.abs() < 1e15 => h.options.push(v as i64),
                _ => break,
            }
        }
        if h.options.get(1) == Some(&3) {
            h.vbtol = src.read_opt_f64()?;
        }
        src.skip_line()?;
        line = 2;
        h.n_var = src.read_uint()? as usize;
        h.n_con = src.read_uint()? as usize;
        h.n_obj = src.read_uint()? as usize;
        if let Some(r) = src.read_opt_uint()? {
            h.n_ranges = r as usize;
            if let Some(e) = src.read_opt_uint()? {
                h.n_eqns = e as usize;
                h.n_lcons = src.read_opt_uint()?.unwrap_or(0) as usize;
            }
        }
        src.skip_line()?;
        line = 3;
        h.nlc = src.read_uint()? as usize;
        h.nlo = src.read_uint()? as usize;
        for k in 0..4 {
            match src.read_opt_uint()? {
                Some(v) => h.complementarity[k] = v as usize,
                None => break,
            }
        }
        src.skip_line()?;
        line = 4;
        h.network = [src.read_uint()? as usize, src.read_uint()? as usize];
        src.skip_line()?;
        line = 5;
        h.nl_vars[0] = src.read_uint()? as usize;
        h.nl_vars[1] = src.read_uint()? as usize;
        h.nl_vars[2] = src.read_opt_uint()?.unwrap_or(0) as usize;
        src.skip_line()?;
        line = 6;
        h.nwv = src.read_uint()? as usize;
        h.n_funcs = src.read_uint()? as usize;
        if let Some(a) = src.read_opt_uint()? {
            h.arith = a as usize;
            h.flags = src.read_opt_uint()?.unwrap_or(0) as usize;
        }
        src.skip_line()?;
        line = 7;
        h.discrete[0] = src.read_uint()? as usize;
        h.discrete[1] = src.read_uint()? as usize;
        for k in 2..5 {
            h.discrete[k] = src.read_opt_uint()?.unwrap_or(0) as usize;
        }
        src.skip_line()?;
        line = 8;
        h.nzc = src.read_uint()? as usize;
        h.nzo = src.read_uint()? as usize;
        src.skip_line()?;
        line = 9;
        h.max_name_len = [src.read_uint()? as usize, src.read_uint()? as usize];
        src.skip_line()?;
        line = 10;
        for k in 0..5 {
            h.common[k] = src.read_uint()? as usize;
        }
        src.skip_line()?;
        Ok(())
    })();
    result.map_err(|f| wrap(f, line))?;
    let body = src.position();
    let fail = |line: usize, kind: ErrorKind, message: String| NlError {
        file: file.to_string(),
        location: Location::Line(line),
        segment: format!("header line {line}"),
        kind,
        message,
    };
    check_sizes(&h, data.len() - body).map_err(|(l, m)| fail(l, ErrorKind::TooLarge, m))?;
    if h.binary && !matches!(h.arith, 0..=2) {
        return Err(fail(
            6,
            ErrorKind::Unsupported,
            format!(
                "binary file with floating-point arithmetic kind {} (only IEEE 754, kinds 1 and 2, is supported)",
                h.arith
            ),
        ));
    }
    let unsupported = [
        (
            7,
            h.n_integer(),
            "integer or binary variables (stride solves continuous problems; relax integrality in the model)",
        ),
        (
            3,
            h.complementarity[0] + h.complementarity[1],
            "complementarity constraints",
        ),
        (2, h.n_lcons, "logical constraints"),
        (6, h.n_funcs, "imported (external) functions"),
    ];
    for (l, count, what) in unsupported {
        if count > 0 {
            return Err(fail(
                l,
                ErrorKind::Unsupported,
                format!("the problem has {count} {what}, which stride does not support"),
            ));
        }
    }
    Ok((h, body, src.line()))
}

/// Rejects counts the rest of the file cannot possibly hold, before anything is allocated:
/// every variable needs a bound entry, every constraint a range entry, every nonzero a
/// `J`/`G` entry, every defined variable a `V` segment, each at least a few bytes.
fn check_sizes(h: &Header, body_len: usize) -> Result<(), (usize, String)> {
    let (per_item, per_nz) = if h.binary { (1, 12) } else { (2, 4) };
    let checks = [
        (2, "variables", h.n_var, per_item),
        (2, "constraints", h.n_con, per_item),
        (2, "objectives", h.n_obj, per_item),
        (8, "Jacobian nonzeros", h.nzc, per_nz),
        (8, "gradient nonzeros", h.nzo, per_nz),
        (10, "common expressions", h.n_common(), per_item),
    ];
    for (line, what, count, bytes) in checks {
        if count.saturating_mul(bytes) > body_len {
            return Err((
                line,
                format!(
                    "the header declares {count} {what}, but the {body_len} bytes after the header cannot hold them (truncated or corrupt file)"
                ),
            ));
        }
    }
    if h.n_var.saturating_add(h.n_common()) > super::source::MAX_INDEX as usize {
        return Err((10, "too many variables and common expressions".into()));
    }
    Ok(())
}
