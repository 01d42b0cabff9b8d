//! A validated mechanism: links, joints, inputs, probes and analysis settings, and the joint
//! equations they imply. Built from a scene file by [`crate::scene`].

use crate::inputs::Input;
use crate::joints::{Constraint, EndSlot, Equation, JointSet, Target};
use crate::link::{DPSI, H, LinkProps, NU, PSI, X, Y};

/// The energy columns of every run, `energy.NAME`, in output order.
pub const ENERGY_COLUMNS: [&str; 5] = ["kinetic", "strain", "potential", "input_work", "total"];

/// Time integrator of a dynamic analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Newmark `(a1, a2) = (γ, 2β)`; `(0.5, 0.5)` is the paper's average acceleration.
    Newmark {
        /// `a1 = γ`.
        a1: f64,
        /// `a2 = 2β`.
        a2: f64,
    },
    /// Generalized-α (Chung–Hulbert) in the Arnold–Brüls form, spectral radius `ρ∞`.
    GeneralizedAlpha {
        /// High-frequency spectral radius `ρ∞ ∈ [0, 1]`.
        rho_inf: f64,
    },
}

/// How many shooting subintervals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Subintervals {
    /// A fixed number.
    Count(usize),
    /// Chosen from the stiffness of the time-discrete u-ODE.
    Auto,
}

/// Analysis settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// Dynamic (time stepping) or static.
    pub dynamic: bool,
    /// End time, s.
    pub t_end: f64,
    /// Time step, s.
    pub dt: f64,
    /// Time integrator.
    pub integrator: Integrator,
    /// Shooting subintervals.
    pub subintervals: Subintervals,
    /// RK4 step in u.
    pub step: f64,
    /// Gravity, m/s².
    pub gravity: [f64; 2],
    /// How often a failed time step may be halved before the run stops (0: never).
    pub step_cuts: usize,
    /// Stop when the total energy grows by more than this fraction of the energy in play
    /// (0: never).
    pub energy_guard: f64,
}

/// A link and its initial placement (straight, at rest).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSpec {
    /// Name used in `LINK.start` / `LINK.end`.
    pub name: String,
    /// Position of `u = 0`.
    pub start: [f64; 2],
    /// Initial tangent angle, radians.
    pub angle: f64,
    /// Physical properties.
    pub props: LinkProps,
}

impl LinkSpec {
    /// Initial position of `u`.
    pub fn position(&self, u: f64) -> [f64; 2] {
        let l = self.props.length * u;
        [self.start[0] + l * self.angle.cos(), self.start[1] + l * self.angle.sin()]
    }

    /// Initial position of the start (`false`) or end (`true`).
    pub fn end_position(&self, at_end: bool) -> [f64; 2] {
        self.position(if at_end { 1.0 } else { 0.0 })
    }

    /// The straight, unloaded initial state at `u`.
    pub fn initial_state(&self, u: f64, q: &mut [f64]) {
        q.fill(0.0);
        let p = self.position(u);
        q[PSI] = self.angle;
        q[X] = p[0];
        q[Y] = p[1];
    }
}

/// A link end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EndRef {
    /// Link index.
    pub link: usize,
    /// `u = 1` when true.
    pub at_end: bool,
}

/// A value given in a scene: nothing, a constant, or an input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Load {
    /// Zero.
    None,
    /// A constant.
    Constant(f64),
    /// Input by index.
    Input(usize),
}

impl Load {
    fn target(self) -> Target {
        match self {
            Load::None => Target { is_load: true, ..Default::default() },
            Load::Constant(v) => Target { scale: v, is_load: true, ..Default::default() },
            Load::Input(i) => Target { scale: 1.0, input: Some(i), is_load: true, ..Default::default() },
        }
    }
}

/// Rotation condition of a ground joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GroundRotation {
    /// Angle kept at its initial value.
    Clamped,
    /// Free rotation: no moment.
    Pinned,
    /// Angle driven by an input: `ψ = ψ_initial + φ(t) − φ(0)`.
    Angle(usize),
    /// Torque applied by an input.
    Torque(usize),
}

/// Rotation of the link end on a slider.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SliderRotation {
    /// Pin on the slider block.
    Pinned,
    /// Rigidly attached to the (non-rotating) block.
    Clamped,
}

/// How link ends sit on a rigid plate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlateRotation {
    /// Angles between the ends kept.
    Clamped,
    /// Each end pinned to the plate.
    Revolute,
}

