//! Shared helpers of the integration tests: runs of shipped scenes and a rigid-body slider crank.
#![allow(dead_code)]

use gmsm_mechanism::builtin;
use gmsm_mechanism::model::Model;
use gmsm_mechanism::results::RunResult;
use gmsm_mechanism::stepping::Simulation;

/// A shipped scene with an optional time step and end time.
pub fn scene(name: &str, dt: Option<f64>, t_end: Option<f64>) -> Model {
    let mut m = builtin::load(name).unwrap_or_else(|e| panic!("{e}"));
    if let Some(dt) = dt {
        m.analysis.dt = dt;
    }
    if let Some(t) = t_end {
        m.analysis.t_end = t;
    }
    m
}

/// Runs a model to its end time; panics with the located error if a step fails, and checks
/// that every value of the result is finite (no NaN is ever a result).
pub fn run(model: Model) -> RunResult {
    let mut sim = Simulation::new(model).unwrap_or_else(|e| panic!("{e}"));
    let r = sim.run(None).unwrap_or_else(|f| panic!("{f}"));
    assert_finite(&r);
    r
}

/// Every value of a result (or of the rows kept by a failed run) is finite.
pub fn assert_finite(r: &RunResult) {
    for row in &r.rows {
        if let Some(k) = row.iter().position(|v| !v.is_finite()) {
            panic!("non-finite {} = {} at t = {}", r.columns[k], row[k], row[0]);
        }
    }
}

/// Column `name` of a result.
pub fn col(r: &RunResult, name: &str) -> Vec<f64> {
    r.column(name).unwrap_or_else(|| panic!("no column {name} in {:?}", r.columns))
}

/// Rigid slider crank with uniform links of mass per length `rho_a`: crank `r` about the
/// origin, rod `l`, a slider block of `slider_mass` on the x axis, torque `m(t)` on the crank. Returns the
/// slider position at `t = k · every` for `k = 0..=steps`, integrated by RK4 with `substeps`
/// steps per sample (error far below any flexible-model effect).
pub fn rigid_slider_crank(
    r: f64,
    l: f64,
    rho_a: f64,
    slider_mass: f64,
    m: impl Fn(f64) -> f64,
    every: f64,
    samples: usize,
    substeps: usize,
) -> Vec<f64> {
    let (m1, m2) = (rho_a * r, rho_a * l);
    let (i_o, i_g) = (m1 * r * r / 3.0, m2 * l * l / 12.0);
    let root = |th: f64| (l * l - (r * th.sin()).powi(2)).sqrt();
    let slider = |th: f64| r * th.cos() + root(th);
    // Generalized inertia J(θ) = I_O + m2 |dG/dθ|² + I_G (dφ/dθ)² + m_s (dx_s/dθ)².
    let inertia = |th: f64| {
        let (s, c) = th.sin_cos();
        let dxc = -r * s - r * r * s * c / root(th);
        let (gx, gy) = (0.5 * (-r * s + dxc), 0.5 * r * c);
        let (x, y) = (r * c - slider(th), r * s);
        let (dx, dy) = (-r * s - dxc, r * c);
        let dphi = (x * dy - y * dx) / (x * x + y * y);
        i_o + m2 * (gx * gx + gy * gy) + i_g * dphi * dphi + slider_mass * dxc * dxc
    };
    let f = |t: f64, z: [f64; 2]| {
        let h = 1e-5;
        let dj = (inertia(z[0] + h) - inertia(z[0] - h)) / (2.0 * h);
        [z[1], (m(t) - 0.5 * dj * z[1] * z[1]) / inertia(z[0])]
    };
    let h = every / substeps as f64;
    let mut z = [0.0, 0.0];
    let mut out = vec![slider(0.0)];
    let mut t = 0.0;
    for _ in 0..samples {
        for _ in 0..substeps {
            z = rk4_step(&f, t, z, h);
            t += h;
        }
        out.push(slider(z[0]));
    }
    out
}

