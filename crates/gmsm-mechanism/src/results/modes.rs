//! Natural frequencies and mode shapes ([`crate::modes`]) and how they are written.

use serde::Serialize;

use super::csv::csv_number;

/// What an eigenvalue `ω²` of the linearised mechanism is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeKind {
    /// A vibration, `ω² > 0`.
    Elastic,
    /// The links move as rigid bodies: without stiffness (`ω² = 0`: a free body's, a
    /// mechanism's free motion), or restored by gravity, loads or springs and not by the links'
    /// elasticity (a pendulum's swing: its links' strain energy under a thousandth of the
    /// mode's).
    Rigid,
    /// `ω² < 0`: a direction in which the equilibrium is unstable.
    Unstable,
}

impl ModeKind {
    /// Lower-case name, as the outputs write it.
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::Elastic => "elastic",
            ModeKind::Rigid => "rigid",
            ModeKind::Unstable => "unstable",
        }
    }
}

/// One link's part of a mode shape at the RK4 grid points, scaled so that the mode's largest
/// displacement (or rotation times the link's length) is 1.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ModeShape {
    /// The link's name.
    pub link: String,
    /// Arc-length parameter.
    pub u: Vec<f64>,
    /// Displacement along x, per unit of the mode.
    pub dx: Vec<f64>,
    /// Displacement along y.
    pub dy: Vec<f64>,
    /// Rotation of the tangent, rad.
    pub dpsi: Vec<f64>,
}

/// One mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// The eigenvalue `ω²`, 1/s².
    pub omega2: f64,
    /// `sign(ω²) √|ω²| / 2π`, Hz: the natural frequency, or for an unstable direction minus
    /// the growth rate over 2π.
    pub frequency: f64,
    /// What it is.
    pub kind: ModeKind,
    /// Its shape along every link.
    pub shapes: Vec<ModeShape>,
}

/// The lowest modes about a static equilibrium, and the equilibrium's stability.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModesResult {
    /// The scene's name.
    pub scene: String,
    /// Ascending in `ω²`.
    pub modes: Vec<Mode>,
    /// Unstable directions of the equilibrium: eigenvalues `ω² < 0` (the negative eigenvalues
    /// of the tangent stiffness). 0: stable.
    pub unstable: usize,
    /// Complex eigenvalues `ω²` (of non-conservative loads: followers, pressure), counted apart.
    pub complex: usize,
    /// Why fewer modes than asked are here: the next one's solve failed (the ones below it are
    /// good).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped: Option<String>,
    /// The state the modes are about, in words.
    pub linearised_about: String,
    /// What a reader of these modes must know: a scene that moves, whose modes about rest are
    /// not those of its motion.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    /// Wall time, s (the equilibrium's solve included).
    pub wall_time: f64,
}

impl ModesResult {
    /// The frequencies, Hz, ascending.
    pub fn frequencies(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.frequency).collect()
    }

    /// CSV: `mode,omega2,frequency,kind`, one line per mode (numbered from 1).
    pub fn to_csv(&self) -> String {
        let mut s = String::from("mode,omega2,frequency,kind\n");
        for (i, m) in self.modes.iter().enumerate() {
            s.push_str(&format!(
                "{},{},{},{}\n",
                i + 1,
                csv_number(m.omega2),
                csv_number(m.frequency),
                m.kind.name()
            ));
        }
        s
    }

    /// The shapes as CSV: `mode,link,u,dx,dy,dpsi`.
    pub fn shapes_csv(&self) -> String {
        let mut s = String::from("mode,link,u,dx,dy,dpsi\n");
        for (i, m) in self.modes.iter().enumerate() {
            for sh in &m.shapes {
                for k in 0..sh.u.len() {
                    let v = [sh.u[k], sh.dx[k], sh.dy[k], sh.dpsi[k]].map(csv_number);
                    s.push_str(&format!("{},{},{}\n", i + 1, sh.link, v.join(",")));
                }
            }
        }
        s
    }

    /// JSON: the whole result, shapes included.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string(self).expect("modes serialize to JSON");
        s.push('\n');
        s
    }
}
