//! The `.nl` segment reader (Gay, "Writing .nl Files"): `C` constraint bodies, `O`
//! objectives, `V` defined variables, `d`/`x` dual and primal starts, `r`/`b` bounds, `k`
//! Jacobian column counts, `J`/`G` linear parts and sparsity, `S` suffixes. Imported
//! functions (`F`), logical constraints (`L`) and complementarity rows are reported as
//! unsupported. Every count is checked against what the segments hold.

use super::error::{ErrorKind, FResult, Fault, Location, NlError};
use super::expr::{Arena, Limits, NodeId};
use super::header::{Header, read_header};
use super::source::{BinarySource, Recorder, Source, TextSource};
use std::path::Path;

/// An objective of a `.nl` file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Objective {
    /// Maximise rather than minimise.
    pub maximize: bool,
    /// The nonlinear part.
    pub expr: Option<NodeId>,
    /// The linear part and gradient sparsity (`G` segment): variable, coefficient.
    pub linear: Vec<(usize, f64)>,
}

/// A constraint body of a `.nl` file: `linear + expr`, bounded by the `r` segment.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Constraint {
    /// The nonlinear part (`C` segment).
    pub expr: Option<NodeId>,
    /// The linear part and Jacobian sparsity (`J` segment): variable, coefficient.
    pub linear: Vec<(usize, f64)>,
}

/// A defined variable (common expression, `V` segment): `linear + expr`.
#[derive(Debug, Clone, PartialEq)]
pub struct Defined {
    /// Linear terms: variable, coefficient.
    pub linear: Vec<(usize, f64)>,
    /// The nonlinear part.
    pub expr: NodeId,
    /// Where AMPL says it is used (0: several places; otherwise a constraint or objective).
    pub position: usize,
}

/// What a suffix is attached to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SuffixTarget {
    /// Variables.
    Variable,
    /// Constraints.
    Constraint,
    /// Objectives.
    Objective,
    /// The problem.
    Problem,
}

/// A suffix (`S` segment), e.g. `scaling_factor`.
#[derive(Debug, Clone, PartialEq)]
pub struct Suffix {
    /// Its name.
    pub name: String,
    /// What it is attached to.
    pub target: SuffixTarget,
    /// Real (rather than integer) values.
    pub real: bool,
    /// Index, value.
    pub values: Vec<(usize, f64)>,
}

/// A parsed `.nl` file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NlFile {
    /// The file name, for messages.
    pub name: String,
    /// The header.
    pub header: Header,
    /// Every expression node.
    pub arena: Arena,
    /// Variable lower bounds.
    pub var_lower: Vec<f64>,
    /// Variable upper bounds.
    pub var_upper: Vec<f64>,
    /// Constraint lower bounds.
    pub con_lower: Vec<f64>,
    /// Constraint upper bounds.
    pub con_upper: Vec<f64>,
    /// Primal start values given (`x` segment).
    pub primal_start: Vec<(usize, f64)>,
    /// Dual start values given (`d` segment).
    pub dual_start: Vec<(usize, f64)>,
    /// The objectives.
    pub objectives: Vec<Objective>,
    /// The constraints.
    pub constraints: Vec<Constraint>,
    /// The defined variables.
    pub defined: Vec<Option<Defined>>,
    /// The defined variables in the order the file defines them (a definition uses only
    /// earlier ones).
    pub def_order: Vec<usize>,
    /// The suffixes.
    pub suffixes: Vec<Suffix>,
    /// Cumulative Jacobian column counts (`k` segment), when given.
    pub column_counts: Option<Vec<usize>>,
}

impl NlFile {
    /// The primal start of the `x` segment (0 where it gives none).
    pub fn start_point(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.header.n_var];
        for &(i, v) in &self.primal_start {
            x[i] = v;
        }
        x
    }
}

/// Reads a `.nl` file (text or binary) from disk.
pub fn read_nl(path: &Path) -> Result<NlFile, NlError> {
    let name = path.display().to_string();
    let data = std::fs::read(path).map_err(|e| NlError::io(&name, e))?;
    parse_nl(&data, &name)
}

/// Parses the bytes of a `.nl` file (text or binary); `name` names it in messages.
pub fn parse_nl(data: &[u8], name: &str) -> Result<NlFile, NlError> {
    let (header, body, line) = read_header(data, name)?;
    if header.binary {
        let mut src = BinarySource::new(&data[body..], body, header.arith == 2);
        Reader::new(name, header).run(&mut src)
    } else {
        let mut src = TextSource::new(&data[body..], line);
        Reader::new(name, header).run(&mut src)
    }
}