/// One classical RK4 step of `z' = f(t, z)`: the tests' own references (a rigid slider crank,
/// elastica marched along arc length) take their fine steps with it.
pub fn rk4_step<const N: usize>(
    f: &impl Fn(f64, [f64; N]) -> [f64; N],
    t: f64,
    z: [f64; N],
    h: f64,
) -> [f64; N] {
    let add = |a: [f64; N], b: [f64; N], s: f64| std::array::from_fn(|i| a[i] + s * b[i]);
    let k1 = f(t, z);
    let k2 = f(t + 0.5 * h, add(z, k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, add(z, k2, 0.5 * h));
    let k4 = f(t + h, add(z, k3, h));
    std::array::from_fn(|i| z[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// `steps` RK4 steps of `h` of `z' = f(t, z)` from `z` at `t`: the state at `t + steps h`.
pub fn rk4_march<const N: usize>(
    f: impl Fn(f64, [f64; N]) -> [f64; N],
    t: f64,
    mut z: [f64; N],
    h: f64,
    steps: usize,
) -> [f64; N] {
    for k in 0..steps {
        z = rk4_step(&f, t + k as f64 * h, z, h);
    }
    z
}

/// `EI` of a rectangle `b` wide and `t` thick in the plane of bending, of modulus `e`, N m².
pub fn rectangle_ei(e: f64, b: f64, t: f64) -> f64 {
    e * b * t.powi(3) / 12.0
}

/// `EI` of the tests' usual strip: steel (E = 200 GPa), 20 × 2 mm, N m².
pub const STEEL_STRIP_EI: f64 = 200e9 * 0.02 * 0.002 * 0.002 * 0.002 / 12.0;

/// A one-link scene as the tests write it: a link along +x from the origin, held at its start
/// by a ground joint, with a free joint `tip` at its end. By default a cantilever: the 0.5 m
/// steel strip 20 × 2 mm ([`STEEL_STRIP_EI`]) clamped at `root`, static on 2 subintervals;
/// [`pendulum`](Self::pendulum) is the other common one. Each test sets what it changes;
/// [`toml`](Self::toml) writes the scene.
pub struct OneLink<'a> {
    /// `[scene] name`.
    pub name: &'a str,
    /// The lines of `[analysis]`.
    pub analysis: String,
    /// `E`, Pa, and `rho`, kg/m³, of the material `steel`.
    pub material: (f64, f64),
    /// The section's name and the lines of its table.
    pub section: (&'a str, String),
    /// The ground joint at the link's start: its name and `rotation`.
    pub root: (&'a str, &'a str),
    /// The link's name and length, m.
    pub link: (&'a str, f64),
    /// More keys of the link (a shape, a load, `axial`).
    pub link_keys: String,
    /// More keys of the tip joint (its loads, a mass).
    pub tip_keys: String,
    /// Tables after the joints (probes, loads, holds).
    pub tables: String,
}

impl Default for OneLink<'_> {
    fn default() -> Self {
        Self {
            name: "cantilever",
            analysis: "kind = \"static\"\nsubintervals = 2".into(),
            material: (200e9, 7850.0),
            section: ("strip", "rectangle = { b = 0.02, t = 0.002 }".into()),
            root: ("root", "clamped"),
            link: ("beam", 0.5),
            link_keys: String::new(),
            tip_keys: String::new(),
            tables: String::new(),
        }
    }
}

impl<'a> OneLink<'a> {
    /// A stiff steel rod of 0.5 m, 20 × 20 mm, pinned at the origin (`pivot`, rotation free),
    /// in a dynamic scene whose `[analysis]` is `analysis`.
    pub fn pendulum(name: &'a str, analysis: String) -> Self {
        Self {
            name,
            analysis,
            section: ("rod", "rectangle = { b = 0.02, t = 0.02 }".into()),
            root: ("pivot", "free"),
            link: ("rod", 0.5),
            ..Default::default()
        }
    }

    /// The scene's TOML.
    pub fn toml(&self) -> String {
        let ((e, rho), (link, length)) = (self.material, self.link);
        let ((section, section_keys), (root, rotation)) = (&self.section, self.root);
        format!(
            r#"
[scene]
name = "{name}"
[analysis]
{analysis}
[materials.steel]
E = {e:e}
rho = {rho:?}
[sections.{section}]
{section_keys}
[[links]]
name = "{link}"
length = {length:?}
material = "steel"
section = "{section}"
start = [0.0, 0.0]
{link_keys}
[[joints]]
name = "{root}"
kind = "ground"
ends = ["{link}.start"]
rotation = "{rotation}"
[[joints]]
name = "tip"
kind = "free"
ends = ["{link}.end"]
{tip_keys}
{tables}
"#,
            name = self.name,
            analysis = self.analysis,
            link_keys = self.link_keys,
            tip_keys = self.tip_keys,
            tables = self.tables,
        )
    }
}

/// The lines of a CSV output without its comment lines (`# gmsm: ...`, how the run ended).
pub fn csv_lines(text: &str) -> Vec<&str> {
    text.lines().filter(|l| !l.starts_with('#')).collect()
}
