//! An equilibrium path's result ([`crate::path`]): its points with their stability, limit and
//! bifurcation points; and how it is written (CSV, JSON, the shapes of its marked points).

use serde::Serialize;

use super::csv::csv_number;
use super::statics::StaticResult;

/// What a path point is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PointKind {
    /// An ordinary point.
    Regular,
    /// A limit point: `dλ/ds = 0` (a load maximum or minimum).
    Limit,
    /// A bifurcation: the unstable count changes while `λ` goes on.
    Bifurcation,
    /// The first point.
    Start,
    /// The last point.
    End,
    /// A stop or a contact closes or opens here: the path has a corner, and the point's
    /// tangent, slope and unstable count are those of the side it goes on to.
    Contact,
}

impl PointKind {
    /// Lower-case name, as the outputs write it.
    pub fn name(self) -> &'static str {
        match self {
            PointKind::Regular => "regular",
            PointKind::Limit => "limit",
            PointKind::Bifurcation => "bifurcation",
            PointKind::Start => "start",
            PointKind::End => "end",
            PointKind::Contact => "contact",
        }
    }
}

/// One equilibrium of the path.
#[derive(Debug, Clone)]
pub struct PathPoint {
    /// The load factor.
    pub lambda: f64,
    /// What it is.
    pub kind: PointKind,
    /// Unstable directions (`None`: not counted).
    pub unstable: Option<usize>,
    /// `dλ/ds` of the unit tangent (scaled unknowns): its sign change marks a limit point.
    pub slope: f64,
    /// The equilibrium: outputs, shapes, reactions, strain energy.
    pub equilibrium: StaticResult,
}

/// An equilibrium path.
#[derive(Debug, Clone)]
pub struct PathResult {
    /// The scene's name.
    pub scene: String,
    /// In path order (a located limit or bifurcation point in its place).
    pub points: Vec<PathPoint>,
    /// Why it ended: the end value, the point count, the output bound, or a failure.
    pub stop: String,
    /// Newton iterations over the path.
    pub newton_iterations: usize,
    /// Wall time, s.
    pub wall_time: f64,
}

impl PathResult {
    /// The columns of [`to_csv`](Self::to_csv).
    pub fn columns(&self) -> Vec<String> {
        let mut c = vec!["lambda".to_string()];
        if let Some(p) = self.points.first() {
            c.extend(p.equilibrium.outputs().into_iter().map(|(k, _)| k));
        }
        c.extend(["unstable".to_string(), "kind".to_string()]);
        c
    }

    /// The output `name` along the path.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        if name == "lambda" {
            return Some(self.points.iter().map(|p| p.lambda).collect());
        }
        self.points
            .iter()
            .map(|p| p.equilibrium.outputs().into_iter().find(|(k, _)| k == name).map(|(_, v)| v))
            .collect()
    }

    /// CSV: `lambda`, every output, `unstable` (empty when not counted), `kind`.
    pub fn to_csv(&self) -> String {
        let mut s = self.columns().join(",");
        s.push('\n');
        for p in &self.points {
            let mut line = vec![csv_number(p.lambda)];
            line.extend(p.equilibrium.outputs().into_iter().map(|(_, v)| csv_number(v)));
            line.push(p.unstable.map_or(String::new(), |n| n.to_string()));
            line.push(p.kind.name().to_string());
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }

    /// The deformed shapes of the start, limit, bifurcation, contact and end points as CSV: `point`
    /// (its row, from 0), then the columns of [`StaticResult::shapes_csv`].
    pub fn shapes_csv(&self) -> String {
        let mut s = String::from("point,link,u,x,y,psi,axial,shear,moment,stress\n");
        for (i, p) in self.points.iter().enumerate().filter(|(_, p)| p.kind != PointKind::Regular) {
            for line in p.equilibrium.shapes_csv().lines().skip(1) {
                s.push_str(&format!("{i},{line}\n"));
            }
        }
        s
    }

    /// JSON: `{"scene", "columns", "rows", "kinds", "unstable", "stop", "newton_iterations",
    /// "wall_time"}`.
    pub fn to_json(&self) -> String {
        #[derive(Serialize)]
        struct Doc<'a> {
            scene: &'a str,
            columns: Vec<String>,
            rows: Vec<Vec<f64>>,
            kinds: Vec<&'static str>,
            unstable: Vec<Option<usize>>,
            stop: &'a str,
            newton_iterations: usize,
            wall_time: f64,
        }
        let mut columns = self.columns();
        columns.truncate(columns.len() - 2);
        let rows = self
            .points
            .iter()
            .map(|p| {
                std::iter::once(p.lambda).chain(p.equilibrium.outputs().into_iter().map(|(_, v)| v)).collect()
            })
            .collect();
        let doc = Doc {
            scene: &self.scene,
            columns,
            rows,
            kinds: self.points.iter().map(|p| p.kind.name()).collect(),
            unstable: self.points.iter().map(|p| p.unstable).collect(),
            stop: &self.stop,
            newton_iterations: self.newton_iterations,
            wall_time: self.wall_time,
        };
        let mut s = serde_json::to_string(&doc).expect("a path serializes to JSON");
        s.push('\n');
        s
    }
}
