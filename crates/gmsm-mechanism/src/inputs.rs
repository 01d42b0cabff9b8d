//! Time functions that drive joints: input angles, torques, forces.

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
}

impl Input {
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
    /// a sine pulse. As an angle input on links at rest, a non-zero rate is a jump in velocity.
    pub fn initial_rate(&self) -> f64 {
        match self {
            Input::Constant(_) | Input::SpinUp { .. } => 0.0,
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