/// Converts a text `.nl` file into the binary format (little-endian IEEE doubles), checking
/// it on the way.
pub fn text_to_binary(data: &[u8], name: &str) -> Result<Vec<u8>, NlError> {
    let (header, body, line) = read_header(data, name)?;
    if header.binary {
        return Err(NlError {
            file: name.into(),
            location: Location::Line(1),
            segment: "header line 1".into(),
            kind: ErrorKind::Header,
            message: "the file is already binary".into(),
        });
    }
    let text = String::from_utf8_lossy(&data[..body]);
    let mut out = String::new();
    for (k, l) in text.lines().enumerate() {
        match k {
            0 => out.push_str(&format!("b{}", &l[1..])),
            5 => out.push_str(&format!(
                " {} {} 1 {}\t# linear network variables; functions; arith, flags",
                header.nwv, header.n_funcs, header.flags
            )),
            _ => out.push_str(l),
        }
        out.push('\n');
    }
    let mut rec = Recorder {
        inner: TextSource::new(&data[body..], line),
        out: out.into_bytes(),
    };
    Reader::new(name, header).run(&mut rec)?;
    Ok(rec.out)
}

/// The header counts a segment needs (copied, so that reading a segment allocates nothing).
#[derive(Clone, Copy)]
struct Dims {
    n_var: usize,
    n_con: usize,
    n_obj: usize,
    n_common: usize,
    nzc: usize,
    nzo: usize,
    binary: bool,
}

impl Dims {
    fn of(h: &Header) -> Self {
        Self {
            n_var: h.n_var,
            n_con: h.n_con,
            n_obj: h.n_obj,
            n_common: h.n_common(),
            nzc: h.nzc,
            nzo: h.nzo,
            binary: h.binary,
        }
    }
}

struct Reader<'a> {
    file: &'a str,
    nl: NlFile,
    segment: String,
    has_b: bool,
    has_r: bool,
    has_con_expr: Vec<bool>,
    has_obj_expr: Vec<bool>,
    has_j: Vec<bool>,
    has_g: Vec<bool>,
    is_defined: Vec<bool>,
    nz_j: usize,
    nz_g: usize,
}

impl<'a> Reader<'a> {
    fn new(file: &'a str, header: Header) -> Self {
        let (n, m, no, nc) = (header.n_var, header.n_con, header.n_obj, header.n_common());
        // Sizes were checked against the file size by `read_header`.
        let nl = NlFile {
            name: file.to_string(),
            var_lower: vec![f64::NEG_INFINITY; n],
            var_upper: vec![f64::INFINITY; n],
            con_lower: vec![f64::NEG_INFINITY; m],
            con_upper: vec![f64::INFINITY; m],
            objectives: vec![Objective::default(); no],
            constraints: vec![Constraint::default(); m],
            defined: vec![None; nc],
            header,
            ..NlFile::default()
        };
        Self {
            file,
            nl,
            segment: "segments".into(),
            has_b: false,
            has_r: false,
            has_con_expr: vec![false; m],
            has_obj_expr: vec![false; no],
            has_j: vec![false; m],
            has_g: vec![false; no],
            is_defined: vec![false; nc],
            nz_j: 0,
            nz_g: 0,
        }
    }

    fn wrap(&self, f: Fault) -> NlError {
        NlError {
            file: self.file.to_string(),
            location: f.location,
            segment: self.segment.clone(),
            kind: f.kind,
            message: f.message,
        }
    }

    fn limits(&self) -> Limits {
        Limits {
            n_var: self.nl.header.n_var,
            n_common: self.nl.header.n_common(),
        }
    }

    fn run<S: Source>(mut self, src: &mut S) -> Result<NlFile, NlError> {
        loop {
            match self.segment(src) {
                Ok(true) => {}
                Ok(false) => break,
                Err(f) => return Err(self.wrap(f)),
            }
        }
        self.segment = "end of file".into();
        self.finish(src.location()).map_err(|f| self.wrap(f))?;
        Ok(self.nl)
    }

    /// An index below `n` for `what`.
    fn index<S: Source>(src: &mut S, n: usize, what: &str) -> FResult<usize> {
        let i = src.read_uint()? as usize;
        if i >= n {
            return Err(Fault::new(
                src.location(),
                ErrorKind::Index,
                format!("{what} index {i} out of range (the header declares {n})"),
            ));
        }
        Ok(i)
    }

