//! The log of an AMPL solve sent to the console and to IPOPT's `output_file`, each at its own
//! print level, from one log written at the higher of the two.

use std::io::Write;

/// One destination and its print level.
struct Sink<'a> {
    out: &'a mut dyn Write,
    /// Whether the lines written now reach this destination.
    open: bool,
}

/// Writes to every sink that is open. A sink of level ≥ 5, or of level ≥ 1 under a log below
/// 5 (all summary), takes everything; a sink of level 1–4 under a log of level ≥ 5 takes only the final summary,
/// from its first line ("Number of Iterations") on; a sink of level 0 takes nothing.
pub struct Tee<'a> {
    sinks: Vec<Sink<'a>>,
    /// Sinks waiting for the summary.
    waiting: Vec<usize>,
}

/// The first line of the final summary (see `solve::summary`).
const SUMMARY_START: &[u8] = b"Number of Iterations";

impl<'a> Tee<'a> {
    /// A tee for a log written at `log_level` to the `(writer, level)` destinations.
    pub fn new(log_level: usize, sinks: Vec<(&'a mut dyn Write, usize)>) -> Self {
        let mut waiting = Vec::new();
        let sinks = sinks
            .into_iter()
            .enumerate()
            .map(|(k, (out, level))| {
                let full = level >= 5 || (level >= 1 && log_level < 5);
                if !full && level >= 1 {
                    waiting.push(k);
                }
                Sink { out, open: full }
            })
            .collect();
        Self { sinks, waiting }
    }
}

impl Write for Tee<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if !self.waiting.is_empty() && buf.windows(SUMMARY_START.len()).any(|w| w == SUMMARY_START)
        {
            for k in self.waiting.drain(..) {
                self.sinks[k].open = true;
            }
        }
        for s in self.sinks.iter_mut().filter(|s| s.open) {
            s.out.write_all(buf)?;
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        for s in &mut self.sinks {
            s.out.flush()?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_destination_gets_its_level() {
        let (mut full, mut summary, mut none) = (Vec::new(), Vec::new(), Vec::new());
        {
            let mut tee = Tee::new(5, vec![(&mut full, 5), (&mut summary, 2), (&mut none, 0)]);
            writeln!(tee, "iter 0").unwrap();
            writeln!(tee, "\nNumber of Iterations....: 3").unwrap();
            writeln!(tee, "EXIT: Optimal").unwrap();
        }
        assert_eq!(
            String::from_utf8(full).unwrap(),
            "iter 0\n\nNumber of Iterations....: 3\nEXIT: Optimal\n"
        );
        assert_eq!(
            String::from_utf8(summary).unwrap(),
            "\nNumber of Iterations....: 3\nEXIT: Optimal\n"
        );
        assert!(none.is_empty());
    }
}
