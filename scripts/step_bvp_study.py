#!/usr/bin/env python3
"""One time step's boundary value problem in u, solved by four marchers: issue 32's study.

A clamped-free aluminium strip (1 m x 20 x 2 mm, inextensible, no rotary inertia) in one step of
an implicit integrator: the inertia term is k (x - x_hat(u)), k = rho A L c_a with c_a = 4/dt^2,
so the u-ODE's bending exponent lambda = (rho A c_a L^4 / EI)^(1/4) grows as dt^(-1/2). The
predicted shape x_hat is a circular arc (angle 0.4 + 1.2 u) moved off itself by a = 10 m/s^2
times dt^2/4, so the step's forces stay of order one at every dt, as in a run.

The BVP (21 subintervals, Newton with difference Jacobians) is solved with
- rk4: the paper's march, in the global variables;
- rk4, pairs extrapolated: two RK4 steps of h and one of 2h per pair, combined as
  (16 fine - coarse) / 15 (every stage on the half-step grid of h; 11/8 of the work);
- rk6: Butcher's seven-stage sixth-order method (its stages at thirds need a finer history grid);
- etdrk4: Cox and Matthews' exponential RK4 in the frame of the predicted tangent, where the
  stiff loop psi -> w_n -> S -> psi'' (and T' = k w_t) is linear with constant coefficients; the
  rest (the frame's turning, sin and cos of psi - theta, the predicted shape) is the nonlinear part.
The error is the tip position's against the same BVP marched at d = 0.05/32.

Needs numpy and scipy (any virtualenv): `python scripts/step_bvp_study.py` (about 5 minutes).
"""

import numpy as np
import scipy.linalg

L, EI, RHO_A = 1.0, 0.933, 0.108
TH0, TH1 = 0.4, 1.2
SUBINTERVALS = 21


class Step:
    """The step's data: the stiffness k and the predicted shape's offset beta."""

    def __init__(self, dt):
        self.k = L * RHO_A * 4.0 / dt**2
        self.beta = 10.0 * dt**2 / 4.0
        self.lam = (L**3 * RHO_A * 4.0 / dt**2 / EI) ** 0.25

    def theta(self, u):
        return TH0 + TH1 * u

    def x_hat(self, u):
        t, b = self.theta(u), self.beta
        return np.array([(np.sin(t) - np.sin(TH0)) / TH1 + b * np.sin(2 * u),
                         (np.cos(TH0) - np.cos(t)) / TH1 + b * np.cos(3 * u)])

    def x_hat_rate(self, u):
        t, b = self.theta(u), self.beta
        return np.array([np.cos(t) + 2 * b * np.cos(2 * u), np.sin(t) - 3 * b * np.sin(3 * u)])

    def rhs(self, u, q):
        """The link ODE in the global variables [psi, psi', h, nu, x, y]."""
        psi, kap, h, nu, x, y = q
        s, c = np.sin(psi), np.cos(psi)
        xh = self.x_hat(u)
        return np.array([kap, -(L * L / EI) * (nu * c - h * s), self.k * (x - xh[0]),
                         self.k * (y - xh[1]), L * c, L * s])

    # The predicted tangent's frame: z = [psi, psi', T, S, w_t, w_n].
    def to_frame(self, u, q):
        psi, kap, h, nu, x, y = q
        t = self.theta(u)
        ct, st = np.cos(t), np.sin(t)
        dx, dy = np.array([x, y]) - self.x_hat(u)
        return np.array([psi, kap, h * ct + nu * st, -h * st + nu * ct, dx * ct + dy * st,
                         -dx * st + dy * ct])

    def from_frame(self, u, z):
        psi, kap, tt, ss, wt, wn = z
        t = self.theta(u)
        ct, st = np.cos(t), np.sin(t)
        xh = self.x_hat(u)
        return np.array([psi, kap, tt * ct - ss * st, tt * st + ss * ct, xh[0] + wt * ct - wn * st,
                         xh[1] + wt * st + wn * ct])

    def linear_part(self):
        a = np.zeros((6, 6))
        a[0, 1], a[1, 3], a[3, 5], a[5, 0], a[2, 4] = 1.0, -L * L / EI, self.k, L, self.k
        return a

    def nonlinear_part(self, u, z):
        psi, kap, tt, ss, wt, wn = z
        t, tp = self.theta(u), TH1
        d = psi - t
        tangent, normal = np.array([np.cos(t), np.sin(t)]), np.array([-np.sin(t), np.cos(t)])
        xr = self.x_hat_rate(u)
        return np.array([0.0, -(L * L / EI) * (ss * (np.cos(d) - 1) - tt * np.sin(d)), tp * ss, -tp * tt,
                         L * np.cos(d) - tangent @ xr + tp * wn,
                         L * np.sin(d) - L * psi - normal @ xr - tp * wt])


