//! Numbers as IPOPT prints them: C's `%.Ne`, a signed exponent of at least two digits
//! (`1.0128425e+00`, `4.14e-07`), so that scripts that parse IPOPT's log parse stride's; and
//! parameter values in messages, exactly but readably.

/// `v` in C's `%.{digits}e` form.
pub fn sci(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let rust = format!("{v:.digits$e}");
    let (mantissa, exponent) = rust.split_once('e').expect("{:e} has an exponent");
    let e: i32 = exponent.parse().expect("{:e} exponent is an integer");
    let sign = if e < 0 { '-' } else { '+' };
    format!("{mantissa}e{sign}{:02}", e.abs())
}

/// `v` exactly (the shortest decimal that reads back to it), in exponent notation outside
/// [10⁻⁴, 10⁶) in magnitude: `0.7`, `1e300`, `2.5e-7` (where `{}` writes 300 digits).
pub fn short(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod tests {
    use super::{sci, short};

    #[test]
    fn short_is_exact_and_readable() {
        assert_eq!(short(0.7), "0.7");
        assert_eq!(short(1e300), "1e300");
        assert_eq!(short(-2.5e-7), "-2.5e-7");
        assert_eq!(short(0.0), "0");
        assert_eq!(short(123456.0), "123456");
        assert_eq!(short(1e6), "1e6");
    }

    #[test]
    fn formats_as_c_printf() {
        assert_eq!(sci(1.0128425, 7), "1.0128425e+00");
        assert_eq!(sci(4.14, 2), "4.14e+00");
        assert_eq!(sci(-3.3e-8, 2), "-3.30e-08");
        assert_eq!(sci(0.0, 2), "0.00e+00");
        assert_eq!(sci(1.5e120, 3), "1.500e+120");
        assert_eq!(sci(f64::NAN, 2), "NaN");
    }
}