    /// A count of items that each need at least `bytes` more bytes of the file.
    fn count<S: Source>(src: &mut S, max: usize, bytes: usize, what: &str) -> FResult<usize> {
        let k = src.read_uint()? as usize;
        if k > max {
            return Err(Fault::new(
                src.location(),
                ErrorKind::Count,
                format!("{k} {what}, more than the {max} the header allows"),
            ));
        }
        if k.saturating_mul(bytes) > src.remaining() {
            return Err(Fault::new(
                src.location(),
                ErrorKind::Truncated,
                format!("{k} {what} announced, but the file ends before them"),
            ));
        }
        Ok(k)
    }

    /// Reads one segment; `false` at the end of the file.
    fn segment<S: Source>(&mut self, src: &mut S) -> FResult<bool> {
        let Some(key) = src.read_key()? else {
            return Ok(false);
        };
        let loc = src.location();
        let h = Dims::of(&self.nl.header);
        let min_entry = if h.binary { 12 } else { 4 };
        match key {
            b'C' => {
                self.segment = "segment C".into();
                let i = Self::index(src, h.n_con, "constraint")?;
                self.segment = format!("segment C (constraint {i})");
                src.end_line()?;
                if std::mem::replace(&mut self.has_con_expr[i], true) {
                    return Err(Fault::new(
                        loc,
                        ErrorKind::Count,
                        format!("second C segment for constraint {i}"),
                    ));
                }
                let e = self.nl.arena.read(src, self.limits(), &self.is_defined)?;
                self.nl.constraints[i].expr = Some(e);
            }
            b'O' => {
                self.segment = "segment O".into();
                let i = Self::index(src, h.n_obj, "objective")?;
                self.segment = format!("segment O (objective {i})");
                let sense = src.read_uint()?;
                if sense > 1 {
                    return Err(Fault::new(
                        src.location(),
                        ErrorKind::Token,
                        format!("objective sense {sense}: must be 0 (minimise) or 1 (maximise)"),
                    ));
                }
                src.end_line()?;
                if std::mem::replace(&mut self.has_obj_expr[i], true) {
                    return Err(Fault::new(
                        loc,
                        ErrorKind::Count,
                        format!("second O segment for objective {i}"),
                    ));
                }
                let e = self.nl.arena.read(src, self.limits(), &self.is_defined)?;
                self.nl.objectives[i].maximize = sense == 1;
                self.nl.objectives[i].expr = Some(e);
            }
            b'V' => {
                self.segment = "segment V".into();
                let i = src.read_uint()? as usize;
                let nc = h.n_common;
                if i < h.n_var || i - h.n_var >= nc {
                    return Err(Fault::new(
                        src.location(),
                        ErrorKind::Index,
                        format!(
                            "defined variable index {i} out of range (must be in {}..{} for {} variables and {nc} common expressions)",
                            h.n_var,
                            h.n_var + nc,
                            h.n_var
                        ),
                    ));
                }
                let k = i - h.n_var;
                self.segment = format!("segment V (defined variable {i})");
                let nlin = Self::count(src, h.n_var, min_entry, "linear terms")?;
                let position = src.read_uint()? as usize;
                src.end_line()?;
                if self.is_defined[k] {
                    return Err(Fault::new(
                        loc,
                        ErrorKind::Count,
                        format!("second V segment for defined variable {i}"),
                    ));
                }
                let linear = self.linear_terms(src, nlin)?;
                let e = self.nl.arena.read(src, self.limits(), &self.is_defined)?;
                self.nl.defined[k] = Some(Defined {
                    linear,
                    expr: e,
                    position,
                });
                self.is_defined[k] = true;
                self.nl.def_order.push(k);
            }
            b'F' => {
                self.segment = "segment F".into();
                return Err(Fault::new(
                    loc,
                    ErrorKind::Unsupported,
                    "imported (external) functions are not supported",
                ));
            }
            b'L' => {
                self.segment = "segment L".into();
                return Err(Fault::new(
                    loc,
                    ErrorKind::Unsupported,
                    "logical constraints are not supported",
                ));
            }
            b'S' => {
                self.segment = "segment S".into();
                let info = src.read_uint()?;
                if info > 7 {
                    return Err(Fault::new(
                        src.location(),
                        ErrorKind::Token,
                        format!("suffix kind {info}: must be 0..7"),
                    ));
                }
                let (target, items) = match info & 3 {
                    0 => (SuffixTarget::Variable, h.n_var),
                    1 => (SuffixTarget::Constraint, h.n_con),
                    2 => (SuffixTarget::Objective, h.n_obj),
                    _ => (SuffixTarget::Problem, 1),
                };
                let n = Self::count(src, items, if h.binary { 8 } else { 4 }, "suffix values")?;
                let name = src.read_name()?;
                self.segment = format!("segment S (suffix {name})");
                src.end_line()?;
                let real = info & 4 != 0;
                let mut values = Vec::with_capacity(n);
                for _ in 0..n {
                    let i = Self::index(src, items, "suffix item")?;
                    let v = if real {
                        src.read_f64()?
                    } else {
                        src.read_int()? as f64
                    };
                    src.end_line()?;
                    values.push((i, v));
                }
                self.nl.suffixes.push(Suffix {
                    name,
                    target,
                    real,
                    values,
                });
            }
            b'b' => {
                self.segment = "segment b".into();
                src.end_line()?;
                if std::mem::replace(&mut self.has_b, true) {
                    return Err(Fault::new(loc, ErrorKind::Count, "second b segment"));
                }
                for i in 0..h.n_var {
                    self.segment = format!("segment b (variable {i})");
                    let (l, u) = Self::bound(src, false)?;
                    self.nl.var_lower[i] = l;
                    self.nl.var_upper[i] = u;
                }
            }
            b'r' => {
                self.segment = "segment r".into();
                src.end_line()?;
                if std::mem::replace(&mut self.has_r, true) {
                    return Err(Fault::new(loc, ErrorKind::Count, "second r segment"));
                }
                for i in 0..h.n_con {
                    self.segment = format!("segment r (constraint {i})");
                    let (l, u) = Self::bound(src, true)?;
                    self.nl.con_lower[i] = l;
                    self.nl.con_upper[i] = u;
                }
            }
            b'k' | b'K' => {
                self.segment = format!("segment {}", char::from(key));
                let n = src.read_uint()? as usize;
                let expect = h.n_var.saturating_sub(1);
                if n != expect {
                    return Err(Fault::new(
                        src.location(),
                        ErrorKind::Count,
                        format!(
                            "{n} column counts, but the header's {} variables need {expect}",
                            h.n_var
                        ),
                    ));
                }
                src.end_line()?;
                let mut cum = Vec::with_capacity(n);
                let mut total = 0usize;
                for j in 0..n {
                    let c = src.read_uint()? as usize;
                    let c = if key == b'k' {
                        if c < total {
                            return Err(Fault::new(
                                src.location(),
                                ErrorKind::Count,
                                format!(
                                    "cumulative column count {c} of column {j} is below the previous {total}"
                                ),
                            ));
                        }
                        c
                    } else {
                        total + c
                    };
                    if c > h.nzc {
                        return Err(Fault::new(
                            src.location(),
                            ErrorKind::Count,
                            format!(
                                "column count {c} exceeds the header's {} Jacobian nonzeros",
                                h.nzc
                            ),
                        ));
                    }
                    total = c;
                    cum.push(c);
                    src.end_line()?;
                }
                self.nl.column_counts = Some(cum);
            }
            b'J' => {
                self.segment = "segment J".into();
                let i = Self::index(src, h.n_con, "constraint")?;
                self.segment = format!("segment J (constraint {i})");
                let n = Self::count(src, h.n_var, min_entry, "Jacobian entries")?;
                src.end_line()?;
                if std::mem::replace(&mut self.has_j[i], true) {
                    return Err(Fault::new(
                        loc,
                        ErrorKind::Count,
                        format!("second J segment for constraint {i}"),
                    ));
                }
                self.nz_j += n;
                if self.nz_j > h.nzc {
                    return Err(Fault::new(
                        loc,
                        ErrorKind::Count,
                        format!(
                            "the J segments so far hold {} entries, more than the header's {} Jacobian nonzeros",
                            self.nz_j, h.nzc
                        ),
                    ));
                }
                self.nl.constraints[i].linear = self.linear_terms(src, n)?;
            }
            b'G' => {
                self.segment = "segment G".into();
                let i = Self::index(src, h.n_obj, "objective")?;
                self.segment = format!("segment G (objective {i})");
                let n = Self::count(src, h.n_var, min_entry, "gradient entries")?;
                src.end_line()?;
                if std::mem::replace(&mut self.has_g[i], true) {
                    return Err(Fault::new(
                        loc,
                        ErrorKind::Count,
                        format!("second G segment for objective {i}"),
                    ));
                }
                self.nz_g += n;
                if self.nz_g > h.nzo {
                    return Err(Fault::new(
                        loc,
                        ErrorKind::Count,
                        format!(
                            "the G segments so far hold {} entries, more than the header's {} gradient nonzeros",
                            self.nz_g, h.nzo
                        ),
                    ));
                }
                self.nl.objectives[i].linear = self.linear_terms(src, n)?;
            }
            b'x' | b'd' => {
                let (what, items) = if key == b'x' {
                    ("variable", h.n_var)
                } else {
                    ("constraint", h.n_con)
                };
                self.segment = format!("segment {}", char::from(key));
                let n = Self::count(src, items, min_entry, "start values")?;
                src.end_line()?;
                let mut values = Vec::with_capacity(n);
                for _ in 0..n {
                    let i = Self::index(src, items, what)?;
                    let v = src.read_f64()?;
                    src.end_line()?;
                    values.push((i, v));
                }
                if key == b'x' {
                    self.nl.primal_start = values;
                } else {
                    self.nl.dual_start = values;
                }
            }
            c => {
                self.segment = "segments".into();
                return Err(Fault::new(
                    loc,
                    ErrorKind::Token,
                    format!(
                        "unknown segment '{}' (expected one of C O V F L S b r k K J G x d)",
                        char::from(c).escape_default()
                    ),
                ));
            }
        }
        Ok(true)
    }

