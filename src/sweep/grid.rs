//! The cases of a sweep: the product of legs, ratios, speeds, steps and costs in a fixed
//! order, and the deterministic slice of it one shard runs.

use crate::gait::{CostKind, GaitError, GaitProblem, Leg, LegKind};
use crate::solve::format::short;

/// What a sweep solves: every combination of the lists, at one N and L_min.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// Leg geometries.
    pub legs: Vec<LegKind>,
    /// Leg ratios r.
    pub ratios: Vec<f64>,
    /// Speeds V.
    pub speeds: Vec<f64>,
    /// Step lengths D.
    pub steps: Vec<f64>,
    /// Costs.
    pub costs: Vec<CostKind>,
    /// Force intervals N.
    pub nodes: usize,
    /// Minimum leg length L_min.
    pub lmin: f64,
}

/// One case: its position in the product and its problem.
#[derive(Debug, Clone)]
pub struct Case {
    /// Position in the product order (leg, ratio, speed, step, cost; the last varies fastest).
    pub index: usize,
    /// The problem.
    pub problem: GaitProblem,
}

impl SweepSpec {
    /// Number of cases.
    pub fn len(&self) -> usize {
        self.legs.len()
            * self.ratios.len()
            * self.speeds.len()
            * self.steps.len()
            * self.costs.len()
    }

    /// Whether the product is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every case in product order, each problem validated (the error names the case).
    pub fn cases(&self) -> Result<Vec<Case>, GaitError> {
        let mut cases = Vec::with_capacity(self.len());
        for &kind in &self.legs {
            for &ratio in &self.ratios {
                let leg = Leg::new(kind, ratio).map_err(|e| {
                    GaitError::from(e).context(format!("leg {} at r = {ratio}", kind.name()))
                })?;
                for &speed in &self.speeds {
                    for &step in &self.steps {
                        for &cost in &self.costs {
                            let mut problem = GaitProblem::paper(leg, cost);
                            problem.speed = speed;
                            problem.step = step;
                            problem.nodes = self.nodes;
                            problem.lmin = self.lmin;
                            problem.validate().map_err(|e| {
                                e.context(format!(
                                    "case {} (leg {}, r = {}, V = {}, D = {}, {})",
                                    cases.len(),
                                    kind.name(),
                                    short(ratio),
                                    short(speed),
                                    short(step),
                                    cost.name(),
                                ))
                            })?;
                            cases.push(Case {
                                index: cases.len(),
                                problem,
                            });
                        }
                    }
                }
            }
        }
        Ok(cases)
    }
}

/// Shard k of n (`--shard K/N`, 1-based on the command line): the cases whose index is
/// k − 1 modulo n, so shards are disjoint, cover the product, and do not depend on timing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based shard number.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether case `index` belongs to this shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.count == self.index
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("'{s}' is not K/N with 1 ≤ K ≤ N (e.g. 2/8)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard {
            index: k - 1,
            count: n,
        })
    }
}

/// A list of numbers, comma-separated, each item a number or a range `start:stop:step` (stop
/// included when the grid reaches it; range points rounded to 12 decimals so 0.3:1.0:0.1 gives
/// 0.7, not 0.7000000000000001). `0.3:0.5:0.1,0.8` is 0.3, 0.4, 0.5, 0.8.
pub fn parse_grid(text: &str) -> Result<Vec<f64>, String> {
    let mut values = Vec::new();
    for item in text.split(',') {
        if item.contains(':') {
            values.extend(parse_range(item)?);
        } else {
            values.push(parse_number(item)?);
        }
    }
    Ok(values)
}

fn parse_number(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("'{}' is not a finite number", text.trim()))
}

fn parse_range(text: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = text.split(':').collect();
    let [start, stop, step] = parts.as_slice() else {
        return Err(format!("'{text}' is not a range start:stop:step"));
    };
    let (a, b, h) = (
        parse_number(start)?,
        parse_number(stop)?,
        parse_number(step)?,
    );
    if h <= 0.0 || b < a {
        return Err(format!(
            "range '{text}' needs start ≤ stop and a positive step"
        ));
    }
    let count = ((b - a) / h + 1e-9).floor() as usize + 1;
    if count > 100_000 {
        return Err(format!("range '{text}' has more than 100000 points"));
    }
    Ok((0..count)
        .map(|k| ((a + k as f64 * h) * 1e12).round() / 1e12)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_parse_lists_and_ranges() {
        assert_eq!(parse_grid("1,2,4").unwrap(), vec![1.0, 2.0, 4.0]);
        let v = parse_grid("0.3:1.0:0.1").unwrap();
        assert_eq!(v.len(), 8);
        assert_eq!(v[4], 0.7);
        assert_eq!(v[7], 1.0);
        assert!(parse_grid("1,x").unwrap_err().contains("'x'"));
        assert!(parse_grid("1:0:0.1").is_err());
        assert!(parse_grid("0:1:0").is_err());
        assert!(parse_grid("0:1").is_err());
        assert_eq!(
            parse_grid("0.3:0.5:0.1,0.8").unwrap(),
            vec![0.3, 0.4, 0.5, 0.8]
        );
    }

    #[test]
    fn shards_partition_the_cases() {
        let shards: Vec<Shard> = (1..=3).map(|k| format!("{k}/3").parse().unwrap()).collect();
        for i in 0..10 {
            assert_eq!(shards.iter().filter(|s| s.contains(i)).count(), 1);
        }
        assert!("0/3".parse::<Shard>().is_err());
        assert!("4/3".parse::<Shard>().is_err());
        assert!("1-3".parse::<Shard>().is_err());
    }
}
