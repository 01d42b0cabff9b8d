//! Inputs written as expressions in `t`: `value = "0.01 * sin(pi * t / 1.2) * (t < 1.2)"`.
//!
//! Parsed and evaluated by the `exmex` crate with its floating-point operators and functions
//! (`sin`, `cos`, `exp`, `sqrt`, `abs`, `min`, `max`, `atan2`, … and the constants `PI`, `E`,
//! `TAU`), to which this module adds `pi` and the comparisons `<`, `<=`, `>`, `>=`, which give
//! 1 or 0 so that a switch is a product (`(t < 1.2)`), and bind more loosely than `+` and `-`.
//!
//! Two rules keep an expression from meaning something else than it reads:
//! - `t` is the only variable: any other name (a typo, `omega`) is an error that names it;
//! - a minus sign directly before a power (`-t^2`) is an error: exmex binds a unary minus
//!   tighter than `^`, so it would compute `(-t)^2`; `-(t^2)` or `0 - t^2` say what is meant.

use exmex::prelude::*;
use exmex::{BinOp, FloatOpsFactory, MakeOperators, Operator};

/// exmex's floating-point operators with `pi` and the comparisons added.
#[derive(Clone, Debug)]
struct Operators;

/// Below `+` (priority 0 in exmex): `t + 1 < 2` compares `t + 1` with 2.
const COMPARISON_PRIORITY: i64 = -1;

impl MakeOperators<f64> for Operators {
    fn make<'a>() -> Vec<Operator<'a, f64>> {
        let mut ops = FloatOpsFactory::<f64>::make();
        let compare = |repr: &'a str, apply: fn(f64, f64) -> f64| {
            Operator::make_bin(repr, BinOp { apply, prio: COMPARISON_PRIORITY, is_commutative: false })
        };
        ops.push(compare("<=", |a, b| f64::from(u8::from(a <= b))));
        ops.push(compare(">=", |a, b| f64::from(u8::from(a >= b))));
        ops.push(compare("<", |a, b| f64::from(u8::from(a < b))));
        ops.push(compare(">", |a, b| f64::from(u8::from(a > b))));
        ops.push(Operator::make_constant("pi", std::f64::consts::PI));
        ops
    }
}

/// A parsed expression in `t`; compares equal by its text, and shows as its text (exmex's
/// own form holds its operators' function pointers, which differ from process to process).
#[derive(Clone)]
pub struct Expression {
    text: String,
    /// Boxed: exmex keeps its operators inline (about 20 kB).
    parsed: Box<FlatEx<f64, Operators>>,
    /// Whether `t` occurs (exmex lists the variables in use; a constant has none).
    uses_t: bool,
}

impl std::fmt::Debug for Expression {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Expression").field(&self.text).finish()
    }
}

impl PartialEq for Expression {
    fn eq(&self, other: &Self) -> bool {
        self.text == other.text
    }
}

impl Expression {
    /// Parses `text`; the error says what is wrong in words a scene author can act on.
    pub fn parse(text: &str) -> Result<Self, String> {
        if let Some(at) = minus_before_power(text) {
            return Err(format!(
                "a minus sign right before a power (at character {at}) would be applied first, (-x)^2; \
                 write -(x^2) or 0 - x^2"
            ));
        }
        let parsed = FlatEx::<f64, Operators>::parse(&plain_numbers(text))
            .map_err(|e| format!("cannot parse \"{text}\": {e}"))?;
        let names = parsed.var_names();
        if let Some(other) = names.iter().find(|n| n.as_str() != "t") {
            return Err(format!(
                "unknown name \"{other}\" in \"{text}\": an expression may use t (s), pi and the functions \
                 sin, cos, tan, exp, ln, sqrt, abs, min, max, atan2, floor, ceil, ..."
            ));
        }
        let uses_t = !names.is_empty();
        let e = Self { text: text.to_string(), parsed: Box::new(parsed), uses_t };
        match e.value(0.0) {
            v if v.is_finite() => Ok(e),
            v => Err(format!("\"{text}\" is {v} at t = 0")),
        }
    }

    /// The text as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The value at `t` (NaN where the expression is undefined, say `sqrt(t - 1)` before 1 s).
    pub fn value(&self, t: f64) -> f64 {
        let args: &[f64] = if self.uses_t { &[t] } else { &[] };
        self.parsed.eval(args).unwrap_or(f64::NAN)
    }
}

/// `text` with every number in exponent form (`1e-2`, `2.5E3`) written out in decimals, which
/// exmex's literals do not include (it read `1e-2` as `1e` minus 2, and failed on the count of
/// its operators).
fn plain_numbers(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let starts_number = (chars[i].is_ascii_digit()
            || (chars[i] == '.' && chars.get(i + 1).is_some_and(char::is_ascii_digit)))
            && !(i > 0 && (chars[i - 1].is_ascii_alphanumeric() || chars[i - 1] == '_'));
        if !starts_number {
            out.push(chars[i]);
            i += 1;
            continue;
        }
        let mut j = i;
        while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '.') {
            j += 1;
        }
        let mut k = j;
        if k < chars.len() && matches!(chars[k], 'e' | 'E') {
            k += 1;
            if k < chars.len() && matches!(chars[k], '+' | '-') {
                k += 1;
            }
        }
        let digits = k;
        while k < chars.len() && chars[k].is_ascii_digit() {
            k += 1;
        }
        let token: String = chars[i..k].iter().collect();
        match token.parse::<f64>() {
            Ok(v) if k > digits => {
                out.push_str(&format!("{v}"));
                i = k;
            }
            _ => {
                out.extend(&chars[i..j]);
                i = j;
            }
        }
    }
    out
}