def rk4_step(f, u, q, h):
    k1 = f(u, q)
    k2 = f(u + h / 2, q + h / 2 * k1)
    k3 = f(u + h / 2, q + h / 2 * k2)
    k4 = f(u + h, q + h * k3)
    return q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def rk4(step, u0, u1, q, n):
    h = (u1 - u0) / n
    for i in range(n):
        q = rk4_step(step.rhs, u0 + i * h, q, h)
    return q


def rk4_pairs(step, u0, u1, q, n):
    h, u, i = (u1 - u0) / n, u0, 0
    while i < n:
        if i + 1 < n:
            fine = rk4_step(step.rhs, u + h, rk4_step(step.rhs, u, q, h), h)
            coarse = rk4_step(step.rhs, u, q, 2 * h)
            q, u, i = fine + (fine - coarse) / 15, u + 2 * h, i + 2
        else:
            q, u, i = rk4_step(step.rhs, u, q, h), u + h, i + 1
    return q


RK6_A = [[], [1 / 3], [0, 2 / 3], [1 / 12, 1 / 3, -1 / 12], [-1 / 16, 9 / 8, -3 / 16, -3 / 8],
         [0, 9 / 8, -3 / 8, -3 / 4, 1 / 2], [9 / 44, -9 / 11, 63 / 44, 18 / 11, 0, -16 / 11]]
RK6_C = [0, 1 / 3, 2 / 3, 1 / 3, 1 / 2, 1 / 2, 1]
RK6_B = [11 / 120, 0, 27 / 40, 27 / 40, -4 / 15, -4 / 15, 11 / 120]


def rk6(step, u0, u1, q, n):
    h = (u1 - u0) / n
    for i in range(n):
        u, ks = u0 + i * h, []
        for a, c in zip(RK6_A, RK6_C):
            ks.append(step.rhs(u + c * h, q + h * sum(w * k for w, k in zip(a, ks))))
        q = q + h * sum(b * k for b, k in zip(RK6_B, ks))
    return q


def phi_functions(m):
    """exp(m), phi1(m), phi2(m), phi3(m) from one exponential of a block matrix, balanced first
    (the entries of h A run from 1e-2 to 1e7)."""
    n = m.shape[0]
    s = np.ones(n)
    for _ in range(30):
        r = np.array([np.linalg.norm(m[i] * s / s[i]) for i in range(n)])
        c = np.array([np.linalg.norm(m[:, j] * s[j] / s) for j in range(n)])
        ok = (r > 0) & (c > 0)
        s[ok] *= np.sqrt(r[ok] / c[ok])
    big = np.zeros((4 * n, 4 * n))
    big[:n, :n] = np.diag(1 / s) @ m @ np.diag(s)
    for j in range(3):
        big[j * n:(j + 1) * n, (j + 1) * n:(j + 2) * n] = np.eye(n)
    e = scipy.linalg.expm(big)
    return [np.diag(s) @ e[:n, j * n:(j + 1) * n] @ np.diag(1 / s) for j in range(4)]