/// Joint kinds (paper Table 1 and Eq. 9).
#[derive(Debug, Clone, PartialEq)]
pub enum JointKind {
    /// Fixed to ground at `at`.
    Ground {
        /// Ground point.
        at: [f64; 2],
        /// Rotation condition.
        rotation: GroundRotation,
    },
    /// A free end with applied force and moment.
    Free {
        /// `[F_x, F_y]`.
        force: [Load; 2],
        /// Applied moment.
        moment: Load,
    },
    /// A massless slider on the line through `at` along `axis`.
    Slider {
        /// A point of the guide.
        at: [f64; 2],
        /// Unit guide direction.
        axis: [f64; 2],
        /// Pin or clamp on the block.
        rotation: SliderRotation,
        /// Applied force along the axis.
        force: Load,
    },
    /// A massless rigid plate joining link ends (a point joint when the ends coincide).
    Plate {
        /// Clamped or revolute ends.
        rotation: PlateRotation,
        /// Applied force.
        force: [Load; 2],
        /// Applied moment.
        moment: Load,
    },
}

/// A joint and the link ends it joins.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// Name.
    pub name: String,
    /// Kind and parameters.
    pub kind: JointKind,
    /// The link ends.
    pub ends: Vec<EndRef>,
}

/// A displacement held during the initial static solve and released at `t = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    /// The held link end.
    pub end: EndRef,
    /// Prescribed x displacement.
    pub dx: Option<f64>,
    /// Prescribed y displacement.
    pub dy: Option<f64>,
}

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
    /// x in the frame rotating with an input angle.
    XLocal,
    /// y in the frame rotating with an input angle (the spin-up tip deflection).
    YLocal,
    /// Axial extension `e`.
    E,
    /// Internal force along x.
    H,
    /// Internal force along y.
    Nu,
    /// Bending moment `EI ψ'/L`.
    Moment,
}

impl Quantity {
    /// The accepted names.
    pub const NAMES: &'static str = "x, y, psi, dx, dy, x_local, y_local, e, h, nu, moment";

    /// From its scene/CSV name.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "x" => Self::X,
            "y" => Self::Y,
            "psi" => Self::Psi,
            "dx" => Self::Dx,
            "dy" => Self::Dy,
            "x_local" => Self::XLocal,
            "y_local" => Self::YLocal,
            "e" => Self::E,
            "h" => Self::H,
            "nu" => Self::Nu,
            "moment" => Self::Moment,
            _ => return None,
        })
    }

    /// Its scene/CSV name.
    pub fn name(self) -> &'static str {
        match self {
            Self::X => "x",
            Self::Y => "y",
            Self::Psi => "psi",
            Self::Dx => "dx",
            Self::Dy => "dy",
            Self::XLocal => "x_local",
            Self::YLocal => "y_local",
            Self::E => "e",
            Self::H => "h",
            Self::Nu => "nu",
            Self::Moment => "moment",
        }
    }

    /// Needs a rotating frame.
    pub fn needs_frame(self) -> bool {
        matches!(self, Self::XLocal | Self::YLocal)
    }
}

/// A named probe.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// Name, the CSV column prefix.
    pub name: String,
    /// Where.
    pub point: ProbePoint,
    /// Input angle of the rotating frame, if any.
    pub frame: Option<usize>,
    /// What.
    pub quantities: Vec<Quantity>,
}

/// A validated mechanism.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Scene name.
    pub name: String,
    /// Scene description.
    pub description: String,
    /// Analysis settings.
    pub analysis: Analysis,
    /// Links.
    pub links: Vec<LinkSpec>,
    /// Joints.
    pub joints: Vec<JointSpec>,
    /// Inputs (same order as `input_names`).
    pub inputs: Vec<Input>,
    /// Input names.
    pub input_names: Vec<String>,
    /// Probes.
    pub probes: Vec<Probe>,
    /// Initial holds.
    pub holds: Vec<Hold>,
}

impl Model {
    /// Offset of each link's state in the stacked state, and the total dimension last.
    pub fn offsets(&self) -> Vec<usize> {
        let mut o = vec![0];
        for l in &self.links {
            o.push(o.last().unwrap() + l.props.dim());
        }
        o
    }

    /// The probe output columns, `probe.quantity`, in scene order.
    pub fn probe_columns(&self) -> Vec<String> {
        self.probes
            .iter()
            .flat_map(|p| p.quantities.iter().map(move |q| format!("{}.{}", p.name, q.name())))
            .collect()
    }

    /// Every output column of a run after `t`: the probe columns, then `energy.*`.
    pub fn output_columns(&self) -> Vec<String> {
        let mut columns = self.probe_columns();
        columns.extend(ENERGY_COLUMNS.iter().map(|e| format!("energy.{e}")));
        columns
    }