/// The character index of a unary minus followed by an operand and then `^`, if any: `-t^2`,
/// `2 * -x^3`, `(-1.5^2)`; not `a - t^2` (binary) nor `-(t^2)`.
fn minus_before_power(text: &str) -> Option<usize> {
    let chars: Vec<char> = text.chars().collect();
    let mut previous: Option<char> = None; // last non-blank character before the current one
    for (i, &c) in chars.iter().enumerate() {
        if c == '-' && previous.is_none_or(|p| "(*/+-^,<>=".contains(p)) {
            let mut k = i + 1;
            while k < chars.len() && chars[k].is_whitespace() {
                k += 1;
            }
            let start = k;
            while k < chars.len() && (chars[k].is_alphanumeric() || chars[k] == '.' || chars[k] == '_') {
                k += 1;
            }
            while k < chars.len() && chars[k].is_whitespace() {
                k += 1;
            }
            if k > start && chars.get(k) == Some(&'^') {
                return Some(i);
            }
        }
        if !c.is_whitespace() {
            previous = Some(c);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(text: &str, t: f64) -> f64 {
        Expression::parse(text).unwrap_or_else(|e| panic!("{e}")).value(t)
    }

    #[test]
    fn numbers_in_exponent_form_are_numbers() {
        assert_eq!(at("1e-2", 0.0), 0.01);
        assert_eq!(at("2.5E3 * t", 2.0), 5000.0);
        assert_eq!(at("1e+2 - 3e2 + .5e1", 0.0), -195.0);
        assert_eq!(at("exp(1e-3 * t)", 1000.0), std::f64::consts::E);
        assert_eq!(at("1e-300 * 1e300", 0.0), 1.0);
        assert_eq!(Expression::parse("1e-2").unwrap().text(), "1e-2");
        assert!(Expression::parse("1e").is_err());
    }

    #[test]
    fn the_issues_pulse_and_the_usual_functions() {
        let pulse = "0.01 * sin(pi * t / 1.2) * (t < 1.2)";
        for t in [0.0, 0.3, 0.6, 1.1, 1.19, 1.2, 2.0] {
            let want = if t < 1.2 { 0.01 * (std::f64::consts::PI * t / 1.2).sin() } else { 0.0 };
            assert!((at(pulse, t) - want).abs() < 1e-15, "t = {t}");
        }
        assert_eq!(at("2 * t + 1", 3.0), 7.0);
        assert_eq!(at("t^2 / 2", 3.0), 4.5);
        assert_eq!(at("-(t^2)", 3.0), -9.0);
        assert_eq!(at("1 - t^2", 3.0), -8.0);
        assert_eq!(at("(t >= 1) + (t > 1) + (t <= 1) + (t < 1)", 1.0), 2.0);
        assert_eq!(at("t + 1 < 2", 0.5), 1.0); // the sum is compared
        assert!((at("exp(-t) * cos(2 * PI * t)", 0.5) + (-0.5f64).exp()).abs() < 1e-15);
        assert_eq!(at("3.5", 10.0), 3.5);
        assert_eq!(at("min(t, 2) + max(t, 2)", 1.0), 3.0);
    }

    #[test]
    fn what_would_read_wrongly_is_an_error() {
        for (text, says) in [
            ("-t^2", "minus sign right before a power"),
            ("2 * -x^3", "minus sign right before a power"),
            ("omega * t", "unknown name \"omega\""),
            ("sin(t", "cannot parse"),
            ("1 / 0", "is inf at t = 0"),
            ("", "cannot parse"),
        ] {
            let e = Expression::parse(text).unwrap_err();
            assert!(e.contains(says), "{text}: {e}");
        }
        assert!(Expression::parse("a - t^2").is_err(), "a is an unknown name");
        assert!(Expression::parse("1 - t^2").is_ok() && Expression::parse("-(t^2)").is_ok());
    }

    /// Random token strings: parsing and evaluating never panics (exmex is not ours to trust
    /// blindly); whatever parses gives a number or NaN.
    #[test]
    fn random_token_strings_never_panic() {
        let tokens = [
            "t", "pi", "PI", "(", ")", "+", "-", "*", "/", "^", "<", "<=", ">", ">=", "sin", "cos", "exp",
            "sqrt", "max", "min", "atan2", ",", "1.5", "0", "1e308", "e", " ", "x", ".", "==", "%", "!", "π",
        ];
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = |n: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % n as u64) as usize
        };
        let mut parsed = 0;
        for _ in 0..20_000 {
            let text: String = (0..1 + next(12)).map(|_| tokens[next(tokens.len())]).collect();
            let outcome =
                std::panic::catch_unwind(|| Expression::parse(&text).map(|e| [e.value(0.5), e.value(-1e9)]));
            match outcome {
                Ok(Ok(_)) => parsed += 1,
                Ok(Err(message)) => assert!(!message.is_empty()),
                Err(_) => panic!("\"{text}\" panicked"),
            }
        }
        assert!(parsed > 100, "{parsed}");
    }
}