def etdrk4(step, u0, u1, q, n):
    h = (u1 - u0) / n
    a = step.linear_part()
    e, p1, p2, p3 = phi_functions(h * a)
    e2, q1, _, _ = phi_functions(h * a / 2)
    f1, f2, f3 = p1 - 3 * p2 + 4 * p3, p2 - 2 * p3, 4 * p3 - p2
    z, big_n = step.to_frame(u0, q), step.nonlinear_part
    for i in range(n):
        u = u0 + i * h
        nz = big_n(u, z)
        za = e2 @ z + h / 2 * q1 @ nz
        na = big_n(u + h / 2, za)
        zb = e2 @ z + h / 2 * q1 @ na
        nb = big_n(u + h / 2, zb)
        zc = e2 @ za + h / 2 * q1 @ (2 * nb - nz)
        nc = big_n(u + h, zc)
        z = e @ z + h * (f1 @ nz + 2 * f2 @ (na + nb) + f3 @ nc)
    return step.from_frame(u1, z)


def solve(step, march, d, guess=None):
    """Clamped at u = 0 along the predicted shape, free at u = 1; the tip state."""
    us = np.linspace(0.0, 1.0, SUBINTERVALS + 1)
    go = lambda i, q: march(step, us[i], us[i + 1], q, max(1, round((us[i + 1] - us[i]) / d)))
    qs = guess.copy() if guess is not None else np.array(
        [[step.theta(u), TH1, 0, 0, *step.x_hat(u)] for u in us[:-1]])
    m = 6 * SUBINTERVALS
    for _ in range(12):
        res, jac = np.zeros(m), np.zeros((m, m))
        for j, c in enumerate([0, 4, 5]):
            res[j] = qs[0][c] - [step.theta(0.0), *step.x_hat(0.0)][j]
            jac[j, c] = 1.0
        for i in range(SUBINTERVALS):
            end = go(i, qs[i])
            block = np.zeros((6, 6))
            for c in range(6):
                dq = np.zeros(6)
                dq[c] = 1e-7 * max(1.0, abs(qs[i][c]))
                block[:, c] = (go(i, qs[i] + dq) - end) / dq[c]
            row = 3 + 6 * i
            if i + 1 < SUBINTERVALS:
                res[row:row + 6] = end - qs[i + 1]
                jac[row:row + 6, 6 * i:6 * i + 6] = block
                jac[row:row + 6, 6 * i + 6:6 * i + 12] = -np.eye(6)
            else:
                res[row:row + 3] = end[[1, 2, 3]]
                jac[row:row + 3, 6 * i:] = block[[1, 2, 3]]
        dx = np.linalg.solve(jac, -res)
        qs = qs + dx.reshape(SUBINTERVALS, 6)
        if np.max(np.abs(dx)) < 1e-12 * (1 + np.max(np.abs(qs))):
            break
    return qs, go(SUBINTERVALS - 1, qs[-1])


def main():
    marchers = [("rk4", rk4), ("rk4, pairs extrapolated", rk4_pairs), ("rk6", rk6), ("etdrk4", etdrk4)]
    steps_d = [0.025, 0.0125, 0.00625]
    print("| dt | lambda | marcher | " + " | ".join(f"d {d}" for d in steps_d) + " |")
    print("|---|---|---|" + "---|" * len(steps_d))
    for dt in [1e-3, 2.5e-4, 6.25e-5]:
        step = Step(dt)
        qs, tip = solve(step, etdrk4, 0.05 / 32)
        for name, march in marchers:
            errs = []
            for d in steps_d:
                try:
                    errs.append(f"{np.max(np.abs(solve(step, march, d, qs)[1][4:] - tip[4:])):.1e}")
                except (np.linalg.LinAlgError, FloatingPointError):
                    errs.append("fails")
            print(f"| {dt:g} | {step.lam:.0f} | {name} | " + " | ".join(errs) + " |", flush=True)


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
