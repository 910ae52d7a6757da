//! The `.nl` reader: Pyomo-written fixtures parse to the documented structure, text and binary
//! encodings agree, and every class of bad input gives an error naming the file, the line (or
//! byte offset) and the segment — never a panic, a hang or an absurd allocation.

use std::path::PathBuf;
use stride::ampl::{AmplNlp, ErrorKind, Location, NlError, parse_nl, read_nl, text_to_binary};
use stride::nlp::Nlp;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data/ampl")
        .join(name)
}

fn text(name: &str) -> String {
    std::fs::read_to_string(fixture(name)).expect("fixture")
}

/// Parses `src` and expects an error of `kind` at `line` in a segment containing `segment`.
fn expect_error(
    src: &str,
    kind: ErrorKind,
    line: Option<usize>,
    segment: &str,
    needle: &str,
) -> NlError {
    let e = parse_nl(src.as_bytes(), "bad.nl").expect_err("must fail");
    let msg = e.to_string();
    assert_eq!(e.kind, kind, "{msg}");
    if let Some(l) = line {
        assert_eq!(e.location, Location::Line(l), "{msg}");
        assert!(msg.contains(&format!("line {l}")), "{msg}");
    }
    assert!(
        e.segment.contains(segment),
        "segment '{}' in {msg}",
        e.segment
    );
    assert!(msg.contains(needle), "'{needle}' in {msg}");
    assert!(msg.starts_with("bad.nl: "), "{msg}");
    e
}

/// The line number (1-based) of the first line of `src` that starts with `prefix`.
fn line_of(src: &str, prefix: &str) -> usize {
    src.lines()
        .position(|l| l.starts_with(prefix))
        .expect("line")
        + 1
}

#[test]
fn hs071_parses_to_its_structure() {
    let nl = read_nl(&fixture("hs071.nl")).unwrap();
    let h = &nl.header;
    assert!(!h.binary);
    assert_eq!((h.n_var, h.n_con, h.n_obj, h.nlc, h.nlo), (4, 2, 1, 2, 1));
    assert_eq!((h.nzc, h.nzo), (8, 4));
    assert_eq!(h.options, vec![1, 1, 0]);
    assert_eq!(nl.var_lower, vec![1.0; 4]);
    assert_eq!(nl.var_upper, vec![5.0; 4]);
    assert_eq!(nl.con_lower, vec![25.0, 40.0]);
    assert_eq!(nl.con_upper, vec![f64::INFINITY, 40.0]);
    assert_eq!(
        nl.primal_start,
        vec![(0, 1.0), (1, 5.0), (2, 5.0), (3, 1.0)]
    );
    assert_eq!(nl.column_counts, Some(vec![2, 4, 6]));
    assert_eq!(
        nl.objectives[0].linear,
        vec![(0, 0.0), (1, 0.0), (2, 1.0), (3, 0.0)]
    );
    assert!(!nl.objectives[0].maximize);
    // f(x0) = 1·1·(1 + 5 + 5) + 5 = 16; g(x0) = (25, 52).
    let nlp = AmplNlp::new(&nl, None).unwrap();
    assert_eq!(nlp.objective(&[1.0, 5.0, 5.0, 1.0]).unwrap(), 16.0);
    let mut g = [0.0; 2];
    nlp.constraints(&[1.0, 5.0, 5.0, 1.0], &mut g).unwrap();
    assert_eq!(g, [25.0, 52.0]);
}

#[test]
fn defined_variables_and_suffix_free_features_parse() {
    let nl = read_nl(&fixture("features.nl")).unwrap();
    assert_eq!(nl.header.common, [1, 0, 0, 0, 0]);
    assert_eq!(nl.defined.len(), 1);
    assert!(nl.defined[0].is_some());
    assert!(nl.objectives[0].maximize);
}

#[test]
fn binary_encoding_reads_back_to_the_same_problem() {
    for name in ["hs071", "features", "hs080", "rosenbrock100"] {
        let src = text(&format!("{name}.nl"));
        let bin = text_to_binary(src.as_bytes(), name).unwrap();
        assert!(bin.starts_with(b"b3 1 1 0"));
        let a = parse_nl(src.as_bytes(), name).unwrap();
        let mut b = parse_nl(&bin, name).unwrap();
        assert!(b.header.binary);
        assert_eq!(b.header.arith, 1);
        b.header.binary = false;
        b.header.arith = a.header.arith;
        assert_eq!(a, b, "{name}");
    }
}

