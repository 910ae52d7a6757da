//! `#[derive(Variables)]`: layouts, bounds, pack/unpack for f64 and duals, and every error path.

use nalgebra::SVector;
use num_dual::{DualSVec64, gradient};
use stride::ad::Scalar;
use stride::variables::{FieldSpec, Shape};
use stride::{Layout, LayoutError, Variables};

const CORNERS: usize = 3;
const MAX_SPEED: f64 = 4.5;

/// One step of a gait: the example struct of the issue.
#[derive(Variables, Debug, Clone, PartialEq)]
struct Gait<D> {
    x0: D,
    #[var(lower = -f64::INFINITY, upper = MAX_SPEED)]
    y0: D,
    #[var(lower = 0.0, upper = 3.0, start = 1.0)]
    force: Vec<D>,
    #[var(lower = -1, upper = 2.5)]
    corners: [D; CORNERS],
}

/// A plain f64 struct: implements `Variables<f64>` only.
#[derive(Variables, Debug, PartialEq)]
struct Params {
    #[var(lower = 1.0, upper = 10.0)]
    mass: f64,
    drag: Vec<f64>,
    r#type: [f64; 1 + 1],
    #[var(start = -0.5)]
    tail: Vec<f64>,
}

/// A const generic parameter next to the scalar.
#[derive(Variables, Debug, PartialEq)]
struct Knots<D: Scalar, const K: usize> {
    #[var(lower = f64::MIN_POSITIVE, upper = 1e3)]
    values: [D; K],
}

fn gait(force: Vec<f64>) -> Gait<f64> {
    Gait {
        x0: 0.3,
        y0: 0.9,
        force,
        corners: [0.4, -0.7, 1.1],
    }
}

fn layout() -> Layout {
    Gait::<f64>::layout_for(&[4]).unwrap()
}

/// x0² + x0·y0 + Σ (k+1)·F_k² + sin(c0)·c1 + exp(c2)
fn energy<D: Scalar>(v: &Gait<D>) -> D {
    let mut e = v.x0 * v.x0 + v.x0 * v.y0;
    for (k, f) in v.force.iter().enumerate() {
        e += *f * *f * (k as f64 + 1.0);
    }
    e + v.corners[0].sin() * v.corners[1] + v.corners[2].exp()
}

fn energy_gradient(v: &Gait<f64>) -> Vec<f64> {
    let [c0, c1, c2] = v.corners;
    let mut g = vec![2.0 * v.x0 + v.y0, v.x0];
    g.extend(
        v.force
            .iter()
            .enumerate()
            .map(|(k, f)| 2.0 * (k as f64 + 1.0) * f),
    );
    g.extend([c0.cos() * c1, c0.sin(), c2.exp()]);
    g
}

#[test]
fn layout_has_lengths_offsets_and_names() {
    let layout = layout();
    assert_eq!(layout.struct_name(), "Gait");
    assert_eq!(layout.len(), 9);
    assert!(!layout.is_empty());
    let offsets: Vec<_> = layout
        .fields()
        .iter()
        .map(|f| (f.name, f.offset, f.len))
        .collect();
    assert_eq!(
        offsets,
        [
            ("x0", 0, 1),
            ("y0", 1, 1),
            ("force", 2, 4),
            ("corners", 6, 3)
        ]
    );
    let force = layout.field("force").unwrap();
    assert_eq!(force.shape, Shape::Vec);
    assert_eq!(force.range(), 2..6);
    assert_eq!(layout.field("corners").unwrap().shape, Shape::Array(3));
    assert!(layout.field("nope").is_none());
    assert_eq!(layout.name(5), "force[3]");
    assert_eq!(layout.name(0), "x0");
    assert_eq!(
        layout.names(),
        [
            "x0",
            "y0",
            "force[0]",
            "force[1]",
            "force[2]",
            "force[3]",
            "corners[0]",
            "corners[1]",
            "corners[2]"
        ]
    );
    assert_eq!(
        layout.locate(7).map(|(f, k)| (f.name, k)),
        Some(("corners", 1))
    );
    assert!(layout.locate(9).is_none());
}

#[test]
#[should_panic(expected = "Gait: flat index 9 out of range (length 9)")]
fn name_out_of_range_panics_like_indexing() {
    layout().name(9);
}

