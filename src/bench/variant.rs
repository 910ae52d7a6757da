//! Solver variants: a short name and the options that make it, by IPOPT's names plus two of
//! the benchmark's own: `derivatives` (how first derivatives are obtained) and, for the gait
//! suite, `transcription`.

use crate::gait::Transcription;
use crate::solve::Settings;

/// How a variant obtains first derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Derivatives {
    /// The problem's own (stride's AD, or the `.nl` file's expression graphs).
    Exact,
    /// Forward differences of the problem's functions (n + 1 values per gradient or Jacobian).
    Forward,
    /// Central differences (2n values per gradient or Jacobian).
    Central,
}

impl Derivatives {
    /// The value of the `derivatives` key.
    pub fn name(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Forward => "forward",
            Self::Central => "central",
        }
    }
}

/// A named set of options.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Short name, as in the tables and profiles.
    pub name: String,
    /// Solver options by IPOPT's names, applied in order.
    pub options: Vec<(String, String)>,
    /// First derivatives.
    pub derivatives: Derivatives,
    /// The gait suite's transcription (the others ignore it).
    pub transcription: Transcription,
}

/// The built-in presets: name and `key=value,...`.
pub const PRESETS: &[(&str, &str)] = &[
    ("ipm", ""),
    ("ipm-lbfgs", "hessian_approximation=limited-memory"),
    ("ipm-adaptive", "mu_strategy=adaptive"),
    ("ipm-dense", "linear_solver=dense"),
    (
        "ipm-fd-forward",
        "derivatives=forward,hessian_approximation=limited-memory",
    ),
    (
        "ipm-fd-central",
        "derivatives=central,hessian_approximation=limited-memory",
    ),
    ("ipm-single", "transcription=single"),
    ("sqp", "algorithm=sqp"),
    ("sqp-bfgs", "algorithm=sqp,hessian_approximation=bfgs"),
    (
        "sqp-lbfgs",
        "algorithm=sqp,hessian_approximation=limited-memory",
    ),
    (
        "sqp-fd-central",
        "algorithm=sqp,derivatives=central,hessian_approximation=bfgs",
    ),
    ("sqp-single", "algorithm=sqp,transcription=single"),
];

impl Variant {
    /// A preset by name, or a free-form `name:key=value,key=value`.
    pub fn parse(spec: &str) -> Result<Self, String> {
        let (name, options) = match spec.split_once(':') {
            Some((name, options)) => (name, options),
            None => match PRESETS.iter().find(|(n, _)| *n == spec) {
                Some(&(name, options)) => (name, options),
                None => {
                    let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
                    return Err(format!(
                        "unknown variant '{spec}': a preset ({}) or name:key=value,...",
                        names.join(", ")
                    ));
                }
            },
        };
        if name.is_empty() || name.contains([',', '"', '\n']) {
            return Err(format!(
                "variant '{spec}': the name must be non-empty, without , or \""
            ));
        }
        Self::from_options(name, options).map_err(|e| format!("variant '{name}': {e}"))
    }

    fn from_options(name: &str, options: &str) -> Result<Self, String> {
        let mut variant = Variant {
            name: name.to_string(),
            options: Vec::new(),
            derivatives: Derivatives::Exact,
            transcription: Transcription::Multiple,
        };
        for pair in options.split(',').filter(|p| !p.trim().is_empty()) {
            let (key, value) = pair
                .split_once('=')
                .ok_or_else(|| format!("'{pair}' is not key=value"))?;
            let (key, value) = (key.trim(), value.trim());
            match key {
                "derivatives" => {
                    variant.derivatives = match value {
                        "exact" => Derivatives::Exact,
                        "forward" => Derivatives::Forward,
                        "central" => Derivatives::Central,
                        other => {
                            return Err(format!(
                                "derivatives={other}: expected exact, forward or central"
                            ));
                        }
                    }
                }
                "transcription" => variant.transcription = value.parse()?,
                _ => variant.options.push((key.to_string(), value.to_string())),
            }
        }
        variant.settings(&Settings::default())?;
        Ok(variant)
    }

    /// `base` with this variant's options applied and validated. Finite differences give no
    /// Hessian, so they need a quasi-Newton one.
    pub fn settings(&self, base: &Settings) -> Result<Settings, String> {
        let mut settings = base.clone();
        for (key, value) in &self.options {
            settings.set(key, value).map_err(|e| e.to_string())?;
        }
        settings.validate().map_err(|e| e.to_string())?;
        let exact_hessian = settings.get("hessian_approximation").as_deref() == Some("exact");
        if self.derivatives != Derivatives::Exact && exact_hessian {
            return Err(format!(
                "derivatives={} gives no Hessian: add hessian_approximation=limited-memory \
                 (or bfgs with algorithm=sqp)",
                self.derivatives.name()
            ));
        }
        Ok(settings)
    }

    /// `key=value,...` of everything that defines the variant.
    pub fn describe(&self) -> String {
        let mut parts: Vec<String> = self
            .options
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        if self.derivatives != Derivatives::Exact {
            parts.push(format!("derivatives={}", self.derivatives.name()));
        }
        if self.transcription != Transcription::Multiple {
            parts.push("transcription=single".into());
        }
        if parts.is_empty() {
            "defaults".into()
        } else {
            parts.join(",")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid() {
        for (name, _) in PRESETS {
            let v = Variant::parse(name).unwrap();
            assert_eq!(v.name, *name);
        }
    }

    #[test]
    fn free_form_variants_are_parsed_and_bad_ones_name_the_fault() {
        let v = Variant::parse(
            "mine:mu_strategy=adaptive,derivatives=forward,hessian_approximation=limited-memory",
        )
        .unwrap();
        assert_eq!(v.derivatives, Derivatives::Forward);
        assert_eq!(v.options.len(), 2);
        let e = Variant::parse("x:derivatives=central").unwrap_err();
        assert!(e.contains("hessian_approximation"), "{e}");
        let e = Variant::parse("x:no_such_option=1").unwrap_err();
        assert!(e.contains("no_such_option"), "{e}");
        let e = Variant::parse("ipm-typo").unwrap_err();
        assert!(e.contains("ipm-typo") && e.contains("sqp-bfgs"), "{e}");
    }
}
