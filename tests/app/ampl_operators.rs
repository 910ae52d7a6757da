//! Every arithmetic, transcendental, piecewise and logical operator of the `.nl` opcode table
//! that the evaluator supports, one constraint each in a hand-written file: values against
//! closed forms in Rust, first and second derivatives against finite differences.

use stride::ampl::{AmplNlp, parse_nl, text_to_binary};
use stride::nlp::Nlp;
use stride::nlp::{CheckOptions, CheckPoint, check_derivatives};

/// (expression in `.nl` prefix notation over `v0` = x and `v1` = y, its value at (x, y)).
type Case = (&'static str, fn(f64, f64) -> f64);

const CASES: &[Case] = &[
    ("o5\nv0\nv1\n", |x, y| x.powf(y)),
    ("o4\no2\nv1\nn10\nv0\n", |x, y| {
        10.0 * y - x * (10.0 * y / x).trunc()
    }),
    ("o6\nv1\nv0\n", |x, y| (y - x).max(0.0)),
    ("o11\n3\nv0\nv1\nn0.5\n", |x, y| x.min(y).min(0.5)),
    ("o12\n2\nv0\nv1\n", |x, y| x.max(y)),
    ("o48\nv1\nv0\n", |x, y| y.atan2(x)),
    // Slopes −1 then 2 with a breakpoint at 0.5, zero at x = 0.
    ("o64\n2\nn-1\nn0.5\nn2\nv0\n", |x, _| {
        if x < 0.5 { -x } else { 2.0 * x - 1.5 }
    }),
    // if (x < y and not x > 1) then x·x else −y
    (
        "o35\no21\no22\nv0\nv1\no34\no29\nv0\nn1\no2\nv0\nv0\no16\nv1\n",
        |x, y| {
            if x < y && x <= 1.0 { x * x } else { -y }
        },
    ),
    // if (x > y or y ≥ 0.5) then sin x else 0
    (
        "o35\no20\no29\nv0\nv1\no28\nv1\nn0.5\no41\nv0\nn0\n",
        |x, y| {
            if x > y || y >= 0.5 { x.sin() } else { 0.0 }
        },
    ),
    // if (x ≠ y and x ≤ y) — that is, x < y — then y² (sqr) else x == y ? 1 : 2
    (
        "o35\no70\n2\no30\nv0\nv1\no23\nv0\nv1\no77\nv1\no35\no24\nv0\nv1\nn1\nn2\n",
        |x, y| {
            if x < y {
                y * y
            } else if x == y {
                1.0
            } else {
                2.0
            }
        },
    ),
    // if (x ≥ y or-list x < 0) then 1 else cos y
    (
        "o35\no71\n2\no28\nv0\nv1\no22\nv0\nn0\nn1\no46\nv1\n",
        |x, y| {
            if x >= y || x < 0.0 { 1.0 } else { y.cos() }
        },
    ),
    ("o0\no13\no2\nv0\nn7\no14\no2\nv1\nn3\n", |x, y| {
        (7.0 * x).floor() + (3.0 * y).ceil()
    }),
    ("o15\no1\nv0\nv1\n", |x, y| (x - y).abs()),
    ("o2\no37\nv0\no38\nv1\n", |x, y| x.tanh() * y.tan()),
    ("o0\no40\nv0\no45\nv1\n", |x, y| x.sinh() + y.cosh()),
    ("o0\no47\nv0\no50\nv1\n", |x, y| x.atanh() + y.asinh()),
    ("o2\no51\nv0\no53\nv1\n", |x, y| x.asin() * y.acos()),
    ("o52\no0\nn1\no77\nv1\n", |_, y| (1.0 + y * y).acosh()),
    ("o49\no3\nv0\nv1\n", |x, y| (x / y).atan()),
    ("o0\no42\nv0\no43\nv1\n", |x, y| x.log10() + y.ln()),
    ("o39\no2\nv0\nv1\n", |x, y| (x * y).sqrt()),
    ("o76\nv0\nn2.5\n", |x, _| x.powf(2.5)),
    ("o78\nn2\nv0\n", |x, _| 2f64.powf(x)),
    ("o16\no44\no1\nv0\nv1\n", |x, y| -(x - y).exp()),
    ("o54\n3\nv0\nv1\no2\nv0\nv1\n", |x, y| x + y + x * y),
];

/// A `.nl` text file with two free variables, one free constraint per case and a zero
/// objective.
fn operators_nl() -> String {
    let m = CASES.len();
    let mut s = format!(
        "g3 1 1 0\t# operators\n 2 {m} 1 0 0\n {m} 0 0 0 0 0\n 0 0\n 2 0 0\n 0 0 0 1\n \
         0 0 0 0 0\n {nz} 0\n 0 0\n 0 0 0 0 0\n",
        nz = 2 * m
    );
    for (i, (expr, _)) in CASES.iter().enumerate() {
        s += &format!("C{i}\n{expr}");
    }
    s += "O0 0\nn0\nx2\n0 0.3\n1 0.7\nr\n";
    s += &"3\n".repeat(m);
    s += "b\n3\n3\nk1\n";
    s += &format!("{m}\n");
    for i in 0..m {
        s += &format!("J{i} 2\n0 0\n1 0\n");
    }
    s
}

#[test]
fn every_operator_has_its_closed_form_value() {
    let nl = parse_nl(operators_nl().as_bytes(), "operators.nl").unwrap();
    let nlp = AmplNlp::new(&nl, None).unwrap();
    for (x, y) in [(0.3, 0.7), (0.8, 0.6), (0.45, 0.45)] {
        let mut c = vec![0.0; CASES.len()];
        nlp.constraints(&[x, y], &mut c).unwrap();
        for (i, ((expr, f), got)) in CASES.iter().zip(&c).enumerate() {
            let want = f(x, y);
            assert!(
                (got - want).abs() <= 1e-14 * want.abs().max(1.0),
                "constraint {i} at ({x}, {y}): {got} vs {want}\n{expr}"
            );
        }
    }
}

#[test]
fn every_operator_has_derivatives_that_match_finite_differences() {
    let text = operators_nl();
    let binary = text_to_binary(text.as_bytes(), "operators.nl").unwrap();
    for (name, bytes) in [("text", text.into_bytes()), ("binary", binary)] {
        let nl = parse_nl(&bytes, "operators.nl").unwrap();
        let nlp = AmplNlp::new(&nl, None).unwrap();
        for seed in [1, 2, 3] {
            let options = CheckOptions {
                point: CheckPoint::Perturbed { radius: 0.05, seed },
                second_order: true,
                sweep: false,
                ..CheckOptions::default()
            };
            let report = check_derivatives(&nlp, &options).unwrap();
            assert!(
                report.passed(),
                "{name}, seed {seed}: {} flagged, worst {:?}",
                report.flagged,
                report.entries.first()
            );
        }
    }
}