    fn linear_terms<S: Source>(&self, src: &mut S, n: usize) -> FResult<Vec<(usize, f64)>> {
        let n_var = self.nl.header.n_var;
        let mut terms = Vec::with_capacity(n);
        for _ in 0..n {
            let v = Self::index(src, n_var, "variable")?;
            let c = src.read_f64()?;
            src.end_line()?;
            terms.push((v, c));
        }
        let mut seen: Vec<usize> = terms.iter().map(|t| t.0).collect();
        seen.sort_unstable();
        if let Some(w) = seen.windows(2).find(|w| w[0] == w[1]) {
            return Err(Fault::new(
                src.location(),
                ErrorKind::Index,
                format!("variable {} listed twice", w[0]),
            ));
        }
        Ok(terms)
    }

    /// One bound entry: `0 l u`, `1 u`, `2 l`, `3`, `4 c` (and `5 k i` complementarity).
    fn bound<S: Source>(src: &mut S, constraint: bool) -> FResult<(f64, f64)> {
        let key = src.read_key()?.ok_or_else(|| {
            Fault::new(
                src.location(),
                ErrorKind::Truncated,
                "the file ends inside the bounds",
            )
        })?;
        let inf = f64::INFINITY;
        let b = match key {
            b'0' => (src.read_f64()?, src.read_f64()?),
            b'1' => (-inf, src.read_f64()?),
            b'2' => (src.read_f64()?, inf),
            b'3' => (-inf, inf),
            b'4' => {
                let c = src.read_f64()?;
                (c, c)
            }
            b'5' if constraint => {
                return Err(Fault::new(
                    src.location(),
                    ErrorKind::Unsupported,
                    "complementarity constraint (bound type 5) is not supported",
                ));
            }
            c => {
                return Err(Fault::new(
                    src.location(),
                    ErrorKind::Token,
                    format!(
                        "expected a bound type 0-4{}, found '{}'",
                        if constraint { " (or 5)" } else { "" },
                        char::from(c).escape_default()
                    ),
                ));
            }
        };
        src.end_line()?;
        Ok(b)
    }

