//! Time functions that drive joints: input angles, torques, forces.

mod expression;
mod spline;

pub use self::expression::Expression;
pub use self::spline::Spline;

/// A scalar function of time.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// A constant.
    Constant(f64),
    /// The paper's spin-up angle (Ex. 2): `φ = ω/T [t²/2 + (T/2π)² (cos(2πt/T) − 1)]` for
    /// `t < T`, then `ω (t − T/2)`.
    SpinUp {
        /// Final angular velocity `ω_s`.
        omega: f64,
        /// Ramp time `T_s`.
        ramp_time: f64,
    },
    /// `amplitude · sin(π t / half_period)` for `t < until`, 0 after (the slider-crank torque).
    SinePulse {
        /// Peak value.
        amplitude: f64,
        /// Half period of the sine.
        half_period: f64,
        /// Cut-off time.
        until: f64,
    },
    /// Piecewise-linear through `(t, value)` points, held constant outside.
    Table {
        /// Strictly increasing times.
        t: Vec<f64>,
        /// Values at those times.
        value: Vec<f64>,
    },
    /// A natural cubic spline through sampled points, continued along its end tangents
    /// ([`Spline`]).
    Spline(Spline),
    /// Constant speed: `rate · (t − start)` after `start`, 0 before (a motor at speed; as an
    /// angle input from `t = 0` the links must start with that speed).
    Ramp {
        /// Rate, value per second.
        rate: f64,
        /// Start time, s.
        start: f64,
    },
    /// A rest-to-rest move by `amplitude` over `duration` from `start`: the cycloidal profile
    /// `amplitude (s − sin(2πs)/2π)`, `s = (t − start)/duration` clamped to [0, 1], whose speed
    /// and acceleration are zero at both ends.
    Cycloidal {
        /// Total change.
        amplitude: f64,
        /// Duration of the move, s.
        duration: f64,
        /// Start time, s.
        start: f64,
    },
    /// The sum of other inputs (resolved from their names when the scene is loaded).
    Sum(Vec<Input>),
    /// An expression in `t` ([`Expression`]).
    Expression(Expression),
}

/// Why samples `(t, value)` make no input: the field at fault and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SampleError {
    /// `t`, `t[k]`, `value` or `value[k]`.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl Input {
    /// A `table` (piecewise linear) or, with `smooth`, a `spline` through samples at strictly
    /// increasing times: as many values as times, all finite, two at least for a spline.
    pub fn from_samples(t: &[f64], value: &[f64], smooth: bool) -> Result<Input, SampleError> {
        let fail = |field: String, message: &str| Err(SampleError { field, message: message.to_string() });
        if t.len() != value.len() || t.is_empty() {
            let message =
                format!("needs one value per time, got {} times and {} values", t.len(), value.len());
            return Err(SampleError { field: "value".into(), message });
        }
        if smooth && t.len() < 2 {
            return fail("t".into(), "a spline needs at least two samples");
        }
        for (name, xs) in [("t", t), ("value", value)] {
            if let Some(k) = xs.iter().position(|x| !x.is_finite()) {
                return fail(format!("{name}[{k}]"), "must be finite");
            }
        }
        if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
            return fail(format!("t[{}]", k + 1), "times must increase strictly");
        }
        Ok(if smooth {
            Input::Spline(Spline::natural(t, value))
        } else {
            Input::Table { t: t.to_vec(), value: value.to_vec() }
        })
    }

    /// The value at time `t`.
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Input::Constant(v) => *v,
            Input::SpinUp { omega, ramp_time } => {
                let tau = *ramp_time;
                if t < tau {
                    // t²/2 + (cos wt − 1)/w² = (t²/2)(1 − (sin x / x)²) with x = wt/2 = πt/T:
                    // the paper's form cancels catastrophically for small wt (and is 0/0 for a
                    // huge T), this one does not.
                    let x = std::f64::consts::PI * t / tau;
                    let g = if x.abs() < 0.1 {
                        let x2 = x * x;
                        x2 * (1.0 / 3.0 + x2 * (-2.0 / 45.0 + x2 * (1.0 / 315.0 - x2 * (2.0 / 14175.0))))
                    } else {
                        let r = x.sin() / x;
                        1.0 - r * r
                    };
                    // t/T before ω/T: a ramp of 1e-308 s must not make ∞ · 0 at t = 0.
                    omega * 0.5 * t * (t / tau) * g
                } else {
                    omega * (t - 0.5 * tau)
                }
            }
            Input::SinePulse { amplitude, half_period, until } => {
                if t < *until {
                    amplitude * (std::f64::consts::PI * t / half_period).sin()
                } else {
                    0.0
                }
            }
            Input::Ramp { rate, start } => {
                if t > *start {
                    rate * (t - start)
                } else {
                    0.0
                }
            }
            Input::Cycloidal { amplitude, duration, start } => {
                let s = ((t - start) / duration).clamp(0.0, 1.0);
                amplitude * (s - (std::f64::consts::TAU * s).sin() / std::f64::consts::TAU)
            }
            Input::Sum(parts) => parts.iter().map(|p| p.value(t)).sum(),
            Input::Expression(e) => e.value(t),
            Input::Spline(s) => s.value_and_slope(t).0,
            Input::Table { t: ts, value } => {
                if ts.is_empty() {
                    return 0.0;
                }
                let k = ts.partition_point(|&x| x <= t);
                if k == 0 {
                    value[0]
                } else if k == ts.len() {
                    value[ts.len() - 1]
                } else {
                    let w = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
                    value[k - 1] + w * (value[k] - value[k - 1])
                }
            }
        }
    }
}

