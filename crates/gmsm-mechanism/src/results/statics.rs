//! A static solve's result: outputs, deformed shapes with section forces, reactions, stability;
//! and how it is written (CSV, JSON).

use serde::Serialize;

use super::csv::csv_number;

/// The result of a static solve.
#[derive(Debug, Clone)]
pub struct StaticResult {
    /// Converged shooting unknowns.
    pub unknowns: Vec<f64>,
    /// Probe values (`probe.quantity`, value).
    pub probes: Vec<(String, f64)>,
    /// Strain energy, J.
    pub strain_energy: f64,
    /// Wall time, s.
    pub wall_time: f64,
    /// Every link's deformed shape and section forces along it.
    pub shapes: Vec<LinkShape>,
    /// What each ground joint and slider exerts on the links.
    pub reactions: Vec<Reaction>,
    /// Each joint's stops: where its coordinate came to rest and what the stop pushes with.
    pub stops: Vec<StopState>,
    /// Each touching end's contact: its gap and the obstacle's normal force.
    pub contacts: Vec<ContactState>,
    /// The scene's obstacles, to draw beside the shape.
    pub obstacles: Vec<ObstacleView>,
    /// Newton's work: iterations summed over the load steps, and the load steps (1 when the
    /// full load converged at once).
    pub newton_iterations: usize,
    /// Load steps of the continuation.
    pub load_steps: usize,
    /// The equilibrium's unstable directions (eigenvalues `ω² < 0` of the linearised
    /// mechanism, [`crate::modes`]): 0 stable; `None` when they could not be counted.
    pub unstable: Option<usize>,
    /// Why `unstable` is `None`: not asked (`analysis.stability = false`), too large to count,
    /// or the count failed.
    pub stability_note: Option<String>,
}

/// A link's deformed shape at the RK4 grid points (a point load's `u` twice: below, then above).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct LinkShape {
    /// The link's name.
    pub link: String,
    /// Arc-length parameter.
    pub u: Vec<f64>,
    /// Position, m.
    pub x: Vec<f64>,
    /// .
    pub y: Vec<f64>,
    /// Tangent angle, rad.
    pub psi: Vec<f64>,
    /// Axial force, N (tension positive).
    pub axial: Vec<f64>,
    /// Shear force along the left normal, N.
    pub shear: Vec<f64>,
    /// Bending moment, N m (counter-clockwise).
    pub moment: Vec<f64>,
    /// The larger outer-fibre stress magnitude, Pa (empty when the section has no fibre).
    pub stress: Vec<f64>,
    /// The unstressed position at the same `u`, m: the undeformed link to draw beside it.
    pub x0: Vec<f64>,
    /// .
    pub y0: Vec<f64>,
}

/// The force and moment a ground joint or slider exerts on the link ends it holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reaction {
    /// The joint's name.
    pub joint: String,
    /// `[F_x, F_y]`, N.
    pub force: [f64; 2],
    /// `M`, N m (counter-clockwise).
    pub moment: f64,
}

/// A joint's stops at an equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StopState {
    /// The joint's name.
    pub joint: String,
    /// Its coordinate from assembly: an angle (rad) or a slider's travel (m).
    pub travel: f64,
    /// What the stop exerts: a moment (N m, counter-clockwise; on a pin's second end) or a
    /// force along the slider's axis (N); 0 while open.
    pub reaction: f64,
    /// `"lower"` or `"upper"` where the coordinate rests on a limit, `"open"` between.
    pub at: &'static str,
    /// An angle and a moment (a ground joint's or a pin's stops), or a slider's travel and force.
    pub angular: bool,
}

/// An obstacle's shape as the outputs give it (`kind` `"line"` or `"circle"`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum ObstacleView {
    /// A line through `point` with `normal` towards the free side.
    Line {
        /// Its name.
        name: String,
        /// A point of it, m.
        point: [f64; 2],
        /// Unit normal.
        normal: [f64; 2],
    },
    /// A circle.
    Circle {
        /// Its name.
        name: String,
        /// Its centre, m.
        center: [f64; 2],
        /// Its radius, m.
        radius: f64,
    },
}

/// A free end's contact with an obstacle at an equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactState {
    /// The free joint's name.
    pub joint: String,
    /// The obstacle's name.
    pub obstacle: String,
    /// The gap, m (0 in contact).
    pub gap: f64,
    /// The obstacle's force on the end along the surface's normal, N (0 while apart).
    pub force: f64,
    /// The end's position, m.
    pub point: [f64; 2],
    /// Whether the end rests on the obstacle.
    pub touching: bool,
    /// How deep the end's link reaches into the obstacle anywhere along it, m (0 when it stays
    /// out): only the end's contact is modelled, so a link crossing the obstacle is not held
    /// by it, and the summary warns.
    pub penetration: f64,
    /// Coulomb's coefficient with the obstacle (0: frictionless).
    pub mu: f64,
    /// The friction force on the end along the surface's tangent `(−n_y, n_x)`, N (0 while
    /// apart or frictionless).
    pub friction: f64,
    /// How far the end has slid along the surface from where it touched, m (0 frictionless).
    pub slip: f64,
    /// Whether friction holds the end where it stuck (touching, the force within `μ N`).
    pub sticking: bool,
    /// How much of the link lies along the obstacle from the end, m: 0 at a point contact or
    /// apart; `None` where the end keeps a point contact (`gmsm check` says why).
    pub lying: Option<f64>,
    /// Where the link leaves the obstacle, `u` along it (the end's own at a point contact).
    pub lift_off_u: Option<f64>,
}