    /// Checks that `column` is one of [`output_columns`](Self::output_columns); the error lists
    /// them.
    pub fn check_column(&self, column: &str) -> Result<(), String> {
        let columns = self.output_columns();
        if columns.iter().any(|c| c == column) {
            Ok(())
        } else {
            Err(format!("no column \"{column}\"; columns: {}", columns.join(", ")))
        }
    }

    /// Stacked state dimension `Σ nᵢ`.
    pub fn state_dim(&self) -> usize {
        self.links.iter().map(|l| l.props.dim()).sum()
    }

    fn slot(&self, e: EndRef, offsets: &[usize]) -> EndSlot {
        let p = &self.links[e.link].props;
        EndSlot {
            link: e.link,
            at_end: e.at_end,
            offset: offsets[e.link],
            length: p.length,
            ei: p.ei,
            ea: p.ea,
            rho_a: p.rho_a,
        }
    }

    /// Initial tangent angle at a link end.
    fn angle_at(&self, e: EndRef) -> f64 {
        self.links[e.link].angle
    }

    /// The equations joint `j` contributes (paper Table 1 and Eq. 9, module docs of
    /// [`crate::joints`] for the sign convention).
    pub fn joint_equations(&self, j: usize) -> Vec<Equation> {
        let offsets = self.offsets();
        let joint = &self.joints[j];
        let slots: Vec<EndSlot> = joint.ends.iter().map(|&e| self.slot(e, &offsets)).collect();
        let mut eqs = Vec::new();
        let mut push = |constraint: Constraint, target: Target, label: &'static str| {
            eqs.push(Equation { constraint, target, joint: j, label });
        };
        let comp = |end: EndSlot, comp: usize| Constraint::Component { end, comp, factor: 1.0 };
        let first = slots[0];
        match &joint.kind {
            JointKind::Ground { at, rotation } => {
                for (k, &s) in slots.iter().enumerate() {
                    push(comp(s, X), Target::constant(at[0]), "x fixed");
                    push(comp(s, Y), Target::constant(at[1]), "y fixed");
                    let psi0 = self.angle_at(joint.ends[k]);
                    match rotation {
                        GroundRotation::Clamped => {
                            push(comp(s, PSI), Target::constant(psi0), "angle clamped")
                        }
                        GroundRotation::Pinned => {
                            push(comp(s, DPSI), Target::constant(0.0), "no moment (pin)")
                        }
                        GroundRotation::Angle(i) => push(
                            comp(s, PSI),
                            Target {
                                base: psi0,
                                scale: 1.0,
                                input: Some(*i),
                                from_start: true,
                                is_load: false,
                            },
                            "angle input",
                        ),
                        GroundRotation::Torque(_) if k > 0 => push(
                            Constraint::AngleDiff { end: s, reference: first },
                            Target::constant(psi0 - self.angle_at(joint.ends[0])),
                            "angle kept on the hub",
                        ),
                        GroundRotation::Torque(i) => push(
                            Constraint::MomentSum { ends: slots.clone() },
                            Load::Input(*i).target(),
                            "torque input",
                        ),
                    }
                }
            }
            JointKind::Free { force, moment } => {
                push(Constraint::ForceSum { ends: slots.clone(), comp: H }, force[0].target(), "force x");
                push(Constraint::ForceSum { ends: slots.clone(), comp: NU }, force[1].target(), "force y");
                push(Constraint::MomentSum { ends: slots.clone() }, moment.target(), "moment");
            }
            JointKind::Slider { at, axis, rotation, force } => {
                push(
                    Constraint::OnLine { end: first, point: *at, dir: *axis },
                    Target::constant(0.0),
                    "on the guide",
                );
                push(
                    Constraint::ForceAlong { end: first, dir: *axis },
                    force.target(),
                    "force along the guide",
                );
                match rotation {
                    SliderRotation::Pinned => {
                        push(comp(first, DPSI), Target::constant(0.0), "no moment (pin)")
                    }
                    SliderRotation::Clamped => push(
                        comp(first, PSI),
                        Target::constant(self.angle_at(joint.ends[0])),
                        "angle clamped",
                    ),
                }
            }
            JointKind::Plate { rotation, force, moment } => {
                let p0 = self.links[first.link].end_position(first.at_end);
                let geometry: Vec<(f64, f64)> = joint
                    .ends
                    .iter()
                    .map(|e| {
                        let p = self.links[e.link].end_position(e.at_end);
                        ((p[0] - p0[0]).hypot(p[1] - p0[1]), (p[1] - p0[1]).atan2(p[0] - p0[0]))
                    })
                    .collect();
                let scale = self.links.iter().map(|l| l.props.length).fold(0.0, f64::max);
                let frame = (1..slots.len()).find(|&k| geometry[k].0 > 1e-9 * scale);
                let psi_ref = self.angle_at(joint.ends[0]);
                match (rotation, frame) {
                    (PlateRotation::Clamped, _) | (PlateRotation::Revolute, None) => {
                        for k in 1..slots.len() {
                            let (d, a) = geometry[k];
                            let (d, beta) = if d > 1e-9 * scale { (d, a - psi_ref) } else { (0.0, 0.0) };
                            for (axis, label) in [(0, "rigid offset x"), (1, "rigid offset y")] {
                                push(
                                    Constraint::RigidOffset {
                                        end: slots[k],
                                        reference: first,
                                        d,
                                        beta,
                                        axis,
                                    },
                                    Target::constant(0.0),
                                    label,
                                );
                            }
                        }
                    }
                    (PlateRotation::Revolute, Some(f)) => {
                        push(
                            Constraint::Distance { end: slots[f], reference: first, d: geometry[f].0 },
                            Target::constant(0.0),
                            "distance kept",
                        );
                        for k in (1..slots.len()).filter(|&k| k != f) {
                            let (d, a) = geometry[k];
                            let (ratio, theta) = (d / geometry[f].0, a - geometry[f].1);
                            for (axis, label) in [(0, "rigid plate x"), (1, "rigid plate y")] {
                                push(
                                    Constraint::RigidFrame {
                                        end: slots[k],
                                        reference: first,
                                        frame: slots[f],
                                        ratio,
                                        theta,
                                        axis,
                                    },
                                    Target::constant(0.0),
                                    label,
                                );
                            }
                        }
                    }
                }
                match rotation {
                    PlateRotation::Clamped => {
                        for k in 1..slots.len() {
                            push(
                                Constraint::AngleDiff { end: slots[k], reference: first },
                                Target::constant(self.angle_at(joint.ends[k]) - psi_ref),
                                "angle kept",
                            );
                        }
                    }
                    PlateRotation::Revolute => {
                        for &s in &slots {
                            push(comp(s, DPSI), Target::constant(0.0), "no moment (pin)");
                        }
                    }
                }
                push(
                    Constraint::ForceSum { ends: slots.clone(), comp: H },
                    force[0].target(),
                    "force balance x",
                );
                push(
                    Constraint::ForceSum { ends: slots.clone(), comp: NU },
                    force[1].target(),
                    "force balance y",
                );
                // A point pin has no moment equation: with every ψ' = 0 it would read 0 = 0.
                if *rotation == PlateRotation::Clamped || frame.is_some() {
                    push(Constraint::MomentSum { ends: slots.clone() }, moment.target(), "moment balance");
                }
            }
        }
        for (k, &s) in slots.iter().enumerate() {
            if self.links[joint.ends[k].link].props.stretch {
                if s.at_end {
                    push(Constraint::AxialEnd { end: s }, Target::constant(0.0), "axial force");
                } else {
                    push(Constraint::AxialStart { end: s }, Target::constant(0.0), "e(0) = 0");
                }
            }
        }
        eqs
    }

    /// All joint equations.
    pub fn joint_set(&self) -> JointSet {
        let eqs = (0..self.joints.len()).flat_map(|j| self.joint_equations(j)).collect();
        JointSet::new(self.state_dim(), eqs)
    }

    /// The joint set with the initial holds in force: each held displacement replaces the
    /// force balance of the joint at that end in the same direction. An error names a hold
    /// whose joint has no such balance (a ground joint fixes the end already).
    pub fn held_joint_set(&self) -> Result<JointSet, String> {
        let mut set = self.joint_set();
        let offsets = self.offsets();
        for h in &self.holds {
            let j = self
                .joints
                .iter()
                .position(|j| j.ends.contains(&h.end))
                .ok_or_else(|| "held end is not attached to a joint".to_string())?;
            let slot = self.slot(h.end, &offsets);
            let p0 = self.links[h.end.link].end_position(h.end.at_end);
            for (delta, comp, pos, label) in [(h.dx, H, X, "held x"), (h.dy, NU, Y, "held y")] {
                let Some(delta) = delta else { continue };
                let k = set
                    .equations()
                    .iter()
                    .position(|e| {
                        e.joint == j
                            && matches!(&e.constraint, Constraint::ForceSum { comp: c, .. } if *c == comp)
                    })
                    .ok_or_else(|| {
                        format!(
                            "joint \"{}\" has no force balance along {} to replace with a held displacement",
                            self.joints[j].name,
                            if comp == H { "x" } else { "y" }
                        )
                    })?;
                let idx = if comp == H { 0 } else { 1 };
                let target =
                    Target { base: p0[idx], scale: delta, input: None, from_start: false, is_load: true };
                set.set_target(k, target, Constraint::Component { end: slot, comp: pos, factor: 1.0 }, label);
            }
        }
        Ok(set)
    }
}
