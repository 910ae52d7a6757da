//! The AMPL solver interface: `.nl` in, `.sol` out, so that AMPL, Pyomo and JuMP (through
//! AmplNLWriter) call stride as they call IPOPT.
//!
//! * [`header`] and [`reader`]: the `.nl` format (text `g` and binary `b`; D. M. Gay,
//!   "Writing .nl Files"), every count checked, errors naming file, line or byte offset and
//!   segment ([`NlError`]);
//! * [`expr`]: the ASL opcode table, expression graphs read without recursion, compiled to
//!   tapes evaluated over any [`Scalar`](crate::ad::Scalar);
//! * [`problem`]: the problem as an [`Nlp`](crate::nlp::Nlp), each term of a top-level sum
//!   an element differentiated with duals sized to its own variables;
//! * in `stride::ampl`, next to the solver: `sol`, the `.sol` writer with IPOPT's
//!   `solve_result_num` codes, and `options` and `driver`: `stride stub -AMPL`,
//!   `stride_options`, `key=value`.
//!
//! ```
//! use stride::ampl::{AmplNlp, parse_nl};
//! use stride::nlp::Nlp;
//! // min (x0 - 1)^2 + (x1 - 2)^2  s.t.  x0 + x1 <= 2   (text .nl written by hand)
//! let nl = "g3 1 1 0\n 2 1 1 0 0\n 0 1\n 0 0\n 0 2 0\n 0 0 0 1\n 0 0 0 0 0\n 2 2\n 0 0\n 0 0 0 0 0\n\
//!           C0\nn0\nO0 0\no0\no5\no0\nv0\nn-1\nn2\no5\no0\nv1\nn-2\nn2\n\
//!           r\n1 2\nb\n3\n3\nk1\n1\nJ0 2\n0 1\n1 1\nG0 2\n0 0\n1 0\n";
//! let file = parse_nl(nl.as_bytes(), "example.nl").unwrap();
//! let nlp = AmplNlp::new(&file, None).unwrap();
//! assert_eq!(nlp.objective(&[1.0, 2.0]).unwrap(), 0.0);
//! ```

mod error;
pub mod expr;
pub mod header;
pub mod problem;
pub mod reader;
mod source;

pub use error::{ErrorKind, Location, NlError};
pub use header::Header;
pub use problem::AmplNlp;
pub use reader::{NlFile, parse_nl, read_nl, text_to_binary};
