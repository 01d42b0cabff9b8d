//! A bracketed root of a scalar function by the Illinois variant of regula falsi: the modes'
//! eigenvalue polish and the load path's limit points, bifurcations and end value all narrow
//! their brackets with it. The callers own the loop (their functions can fail, and each has
//! its own tolerance); this is the step.

/// A bracket `[a, b]` of a sign change of `f` (`f(a) = fa`, `f(b) = fb`, of opposite signs).
///
/// Each trial is where the chord through the ends crosses zero; the bracket keeps the end on
/// the other side of the trial's sign. An end kept twice in a row has its value halved, so
/// that the chord swings past the root instead of creeping up on it from one side, as plain
/// regula falsi does on a convex function.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Illinois {
    /// One end and its value.
    pub a: f64,
    /// `f` at `a` (halved while `a` is kept).
    pub fa: f64,
    /// The other end, the latest trial.
    pub b: f64,
    /// `f` at `b`.
    pub fb: f64,
    /// Trials in a row on the same side.
    side: u32,
}

impl Illinois {
    /// The bracket `[a, b]` with the values of `f` there.
    pub fn new(a: f64, fa: f64, b: f64, fb: f64) -> Self {
        Self { a, fa, b, fb, side: 0 }
    }

    /// The next trial: where the chord through the ends is zero.
    pub fn trial(&self) -> f64 {
        (self.a * self.fb - self.b * self.fa) / (self.fb - self.fa)
    }

    /// The middle of the bracket (a trial for when `f` could not be evaluated at the chord's).
    pub fn midpoint(&self) -> f64 {
        0.5 * (self.a + self.b)
    }

    /// `|b − a|`.
    pub fn width(&self) -> f64 {
        (self.b - self.a).abs()
    }

    /// Takes `f(c) = fc` at a trial `c` inside the bracket.
    pub fn update(&mut self, c: f64, fc: f64) {
        if fc * self.fb < 0.0 {
            (self.a, self.fa) = (self.b, self.fb);
            (self.b, self.fb) = (c, fc);
            self.side = 0;
        } else {
            (self.b, self.fb) = (c, fc);
            self.side += 1;
            if self.side >= 2 {
                self.fa *= 0.5;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_root_of_a_convex_function_quickly() {
        // x³ − 2 on [0, 2]: plain regula falsi keeps the end 2 for dozens of trials.
        let f = |x: f64| x * x * x - 2.0;
        let mut b = Illinois::new(0.0, f(0.0), 2.0, f(2.0));
        let mut trials = 0;
        while b.width() > 1e-14 && b.fb != 0.0 {
            let c = b.trial();
            b.update(c, f(c));
            trials += 1;
            assert!(trials < 40, "{b:?}");
        }
        assert!((b.b - 2f64.cbrt()).abs() < 1e-13, "{b:?}");
        assert!(trials <= 15, "{trials} trials");
    }
}