#[test]
fn hand_written_binary_file() {
    // min (x0 - 3)^2 with 0 <= x0 <= 10, written byte by byte.
    let mut f =
        b"b3 1 1 0\n 1 0 1 0 0\n 0 1\n 0 0\n 0 1 0\n 0 0 1 0\n 0 0 0 0 0\n 0 1\n 0 0\n 0 0 0 0 0\n"
            .to_vec();
    let int = |f: &mut Vec<u8>, v: i32| f.extend_from_slice(&v.to_le_bytes());
    let dbl = |f: &mut Vec<u8>, v: f64| f.extend_from_slice(&v.to_le_bytes());
    f.push(b'O');
    int(&mut f, 0);
    int(&mut f, 0);
    f.push(b'o');
    int(&mut f, 5);
    f.push(b'o');
    int(&mut f, 0);
    f.push(b'v');
    int(&mut f, 0);
    f.push(b'n');
    dbl(&mut f, -3.0);
    f.push(b's');
    f.extend_from_slice(&2i16.to_le_bytes());
    f.push(b'b');
    f.push(b'0');
    dbl(&mut f, 0.0);
    dbl(&mut f, 10.0);
    f.push(b'G');
    int(&mut f, 0);
    int(&mut f, 1);
    int(&mut f, 0);
    dbl(&mut f, 0.0);
    let nl = parse_nl(&f, "hand.nl").unwrap();
    let nlp = AmplNlp::new(&nl, None).unwrap();
    assert_eq!(nlp.objective(&[1.0]).unwrap(), 4.0);
    let mut g = [0.0];
    nlp.gradient(&[1.0], &mut g).unwrap();
    assert_eq!(g, [-4.0]);
    // Truncated binary: the error gives the byte offset.
    let e = parse_nl(&f[..f.len() - 4], "hand.nl").unwrap_err();
    assert_eq!(e.kind, ErrorKind::Truncated);
    assert!(matches!(e.location, Location::Offset(_)), "{e}");
    assert!(e.to_string().contains("byte offset"), "{e}");
    assert!(e.segment.contains("segment G"), "{e}");
}

#[test]
fn wrong_header() {
    let src = text("hs071.nl");
    expect_error(
        &src.replacen('g', "x", 1),
        ErrorKind::Header,
        Some(1),
        "header line 1",
        "must start with 'g'",
    );
    expect_error("", ErrorKind::Truncated, Some(1), "header line 1", "empty");
    let bad = src.replacen(" 4 2 1 0 1 ", " 4 two 1 0 1", 1);
    expect_error(
        &bad,
        ErrorKind::Header,
        Some(2),
        "header line 2",
        "found 'two'",
    );
    let cut: String = src.lines().take(5).map(|l| format!("{l}\n")).collect();
    expect_error(
        &cut,
        ErrorKind::Truncated,
        Some(6),
        "header line 6",
        "end of the file",
    );
}

#[test]
fn truncated_files_name_the_segment() {
    let src = text("hs071.nl");
    // Cut inside the J segment of constraint 1, after its header line.
    let at = src.find("J1 4").unwrap();
    let cut = &src[..at + "J1 4\t#sphere\n0 0\n".len()];
    expect_error(
        cut,
        ErrorKind::Truncated,
        None,
        "segment J (constraint 1)",
        "file ends",
    );
    // Cut inside an expression.
    let at = src.find("O0 0").unwrap();
    let cut = &src[..at + "O0 0\t#f\no2\t#*\n".len()];
    expect_error(
        cut,
        ErrorKind::Truncated,
        None,
        "segment O (objective 0)",
        "ends inside an expression",
    );
    // Cut in the bounds: "b" announced four variables.
    let at = src.find("0 1 5\t#x[2]").unwrap();
    let e = expect_error(
        &src[..at],
        ErrorKind::Truncated,
        None,
        "segment b (variable 2)",
        "ends inside the bounds",
    );
    assert!(matches!(e.location, Location::Line(_)));
    // Every prefix of the file fails cleanly (or parses, when it ends between segments).
    for end in 0..src.len() {
        if let Err(e) = parse_nl(&src.as_bytes()[..end], "cut.nl") {
            assert!(!e.message.is_empty());
        }
    }
}