impl StopState {
    /// The units of `travel` and `reaction`.
    pub fn units(&self) -> (&'static str, &'static str) {
        if self.angular { ("rad", "N m") } else { ("m", "N") }
    }
}

impl StaticResult {
    /// A probe value by column name.
    pub fn probe(&self, name: &str) -> Option<f64> {
        self.probes.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }

    /// The labelled scalar outputs: the probe columns, then `JOINT.Fx`, `JOINT.Fy`, `JOINT.M`
    /// of every reaction, `JOINT.travel` and `JOINT.stop` of every joint with stops, then
    /// `energy.strain`.
    pub fn outputs(&self) -> Vec<(String, f64)> {
        let mut out = self.probes.clone();
        for r in &self.reactions {
            out.push((format!("{}.Fx", r.joint), r.force[0]));
            out.push((format!("{}.Fy", r.joint), r.force[1]));
            out.push((format!("{}.M", r.joint), r.moment));
        }
        for s in &self.stops {
            out.push((format!("{}.travel", s.joint), s.travel));
            out.push((format!("{}.stop", s.joint), s.reaction));
        }
        for c in &self.contacts {
            out.push((format!("{}.gap", c.joint), c.gap));
            out.push((format!("{}.contact", c.joint), c.force));
            if let Some(length) = c.lying {
                out.push((format!("{}.lying", c.joint), length));
            }
            if c.mu > 0.0 {
                out.push((format!("{}.friction", c.joint), c.friction));
                out.push((format!("{}.slip", c.joint), c.slip));
            }
        }
        out.push(("energy.strain".into(), self.strain_energy));
        out
    }

    /// CSV text: the labelled outputs ([`Self::outputs`]) as columns, then one row of values.
    pub fn to_csv(&self) -> String {
        let outputs = self.outputs();
        let header: Vec<&str> = outputs.iter().map(|(k, _)| k.as_str()).collect();
        let values: Vec<String> = outputs.iter().map(|(_, v)| csv_number(*v)).collect();
        format!("{}\n{}\n", header.join(","), values.join(","))
    }

    /// The deformed shapes as CSV: `link,u,x,y,psi,axial,shear,moment,stress` (stress empty
    /// where the section has no outer fibre), one line per point.
    pub fn shapes_csv(&self) -> String {
        let mut s = String::from("link,u,x,y,psi,axial,shear,moment,stress\n");
        for l in &self.shapes {
            for k in 0..l.u.len() {
                let values = [l.u[k], l.x[k], l.y[k], l.psi[k], l.axial[k], l.shear[k], l.moment[k]];
                let line: Vec<String> = values.iter().map(|v| csv_number(*v)).collect();
                let stress = l.stress.get(k).map_or(String::new(), |v| csv_number(*v));
                s.push_str(&format!("{},{},{stress}\n", l.link, line.join(",")));
            }
        }
        s
    }

    /// JSON: `{"outputs": {name: value}, "reactions": [...], "stops": [...], "contacts": [...],
    /// "obstacles": [...] (where there are any), "shapes": [...], "strain_energy",
    /// "newton_iterations", "load_steps", "wall_time"}`.
    pub fn to_json(&self) -> String {
        #[derive(Serialize)]
        struct Doc<'a> {
            outputs: serde_json::Map<String, serde_json::Value>,
            reactions: &'a [Reaction],
            #[serde(skip_serializing_if = "<[StopState]>::is_empty")]
            stops: &'a [StopState],
            #[serde(skip_serializing_if = "<[ContactState]>::is_empty")]
            contacts: &'a [ContactState],
            #[serde(skip_serializing_if = "<[ObstacleView]>::is_empty")]
            obstacles: &'a [ObstacleView],
            shapes: &'a [LinkShape],
            strain_energy: f64,
            newton_iterations: usize,
            load_steps: usize,
            unstable: Option<usize>,
            #[serde(skip_serializing_if = "Option::is_none")]
            stability_note: Option<&'a str>,
            wall_time: f64,
        }
        let outputs = self.outputs().into_iter().map(|(k, v)| (k, serde_json::json!(v))).collect();
        let doc = Doc {
            outputs,
            reactions: &self.reactions,
            stops: &self.stops,
            contacts: &self.contacts,
            obstacles: &self.obstacles,
            shapes: &self.shapes,
            strain_energy: self.strain_energy,
            newton_iterations: self.newton_iterations,
            load_steps: self.load_steps,
            unstable: self.unstable,
            stability_note: self.stability_note.as_deref(),
            wall_time: self.wall_time,
        };
        let mut text = serde_json::to_string_pretty(&doc).expect("a static result serializes to JSON");
        text.push('\n');
        text
    }
}
