//! Fuzz target: any bytes given to the `.nl` reader either parse or return an error — no
//! panic, no hang, no unbounded allocation; a problem that parses is set up and evaluated.
//!
//! `cargo +nightly fuzz run nl_reader fuzz/corpus/nl_reader` (seed the corpus with
//! `tests/data/ampl/*.nl`).

#![no_main]

use libfuzzer_sys::fuzz_target;
use stride::ampl::{AmplNlp, parse_nl};
use stride::nlp::Nlp;

fuzz_target!(|data: &[u8]| {
    let Ok(nl) = parse_nl(data, "fuzz.nl") else {
        return;
    };
    let Ok(nlp) = AmplNlp::new(&nl, None) else {
        return;
    };
    let info = nlp.info();
    let (n, m) = (info.n(), info.m());
    let x = info.start.clone();
    let _ = nlp.objective(&x);
    let mut g = vec![0.0; n];
    let _ = nlp.gradient(&x, &mut g);
    let mut c = vec![0.0; m];
    let _ = nlp.constraints(&x, &mut c);
    let mut j = vec![0.0; nlp.jacobian_pattern().nnz()];
    let _ = nlp.jacobian(&x, &mut j);
    let mut h = vec![0.0; nlp.hessian_pattern().nnz()];
    let _ = nlp.hessian(&x, 1.0, &vec![1.0; m], &mut h);
});