#[test]
fn counts_that_do_not_match_the_segments() {
    let src = text("hs071.nl");
    let bad = src.replacen(" 8 4 \t#", " 9 4 \t#", 1);
    let e = expect_error(
        &bad,
        ErrorKind::Count,
        None,
        "end of file",
        "declares 9 Jacobian nonzeros, but the J segments hold 8",
    );
    assert!(matches!(e.location, Location::Line(_)), "{e}");
    let bad = src.replacen(" 8 4 \t#", " 7 4 \t#", 1);
    expect_error(
        &bad,
        ErrorKind::Count,
        Some(line_of(&src, "J1 4")),
        "segment J (constraint 1)",
        "more than the header's 7",
    );
    let bad = src.replacen(" 8 4 \t#", " 8 5 \t#", 1);
    expect_error(
        &bad,
        ErrorKind::Count,
        None,
        "end of file",
        "5 gradient nonzeros, but the G segments hold 4",
    );
    let bad = src.replacen(
        "k3\t#intermediate Jacobian column lengths\n2\n4\n6",
        "k3\n2\n3\n6",
        1,
    );
    expect_error(&bad, ErrorKind::Count, None, "segment k", "columns 0..=1");
    let bad = src.replacen("k3\t", "k2\t", 1);
    expect_error(
        &bad,
        ErrorKind::Count,
        Some(line_of(&src, "k3")),
        "segment k",
        "need 3",
    );
    let bad = src.replacen("x4\t", "x5\t", 1);
    expect_error(
        &bad,
        ErrorKind::Count,
        Some(line_of(&src, "x4")),
        "segment x",
        "more than the 4",
    );
    // A missing bounds segment.
    let at = src.find("b\t#4 bounds").unwrap();
    let end = src.find("k3").unwrap();
    let bad = format!("{}{}", &src[..at], &src[end..]);
    expect_error(
        &bad,
        ErrorKind::Count,
        None,
        "end of file",
        "segment b (variable bounds) missing",
    );
}

#[test]
fn non_numeric_tokens() {
    let src = text("hs071.nl");
    let line = line_of(&src, "2 25");
    let bad = src.replacen("2 25\t#product", "2 twenty-five", 1);
    expect_error(
        &bad,
        ErrorKind::Token,
        Some(line),
        "segment r (constraint 0)",
        "expected a number, found 'twenty-five'",
    );
    let bad = src.replacen("C1\t#sphere", "C1x", 1);
    expect_error(
        &bad,
        ErrorKind::Token,
        Some(line_of(&src, "C1")),
        "segment C",
        "found '1x'",
    );
    let bad = src.replacen("0 1.0\t#x[0]", "0 1.0 2.0", 1);
    expect_error(
        &bad,
        ErrorKind::Token,
        Some(line_of(&src, "0 1.0")),
        "segment x",
        "unexpected '2.0'",
    );
    let bad = src.replacen("n2\n", "nabc\n", 1);
    expect_error(
        &bad,
        ErrorKind::Token,
        None,
        "segment C (constraint 1)",
        "found 'abc'",
    );
    let bad = src.replacen("r\t#2 ranges", "q\t#", 1);
    expect_error(
        &bad,
        ErrorKind::Token,
        Some(line_of(&src, "r\t")),
        "segments",
        "unknown segment 'q'",
    );
    let bad = src.replacen("0 1 5\t#x[1]", "7 1 5", 1);
    expect_error(
        &bad,
        ErrorKind::Token,
        None,
        "segment b (variable 1)",
        "bound type",
    );
}

