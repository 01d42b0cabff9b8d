//! Probes: named points of links and the quantities recorded there.

/// A point on a link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbePoint {
    /// Link index.
    pub link: usize,
    /// Arc-length parameter in [0, 1].
    pub u: f64,
}

/// What a probe reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Global x.
    X,
    /// Global y.
    Y,
    /// Tangent angle.
    Psi,
    /// x displacement from the initial position.
    Dx,
    /// y displacement from the initial position.
    Dy,
    /// x in the frame of a hub (turning with its input angle or its link).
    XLocal,
    /// y in the frame of a hub (the spin-up tip deflection, a robot arm's).
    YLocal,
    /// Axial extension `e`.
    E,
    /// Internal force along x.
    H,
    /// Internal force along y.
    Nu,
    /// Bending moment `EI (ψ' − ψ₀')/L`, counter-clockwise positive (what the part beyond `u`
    /// exerts on the part before it).
    Moment,
    /// Axial force `N = h cos ψ + ν sin ψ`, tension positive.
    Axial,
    /// Shear force `Q = ν cos ψ − h sin ψ`: along the left normal, on the part before `u`.
    Shear,
    /// Normal stress at the left outer fibre, `N/A − m c/I` (Pa).
    StressLeft,
    /// Normal stress at the right outer fibre, `N/A + m c/I` (Pa).
    StressRight,
    /// The larger outer-fibre stress magnitude, `|N|/A + |m| c/I` (Pa).
    Stress,
    /// Transverse deflection from the chord between the link's ends (to the left of the chord
    /// from start to end positive): the flexible slider crank's mid-span deflection.
    Deflection,
}

/// Every quantity with its scene and column name, in the order the docs list them.
const NAMES: [(Quantity, &str); 17] = [
    (Quantity::X, "x"),
    (Quantity::Y, "y"),
    (Quantity::Psi, "psi"),
    (Quantity::Dx, "dx"),
    (Quantity::Dy, "dy"),
    (Quantity::XLocal, "x_local"),
    (Quantity::YLocal, "y_local"),
    (Quantity::E, "e"),
    (Quantity::H, "h"),
    (Quantity::Nu, "nu"),
    (Quantity::Moment, "moment"),
    (Quantity::Axial, "axial"),
    (Quantity::Shear, "shear"),
    (Quantity::Stress, "stress"),
    (Quantity::StressLeft, "stress_left"),
    (Quantity::StressRight, "stress_right"),
    (Quantity::Deflection, "deflection"),
];

impl Quantity {
    /// The accepted names, for messages: `x, y, psi, …`.
    pub fn names() -> String {
        NAMES.iter().map(|(_, n)| *n).collect::<Vec<_>>().join(", ")
    }

    /// From its scene/CSV name.
    pub fn parse(s: &str) -> Option<Self> {
        NAMES.iter().find(|(_, n)| *n == s).map(|(q, _)| *q)
    }

    /// Its scene/CSV name.
    pub fn name(self) -> &'static str {
        NAMES.iter().find(|(q, _)| *q == self).map_or("?", |(_, n)| n)
    }

    /// Needs a section's outer fibre (a rectangle, or `c` given).
    pub fn needs_fibre(self) -> bool {
        matches!(self, Self::Stress | Self::StressLeft | Self::StressRight)
    }

    /// Needs a rotating frame.
    pub fn needs_frame(self) -> bool {
        matches!(self, Self::XLocal | Self::YLocal)
    }
}

/// The rotating frame of `x_local` / `y_local`: a hub's, turning about its ground point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeFrame {
    /// The hub's ground point: the frame's origin.
    pub origin: nalgebra::Point2<f64>,
    /// What turns it.
    pub turn: FrameTurn,
}

/// What turns a probe's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrameTurn {
    /// An angle input, by index: the frame turns by `φ(t) − φ(0)`.
    Input(usize),
    /// The tangent of a link end at a torque-driven or free hub: the frame turns with it.
    End {
        /// The link end.
        link: usize,
        /// `u = 1` when true.
        at_end: bool,
        /// Its tangent angle at assembly.
        psi0: f64,
    },
}

/// A named probe.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// Name, the CSV column prefix.
    pub name: String,
    /// Where.
    pub point: ProbePoint,
    /// The rotating frame of `x_local` / `y_local`, if any.
    pub frame: Option<ProbeFrame>,
    /// What.
    pub quantities: Vec<Quantity>,
}

impl Probe {
    /// The output column of one of its quantities: `PROBE.QUANTITY`.
    pub fn column(&self, q: Quantity) -> String {
        format!("{}.{}", self.name, q.name())
    }
}
