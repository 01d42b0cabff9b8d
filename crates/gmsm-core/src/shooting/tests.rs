//! Multiple shooting on small problems: residuals, Jacobians against differences, jumps.

use super::*;
use crate::FnSystem;

/// Two pendulum-like systems `(a, b)' = (b, −sin a)` with ends fixed, and at `u = 1/2`
/// a jump of the second state by `0.3 + 0.7 cos a` in each (a point load whose effect
/// turns with the state): the Jacobian the shooting assembles equals central differences
/// of its residual.
struct TurningJump;
impl BoundaryConditions for TurningJump {
    fn len(&self) -> usize {
        4
    }
    fn residual(&self, q0: &[f64], q1: &[f64], g: &mut [f64]) {
        g[0] = q0[0] - 0.1;
        g[1] = q1[0] - 0.4;
        g[2] = q0[2] + 0.2;
        g[3] = q1[2] - 0.3;
    }
    fn jump(&self, u: f64, jump: &mut [f64]) -> bool {
        let here = (u - 0.5).abs() < 1e-12;
        if here {
            jump[1] = 0.3;
            jump[3] = 0.3;
        }
        here
    }
    fn state_jump(&self, _u: f64, q: &[f64], jump: &mut [f64], derivative: &mut Vec<(usize, usize, f64)>) {
        for s in [0, 2] {
            jump[s + 1] += 0.7 * q[s].cos();
            derivative.push((s + 1, s, -0.7 * q[s].sin()));
        }
    }
}

#[test]
fn state_dependent_jumps_enter_residual_and_jacobian() {
    let pendulum = |_u: f64, q: &[f64], dq: &mut [f64]| {
        dq[0] = q[1];
        dq[1] = -q[0].sin();
    };
    let systems = [FnSystem::new(2, pendulum), FnSystem::new(2, pendulum)];
    let options = ShootingOptions { subintervals: 4, max_step: 0.01 };
    let mut problem = MultipleShooting::new(&systems, &TurningJump, options).unwrap();
    let len = problem.len();
    let x: Vec<f64> = (0..len).map(|i| 0.3 * (i as f64 * 0.7).sin()).collect();
    let pattern = problem.jacobian_pattern();
    let (mut r, mut jac) = (vec![0.0; len], vec![0.0; pattern.len()]);
    problem.residual_and_jacobian(&x, &mut r, &mut jac).unwrap();
    let mut dense = vec![0.0; len * len];
    for (&(i, j), v) in pattern.iter().zip(&jac) {
        dense[i * len + j] += v;
    }
    let h = 1e-6;
    let (mut rp, mut rm) = (vec![0.0; len], vec![0.0; len]);
    for j in 0..len {
        let (mut up, mut down) = (x.clone(), x.clone());
        up[j] += h;
        down[j] -= h;
        problem.residual(&up, &mut rp).unwrap();
        problem.residual(&down, &mut rm).unwrap();
        for i in 0..len {
            let fd = (rp[i] - rm[i]) / (2.0 * h);
            assert!((fd - dense[i * len + j]).abs() < 1e-8, "({i}, {j}): {fd} vs {}", dense[i * len + j]);
        }
    }
    // The node u = 1/2 is the start of subinterval 2: its continuity rows carry the jump.
    problem.residual(&x, &mut rp).unwrap();
    let arriving = problem.march_all(&x, false).map(|_| problem.q_end[4..8].to_vec()).unwrap();
    for s in [0, 2] {
        let expected = x[8 + s + 1] - arriving[s + 1] - 0.3 - 0.7 * arriving[s].cos();
        assert!((rp[8 + s + 1] - expected).abs() < 1e-14);
    }
}