#[test]
fn unknown_opcodes_and_out_of_range_indices() {
    let src = text("hs071.nl");
    let line = src.lines().position(|l| l.starts_with("o54")).unwrap() + 1;
    let bad = src.replacen("o54\t# sumlist", "o7", 1);
    expect_error(
        &bad,
        ErrorKind::Opcode,
        Some(line),
        "segment C (constraint 1)",
        "unknown opcode o7",
    );
    let bad = src.replacen("o54\t# sumlist", "o1000000", 1);
    expect_error(
        &bad,
        ErrorKind::Opcode,
        Some(line),
        "segment C (constraint 1)",
        "unknown opcode o1000000",
    );
    let bad = src.replacen("v3\t#x[3]", "v9", 1);
    expect_error(
        &bad,
        ErrorKind::Index,
        Some(line_of(&src, "v3")),
        "segment C (constraint 0)",
        "v9 out of range",
    );
    let bad = src.replacen("C1\t", "C2\t", 1);
    expect_error(
        &bad,
        ErrorKind::Index,
        Some(line_of(&src, "C1")),
        "segment C",
        "constraint index 2 out of range",
    );
    let bad = src.replacen("J1 4\t#sphere\n0 0\n", "J1 4\n4 0\n", 1);
    expect_error(
        &bad,
        ErrorKind::Index,
        None,
        "segment J (constraint 1)",
        "variable index 4 out of range",
    );
    let bad = src.replacen("J1 4\t#sphere\n0 0\n1 0\n", "J1 4\n1 0\n1 0\n", 1);
    expect_error(
        &bad,
        ErrorKind::Index,
        None,
        "segment J (constraint 1)",
        "variable 1 listed twice",
    );
    let bad = src.replacen("x4\t# initial guess\n0 1.0", "x4\n4 1.0", 1);
    expect_error(
        &bad,
        ErrorKind::Index,
        None,
        "segment x",
        "variable index 4",
    );
    // A defined variable used before its definition.
    let f = text("features.nl");
    let at = f.find("V4 0 0").unwrap();
    let end = f.find("C0\t#c1").unwrap();
    let moved = format!("{}{}{}", &f[..at], &f[end..], &f[at..end]);
    expect_error(
        &moved,
        ErrorKind::Index,
        None,
        "segment C (constraint 0)",
        "not defined before this use",
    );
}

#[test]
fn absurd_header_counts_are_rejected_before_allocating() {
    let src = text("hs071.nl");
    let t = std::time::Instant::now();
    let bad = src.replacen(" 4 2 1 0 1 ", " 2000000000 2 1 0 1", 1);
    expect_error(
        &bad,
        ErrorKind::TooLarge,
        Some(2),
        "header line 2",
        "2000000000 variables",
    );
    let bad = src.replacen(" 8 4 \t#", " 1999999999 4", 1);
    expect_error(
        &bad,
        ErrorKind::TooLarge,
        Some(8),
        "header line 8",
        "Jacobian nonzeros",
    );
    let bad = src.replacen(" 0 0 0 0 0\t# common", " 0 0 0 0 900000000", 1);
    expect_error(
        &bad,
        ErrorKind::TooLarge,
        Some(10),
        "header line 10",
        "common expressions",
    );
    let bad = src.replacen(" 4 2 1 0 1 ", " 99999999999999999999 2 1", 1);
    expect_error(
        &bad,
        ErrorKind::TooLarge,
        Some(2),
        "header line 2",
        "exceeds",
    );
    // A sumlist claiming a billion arguments.
    let bad = src.replacen("4\t# (n)", "1000000000", 1);
    expect_error(
        &bad,
        ErrorKind::TooLarge,
        None,
        "segment C (constraint 1)",
        "1000000000 arguments",
    );
    assert!(t.elapsed().as_secs_f64() < 1.0);
}

