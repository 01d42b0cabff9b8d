//! A natural cubic spline through sampled `(t, value)` points: a measured or planned drive
//! profile. Unlike the piecewise-linear `table`, its speed and acceleration are continuous, which
//! an angle input needs (a kink in a prescribed angle is a jump in velocity for the links).

/// A natural cubic spline (zero second derivative at both ends), extended beyond its samples
/// along its end tangents, so that the value, the speed and the acceleration stay continuous.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    t: Vec<f64>,
    value: Vec<f64>,
    /// Second derivatives at the samples.
    curvature: Vec<f64>,
}

impl Spline {
    /// Through samples at strictly increasing times `t` (at least two; validated by the caller).
    pub fn natural(t: &[f64], value: &[f64]) -> Self {
        let n = t.len();
        let mut curvature = vec![0.0; n];
        if n > 2 {
            // The tridiagonal system of the interior second derivatives (Thomas algorithm).
            let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
            let mut diag = vec![0.0; n];
            let mut rhs = vec![0.0; n];
            for i in 1..n - 1 {
                diag[i] = 2.0 * (h[i - 1] + h[i]);
                rhs[i] = 6.0 * ((value[i + 1] - value[i]) / h[i] - (value[i] - value[i - 1]) / h[i - 1]);
            }
            for i in 2..n - 1 {
                let f = h[i - 1] / diag[i - 1];
                diag[i] -= f * h[i - 1];
                rhs[i] -= f * rhs[i - 1];
            }
            for i in (1..n - 1).rev() {
                let next = if i + 1 < n - 1 { h[i] * curvature[i + 1] } else { 0.0 };
                curvature[i] = (rhs[i] - next) / diag[i];
            }
        }
        Self { t: t.to_vec(), value: value.to_vec(), curvature }
    }

    /// The interval `k` (samples `k`, `k + 1`) that covers `t`, clamped to the first and last.
    fn interval(&self, t: f64) -> usize {
        self.t.partition_point(|&x| x <= t).saturating_sub(1).min(self.t.len() - 2)
    }

    /// Value and slope on interval `k` at `t` inside it.
    fn inside(&self, k: usize, t: f64) -> (f64, f64) {
        let h = self.t[k + 1] - self.t[k];
        let (a, b) = ((self.t[k + 1] - t) / h, (t - self.t[k]) / h);
        let (m0, m1) = (self.curvature[k], self.curvature[k + 1]);
        let value = a * self.value[k]
            + b * self.value[k + 1]
            + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let slope = (self.value[k + 1] - self.value[k]) / h
            + ((3.0 * b * b - 1.0) * m1 - (3.0 * a * a - 1.0) * m0) * h / 6.0;
        (value, slope)
    }

    /// Value and slope at `t`; beyond the samples, along the end tangent.
    pub fn value_and_slope(&self, t: f64) -> (f64, f64) {
        let (first, last) = (self.t[0], self.t[self.t.len() - 1]);
        let edge = t.clamp(first, last);
        let (v, s) = self.inside(self.interval(edge), edge);
        (v + s * (t - edge), s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_interpolates_reproduces_a_cubic_s_interior_and_extends_along_its_tangents() {
        // Samples of sin: through every sample, close between them.
        let t: Vec<f64> = (0..=20).map(|k| k as f64 * 0.1).collect();
        let v: Vec<f64> = t.iter().map(|x| x.sin()).collect();
        let s = Spline::natural(&t, &v);
        for (x, y) in t.iter().zip(&v) {
            assert!((s.value_and_slope(*x).0 - y).abs() < 1e-14);
        }
        let (mid, slope) = s.value_and_slope(1.05);
        assert!((mid - 1.05f64.sin()).abs() < 1e-5 && (slope - 1.05f64.cos()).abs() < 1e-3, "{mid} {slope}");
        // A straight line is reproduced exactly, and continued beyond the samples.
        let line = Spline::natural(&[0.0, 1.0, 3.0], &[1.0, 3.0, 7.0]);
        assert!((line.value_and_slope(2.0).0 - 5.0).abs() < 1e-14);
        assert_eq!(line.value_and_slope(5.0), (11.0, 2.0));
        assert_eq!(line.value_and_slope(-1.0), (-1.0, 2.0));
        // Two samples: the line through them.
        assert_eq!(Spline::natural(&[0.0, 2.0], &[0.0, 1.0]).value_and_slope(1.0), (0.5, 0.5));
    }
}
