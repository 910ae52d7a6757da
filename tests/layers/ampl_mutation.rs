//! Deterministic randomised mutation of the `.nl` fixtures (text and binary): whatever the
//! bytes, reading either succeeds or returns an error naming a location — never a panic, a
//! hang or an unbounded allocation — and a problem that reads can be set up and evaluated.
//! (`fuzz/` holds the coverage-guided `cargo fuzz` target of the same property.)

use std::path::PathBuf;
use stride::ampl::{AmplNlp, parse_nl, text_to_binary};
use stride::nlp::Nlp;

/// xorshift64*: a tiny deterministic generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const TOKENS: [&[u8]; 16] = [
    b"o54\n",
    b"n1e308\n",
    b"v99\n",
    b"-",
    b"\n",
    b"#",
    b"999999999",
    b"0",
    b"o35\n",
    b"o64\n3\n",
    b"V4 1 0\n",
    b"nnan\n",
    b"o16\n",
    b"ninf\n",
    b"\x00",
    b"k0\n",
];

fn mutate(rng: &mut Rng, data: &[u8]) -> Vec<u8> {
    let mut d = data.to_vec();
    for _ in 0..1 + rng.below(4) {
        if d.is_empty() {
            break;
        }
        let at = rng.below(d.len());
        match rng.below(6) {
            0 => d[at] = rng.next() as u8,
            1 => {
                let len = rng.below(16).min(d.len() - at);
                d.drain(at..at + len);
            }
            2 => {
                let t = TOKENS[rng.below(TOKENS.len())];
                d.splice(at..at, t.iter().copied());
            }
            3 => d.truncate(at),
            4 => {
                if d[at].is_ascii_digit() {
                    d[at] = b'0' + rng.below(10) as u8;
                }
            }
            _ => {
                let from = rng.below(d.len());
                let len = rng.below(64).min(d.len() - from);
                let chunk: Vec<u8> = d[from..from + len].to_vec();
                d.splice(at..at, chunk);
            }
        }
    }
    d
}

/// Reads, sets up and evaluates once; panics propagate and fail the test.
fn exercise(data: &[u8]) {
    let Ok(nl) = parse_nl(data, "mutant.nl") else {
        return;
    };
    let Ok(nlp) = AmplNlp::new(&nl, None) else {
        return;
    };
    let info = nlp.info();
    let (n, m) = (info.n(), info.m());
    if n > 100_000 {
        return;
    }
    let x: Vec<f64> = info.start.clone();
    let _ = nlp.objective(&x);
    let mut g = vec![0.0; n];
    let _ = nlp.gradient(&x, &mut g);
    let mut c = vec![0.0; m];
    let _ = nlp.constraints(&x, &mut c);
    let mut j = vec![0.0; nlp.jacobian_pattern().nnz()];
    let _ = nlp.jacobian(&x, &mut j);
    let mut h = vec![0.0; nlp.hessian_pattern().nnz()];
    let _ = nlp.hessian(&x, 1.0, &vec![1.0; m], &mut h);
}

#[test]
fn mutated_files_never_panic() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/ampl");
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut read_ok = 0;
    let mut total = 0;
    for name in ["hs071", "features", "hs080", "hs046", "hs035max"] {
        let text = std::fs::read(dir.join(format!("{name}.nl"))).unwrap();
        let bin = text_to_binary(&text, name).unwrap();
        for base in [&text, &bin] {
            for _ in 0..600 {
                let d = mutate(&mut rng, base);
                let r = std::panic::catch_unwind(|| exercise(&d));
                if r.is_err() {
                    let path = std::env::temp_dir().join("stride-ampl-panic.nl");
                    std::fs::write(&path, &d).unwrap();
                    panic!("panic on a mutant of {name}, saved to {}", path.display());
                }
                if parse_nl(&d, "m").is_ok() {
                    read_ok += 1;
                }
                total += 1;
            }
        }
    }
    // The mutations must exercise both outcomes.
    assert!(read_ok > 50 && read_ok < total, "{read_ok} of {total} read");
}