#[test]
fn unsupported_constructs_are_named() {
    let src = text("hs071.nl");
    let bad = src.replacen(" 0 0 0 0 0 \t# discrete", " 0 1 0 0 0", 1);
    expect_error(
        &bad,
        ErrorKind::Unsupported,
        Some(7),
        "header line 7",
        "integer or binary variables",
    );
    let bad = src.replacen(" 2 1 0 0 0 0\t#", " 2 1 1 0 0 0\t#", 1);
    expect_error(
        &bad,
        ErrorKind::Unsupported,
        Some(3),
        "header line 3",
        "complementarity",
    );
    let bad = src.replacen("2 25\t#product", "5 0 3", 1);
    expect_error(
        &bad,
        ErrorKind::Unsupported,
        Some(line_of(&src, "2 25")),
        "segment r (constraint 0)",
        "complementarity",
    );
    let bad = src.replacen("r\t#2 ranges", "F0 0 1 myfunc\nr", 1);
    expect_error(
        &bad,
        ErrorKind::Unsupported,
        Some(line_of(&src, "r\t")),
        "segment F",
        "imported",
    );
    let bad = src.replacen("o54\t# sumlist", "o22", 1);
    expect_error(
        &bad,
        ErrorKind::Unsupported,
        None,
        "segment C (constraint 1)",
        "logical operator o22",
    );
    let bad = src.replacen("o54\t# sumlist", "o55", 1);
    expect_error(
        &bad,
        ErrorKind::Unsupported,
        None,
        "segment C (constraint 1)",
        "integer-only operator o55",
    );
    let bad = src.replacen("o54\t# sumlist", "o74", 1);
    expect_error(
        &bad,
        ErrorKind::Unsupported,
        None,
        "segment C (constraint 1)",
        "alldiff",
    );
    let bad = src.replacen("v3\t#x[3]\nC1", "f0 1\nv3\nC1", 1);
    expect_error(
        &bad,
        ErrorKind::Unsupported,
        None,
        "segment C (constraint 0)",
        "imported function",
    );
}

#[test]
fn deep_expressions_neither_overflow_nor_hang() {
    // min -(-(...(x0)...)) nested 50 000 deep: read and evaluated without recursion.
    let depth = 50_000;
    let mut s = String::from(
        "g3 1 1 0\n 1 0 1 0 0\n 0 1\n 0 0\n 0 1 0\n 0 0 0 1\n 0 0 0 0 0\n 0 1\n 0 0\n 0 0 0 0 0\nO0 0\n",
    );
    s.push_str(&"o16\no44\n".repeat(depth / 2));
    s.push_str("v0\nb\n0 -1 1\nG0 1\n0 0\n");
    let nl = parse_nl(s.as_bytes(), "deep.nl").unwrap();
    let nlp = AmplNlp::new(&nl, None).unwrap();
    assert!(nlp.objective(&[0.0]).unwrap().is_finite());
    // Deeper than the limit: a clear error.
    let mut s2 = s.replace(&"o16\no44\n".repeat(depth / 2), &"o16\n".repeat(200_000));
    s2.push('\n');
    let e = parse_nl(s2.as_bytes(), "deep.nl").unwrap_err();
    assert_eq!(e.kind, ErrorKind::TooLarge, "{e}");
    assert!(e.message.contains("nested deeper"), "{e}");
}

#[test]
fn deep_binary_nesting_evaluates() {
    // x0 + (x0 + (x0 + ...)): the evaluation stack grows with the nesting (70 001 values).
    let depth = 70_000;
    let mut s = String::from(
        "g3 1 1 0\n 1 0 1 0 0\n 0 1\n 0 0\n 0 1 0\n 0 0 0 1\n 0 0 0 0 0\n 0 1\n 0 0\n 0 0 0 0 0\nO0 0\no2\nv0\n",
    );
    s.push_str(&"o0\nv0\n".repeat(depth));
    s.push_str("v0\nb\n0 -1 1\nG0 1\n0 0\n");
    let nl = parse_nl(s.as_bytes(), "deep.nl").unwrap();
    let nlp = AmplNlp::new(&nl, None).unwrap();
    // x0 · (depth + 1) x0 at x0 = 0.5.
    let f = nlp.objective(&[0.5]).unwrap();
    assert!((f - 0.25 * (depth + 1) as f64).abs() < 1e-6, "{f}");
    let mut g = [0.0];
    nlp.gradient(&[0.5], &mut g).unwrap();
    assert!((g[0] - (depth + 1) as f64).abs() < 1e-6, "{}", g[0]);
}

#[test]
fn comments_and_blank_space_are_accepted() {
    let src = text("hs071.nl")
        .replace('\t', "   ")
        .replace("\n", "  \r\n");
    let nl = parse_nl(src.as_bytes(), "crlf.nl").unwrap();
    assert_eq!(nl.header.n_var, 4);
}
