//! Number formats of SPHC's screen output (C's `%.3e`: mantissa, `e`, sign,
//! at least two exponent digits).

/// C-style `%.{prec}e`, e.g. `fmt_e(1452e-9, 3)` = `1.452e-06`.
pub fn fmt_e(x: f64, prec: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let s = format!("{:.*e}", prec, x);
    match s.split_once('e') {
        Some((mant, exp)) => {
            let (sign, digits) = match exp.strip_prefix('-') {
                Some(d) => ('-', d),
                None => ('+', exp),
            };
            format!("{mant}e{sign}{digits:0>2}")
        }
        None => s,
    }
}

#[cfg(test)]
mod tests {
    use super::fmt_e;
    #[test]
    fn c_style_exponents() {
        assert_eq!(fmt_e(1.452e-6, 3), "1.452e-06");
        assert_eq!(fmt_e(4.149e9, 3), "4.149e+09");
        assert_eq!(fmt_e(0.0, 3), "0.000e+00");
        assert_eq!(fmt_e(-2.5e-120, 2), "-2.50e-120");
    }
}