    /// Checks that the segments add up to what the header declares.
    fn finish(&mut self, at: Location) -> FResult<()> {
        let h = &self.nl.header;
        if h.n_var > 0 && !self.has_b {
            return Err(Fault::new(
                at,
                ErrorKind::Count,
                "segment b (variable bounds) missing",
            ));
        }
        if h.n_con > 0 && !self.has_r {
            return Err(Fault::new(
                at,
                ErrorKind::Count,
                "segment r (constraint bounds) missing",
            ));
        }
        if self.nz_j != h.nzc {
            return Err(Fault::new(
                at,
                ErrorKind::Count,
                format!(
                    "header line 8 declares {} Jacobian nonzeros, but the J segments hold {}",
                    h.nzc, self.nz_j
                ),
            ));
        }
        if self.nz_g != h.nzo {
            return Err(Fault::new(
                at,
                ErrorKind::Count,
                format!(
                    "header line 8 declares {} gradient nonzeros, but the G segments hold {}",
                    h.nzo, self.nz_g
                ),
            ));
        }
        if let Some(cum) = &self.nl.column_counts {
            let mut per_col = vec![0usize; h.n_var];
            for c in &self.nl.constraints {
                for &(v, _) in &c.linear {
                    per_col[v] += 1;
                }
            }
            let mut total = 0;
            for (j, &c) in cum.iter().enumerate() {
                total += per_col[j];
                if total != c {
                    self.segment = "segment k".into();
                    return Err(Fault::new(
                        at,
                        ErrorKind::Count,
                        format!(
                            "the k segment gives {c} Jacobian entries in columns 0..={j}, but the J segments hold {total}"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}