#[test]
fn bounds_and_start_come_from_attributes() {
    let layout = layout();
    let inf = f64::INFINITY;
    assert_eq!(
        layout.lower_bounds(),
        [-inf, -inf, 0.0, 0.0, 0.0, 0.0, -1.0, -1.0, -1.0]
    );
    assert_eq!(
        layout.upper_bounds(),
        [inf, MAX_SPEED, 3.0, 3.0, 3.0, 3.0, 2.5, 2.5, 2.5]
    );
    assert_eq!(
        layout.start(),
        [0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    );
}

#[test]
fn instance_layout_follows_its_vec_lengths() {
    let g = gait(vec![1.0, 2.0]);
    assert_eq!(g.vec_lengths(), [2]);
    assert_eq!(g.flat_len(), 7);
    assert_eq!(g.layout(), Gait::<f64>::layout_for(&[2]).unwrap());
}

#[test]
fn f64_struct_with_default_start_clamped_into_bounds() {
    let layout = Params::layout_for(&[2, 1]).unwrap();
    assert_eq!(
        layout.names(),
        [
            "mass", "drag[0]", "drag[1]", "type[0]", "type[1]", "tail[0]"
        ]
    );
    assert_eq!(layout.start(), [1.0, 0.0, 0.0, 0.0, 0.0, -0.5]);
    let x = [2.0, 0.1, 0.2, 3.0, 4.0, 5.0];
    let p = Params::unpack(&layout, &x).unwrap();
    assert_eq!(p.r#type, [3.0, 4.0]);
    assert_eq!(p.tail, [5.0]);
    assert_eq!(p.to_vec(), x);
}

#[test]
fn const_generic_struct_and_constant_expression_bounds() {
    let layout = Knots::<f64, 2>::layout_for(&[]).unwrap();
    assert_eq!(layout.lower_bounds(), [f64::MIN_POSITIVE; 2]);
    assert_eq!(layout.start(), [f64::MIN_POSITIVE; 2]);
    let k = Knots::<f64, 2>::unpack(&layout, &[1.0, 2.0]).unwrap();
    assert_eq!(k.values, [1.0, 2.0]);
}

#[test]
fn pack_unpack_round_trip_f64() {
    let g = gait(vec![0.5, 1.5, 2.5, 0.1]);
    let layout = g.layout();
    let mut flat = vec![0.0; layout.len()];
    g.pack(&mut flat).unwrap();
    assert_eq!(flat, [0.3, 0.9, 0.5, 1.5, 2.5, 0.1, 0.4, -0.7, 1.1]);
    assert_eq!(g.to_vec(), flat);
    assert_eq!(Gait::unpack(&layout, &flat).unwrap(), g);
}

#[test]
fn pack_unpack_round_trip_dual() {
    let g = gait(vec![0.5, 1.5]);
    let layout = g.layout();
    let lift = |k: usize, v: f64| {
        let mut d = DualSVec64::<3>::from_re(v);
        d.eps = num_dual::Derivative::derivative_generic(
            nalgebra::Const::<3>,
            nalgebra::Const::<1>,
            k % 3,
        );
        d
    };
    let x: Vec<DualSVec64<3>> = g
        .to_vec()
        .into_iter()
        .enumerate()
        .map(|(k, v)| lift(k, v))
        .collect();
    let dual = Gait::unpack(&layout, &x).unwrap();
    assert_eq!(dual.force[1], x[3]);
    assert_eq!(dual.corners[2], x[6]);
    let mut back = vec![DualSVec64::<3>::from_re(0.0); layout.len()];
    dual.pack(&mut back).unwrap();
    assert_eq!(back, x);
    assert_eq!(dual.to_vec(), x);
}

#[test]
fn gradient_through_unpack_matches_closed_form() {
    let g = gait(vec![0.5, 1.5, 2.5, 0.1]);
    let layout = g.layout();
    let x = SVector::<f64, 9>::from_column_slice(&g.to_vec());
    let (value, grad) = gradient(
        |v: SVector<DualSVec64<9>, 9>| match Gait::unpack(&layout, v.as_slice()) {
            Ok(vars) => energy(&vars),
            Err(e) => panic!("{e}"),
        },
        &x,
    );
    assert!((value - energy(&g)).abs() <= 1e-13 * energy(&g).abs());
    for (i, (ad, exact)) in grad.iter().zip(energy_gradient(&g)).enumerate() {
        let rel = (ad - exact).abs() / exact.abs().max(1.0);
        assert!(rel <= 1e-13, "{}: AD {ad} vs exact {exact}", layout.name(i));
    }
}

fn message(e: LayoutError) -> String {
    e.to_string()
}

#[test]
fn wrong_vec_length_count_names_the_vec_fields() {
    let e = Gait::<f64>::layout_for(&[1, 2]).unwrap_err();
    assert!(matches!(
        e,
        LayoutError::VecCount {
            expected: 1,
            got: 2,
            ..
        }
    ));
    assert_eq!(
        message(e),
        "Gait: expected 1 Vec length(s) (for fields `force`), got 2"
    );
    let e = Params::layout_for(&[]).unwrap_err();
    assert_eq!(
        message(e),
        "Params: expected 2 Vec length(s) (for fields `drag`, `tail`), got 0"
    );
}

#[test]
fn short_slice_names_the_field_it_ends_in() {
    let layout = layout();
    let e = Gait::<f64>::unpack(&layout, &[0.0; 4]).unwrap_err();
    assert!(matches!(
        e,
        LayoutError::Length {
            expected: 9,
            got: 4,
            ..
        }
    ));
    assert_eq!(
        message(e),
        "Gait: flat vector has length 4, expected 9: it ends inside field `force` (entries 2..6) \
         before entry force[2]"
    );
    let mut out = [0.0; 8];
    let e = gait(vec![0.0; 4]).pack(&mut out).unwrap_err();
    assert!(message(e).contains("field `corners` (entries 6..9) before entry corners[2]"));
}

#[test]
fn long_slice_names_the_last_field() {
    let e = Gait::<f64>::unpack(&layout(), &[0.0; 11]).unwrap_err();
    assert_eq!(
        message(e),
        "Gait: flat vector has length 11, expected 9: 2 entries remain after the last field `corners`"
    );
    let mut out = [0.0; 10];
    let e = gait(vec![0.0; 4]).pack(&mut out).unwrap_err();
    assert!(message(e).contains("1 entry remains after the last field `corners`"));
}

#[test]
fn layout_of_another_struct_or_shape_is_rejected() {
    let params = Params::layout_for(&[1, 1]).unwrap();
    let e = Gait::<f64>::unpack(&params, &[0.0; 5]).unwrap_err();
    assert!(matches!(e, LayoutError::Mismatch { .. }));
    assert_eq!(
        message(e),
        "Gait: layout does not describe this struct: the layout was made for `Params`"
    );
    let three = Knots::<f64, 3>::layout_for(&[]).unwrap();
    let e = Knots::<f64, 2>::unpack(&three, &[1.0; 3]).unwrap_err();
    assert_eq!(
        message(e),
        "Knots: layout does not describe this struct: layout field `values` (array of 3, 3 \
         entries) does not match declared field `values` (array of 2)"
    );
}

static BAD: [FieldSpec; 2] = [
    FieldSpec {
        name: "ok",
        shape: Shape::Scalar,
        lower: 0.0,
        upper: 1.0,
        start: 0.5,
    },
    FieldSpec {
        name: "speed",
        shape: Shape::Array(2),
        lower: 2.0,
        upper: 1.0,
        start: 1.5,
    },
];

#[test]
fn hand_written_specs_with_bad_bounds_are_rejected() {
    let e = Layout::new("Manual", &BAD, &[]).unwrap_err();
    assert_eq!(
        message(e),
        "Manual::speed: bounds must satisfy lower <= start <= upper with a finite start \
         (lower 2, start 1.5, upper 1)"
    );
    assert!(Layout::new("Manual", &BAD[..1], &[]).is_ok());
}

#[test]
fn empty_vec_and_display() {
    let layout = Gait::<f64>::layout_for(&[0]).unwrap();
    assert_eq!(layout.len(), 5);
    assert_eq!(layout.field("force").unwrap().len, 0);
    let g = Gait::unpack(&layout, &[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
    assert!(g.force.is_empty());
    let table = layout.to_string();
    assert!(table.starts_with("Gait (5 variables)\n"), "{table}");
    assert!(table.contains("force"), "{table}");
}