impl Input {
    /// The rate `dφ/dt` at `t = 0+`: 0 for the inputs that start from rest (a constant, the
    /// spin-up ramp), the slope of the first segment of a table, `amplitude π / half_period` of
    /// a sine pulse, `rate` of a ramp from `t = 0`, a one-sided difference of an expression. As
    /// an angle input on links at rest, a non-zero rate is a jump in velocity.
    pub fn initial_rate(&self) -> f64 {
        match self {
            Input::Constant(_) | Input::SpinUp { .. } | Input::Cycloidal { .. } => 0.0,
            Input::Ramp { rate, start } => {
                if *start <= 0.0 {
                    *rate
                } else {
                    0.0
                }
            }
            Input::Sum(parts) => parts.iter().map(Input::initial_rate).sum(),
            Input::Spline(s) => s.value_and_slope(0.0).1,
            Input::Expression(e) => {
                let h = 1e-7;
                (e.value(h) - e.value(0.0)) / h
            }
            Input::SinePulse { amplitude, half_period, until } if *until > 0.0 => {
                amplitude * std::f64::consts::PI / half_period
            }
            Input::SinePulse { .. } => 0.0,
            Input::Table { t, value } => {
                let k = t.partition_point(|&x| x <= 0.0);
                if k == 0 || k == t.len() { 0.0 } else { (value[k] - value[k - 1]) / (t[k] - t[k - 1]) }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spin_up_is_smooth_at_the_end_of_the_ramp() {
        let s = Input::SpinUp { omega: 2.0, ramp_time: 15.0 };
        let (a, b) = (s.value(15.0 - 1e-7), s.value(15.0 + 1e-7));
        assert!((a - b).abs() < 1e-6);
        assert_eq!(s.value(0.0), 0.0);
        assert!((s.value(15.0) - 15.0).abs() < 1e-12); // ω T / 2
        // Angular velocity reaches ω: numerical derivative after the ramp.
        assert!(((s.value(16.0) - s.value(15.5)) / 0.5 - 2.0).abs() < 1e-12);
    }

    #[test]
    fn spin_up_is_accurate_at_small_times_and_finite_for_any_ramp() {
        let s = Input::SpinUp { omega: 2.0, ramp_time: 15.0 };
        // Leading term ω π² t⁴ / (6 T³), relative corrections −(2/15) x² + x⁴/105, x = πt/T.
        for t in [1e-6, 1e-3, 0.1] {
            let x: f64 = std::f64::consts::PI * t / 15.0;
            let lead = 2.0 * std::f64::consts::PI.powi(2) * t.powi(4) / (6.0 * 15f64.powi(3));
            let want = lead * (1.0 - 2.0 / 15.0 * x * x + x.powi(4) / 105.0);
            assert!((s.value(t) - want).abs() <= 1e-9 * want, "t = {t}: {} vs {want}", s.value(t));
        }
        // Both branches of the series switch agree with the closed form away from t = 0.
        let closed = |t: f64| {
            let w = std::f64::consts::TAU / 15.0;
            2.0 / 15.0 * (0.5 * t * t + ((w * t).cos() - 1.0) / (w * w))
        };
        for t in [0.47, 0.48, 0.5, 3.0, 14.9] {
            assert!((s.value(t) - closed(t)).abs() <= 1e-12 * closed(t), "t = {t}");
        }
        let huge = Input::SpinUp { omega: 2.0, ramp_time: 1e308 };
        assert!(huge.value(1.0).is_finite() && huge.value(1.0) >= 0.0);
        let tiny = Input::SpinUp { omega: 2.0, ramp_time: 1e-308 };
        assert_eq!(tiny.value(0.0), 0.0);
        assert!((tiny.value(1.0) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn ramp_cycloidal_and_sum() {
        let r = Input::Ramp { rate: 150.0, start: 0.0 };
        assert_eq!((r.value(-1.0), r.value(0.5), r.initial_rate()), (0.0, 75.0, 150.0));
        assert_eq!(Input::Ramp { rate: 2.0, start: 1.0 }.initial_rate(), 0.0);
        // Cycloidal: the full amplitude at the end, half at mid-move, and rest at both ends
        // (speed and acceleration by central differences).
        let c = Input::Cycloidal { amplitude: 0.5, duration: 2.0, start: 1.0 };
        assert_eq!((c.value(0.0), c.value(1.0), c.value(3.0), c.value(9.0)), (0.0, 0.0, 0.5, 0.5));
        assert!((c.value(2.0) - 0.25).abs() < 1e-15);
        let h = 1e-4;
        for t0 in [1.0, 3.0] {
            let v = (c.value(t0 + h) - c.value(t0 - h)) / (2.0 * h);
            let a = (c.value(t0 + h) - 2.0 * c.value(t0) + c.value(t0 - h)) / (h * h);
            assert!(v.abs() < 1e-8 && a.abs() < 1e-3, "t = {t0}: v {v}, a {a}");
        }
        // Peak speed 2 amplitude / duration at mid-move.
        let v_mid = (c.value(2.0 + h) - c.value(2.0 - h)) / (2.0 * h);
        assert!((v_mid - 0.5).abs() < 1e-8, "{v_mid}");
        let s = Input::Sum(vec![r.clone(), Input::Constant(1.0), c]);
        assert!((s.value(2.0) - (300.0 + 1.0 + 0.25)).abs() < 1e-12);
        assert_eq!(s.initial_rate(), 150.0);
        let e = Input::Expression(Expression::parse("0.01 * sin(pi * t / 1.2) * (t < 1.2)").unwrap());
        assert!((e.initial_rate() - 0.01 * std::f64::consts::PI / 1.2).abs() < 1e-8);
    }

    #[test]
    fn sine_pulse_and_table() {
        let m = Input::SinePulse { amplitude: 0.01, half_period: 1.2, until: 1.2 };
        assert!((m.value(0.6) - 0.01).abs() < 1e-15);
        assert_eq!(m.value(1.3), 0.0);
        let t = Input::Table { t: vec![0.0, 1.0, 3.0], value: vec![0.0, 2.0, 0.0] };
        assert_eq!(t.value(-1.0), 0.0);
        assert!((t.value(0.5) - 1.0).abs() < 1e-15);
        assert!((t.value(2.0) - 1.0).abs() < 1e-15);
        assert_eq!(t.value(5.0), 0.0);
    }
}
