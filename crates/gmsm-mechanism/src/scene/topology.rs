//! The mechanism as a whole: every link reaches ground, every joint brings the equations its
//! ends need, and every hold replaces an equation that exists.

use super::check::Validator;
use super::error::SceneError;
use crate::joints::{JointSet, check_equation_counts};
use crate::model::Model;

impl Validator<'_> {
    pub(super) fn topology(&self, m: &Model) -> Result<(), SceneError> {
        let floating = floating_links(m);
        if !floating.is_empty() {
            let message =
                format!("links {floating:?} are not connected to ground (add a ground or slider joint)");
            return Err(self.err("joints", "kind", message));
        }
        check_equation_counts(m).map_err(|e| SceneError::count(self.file, e))?;
        if let Err(message) = JointSet::held(m) {
            return Err(self.err("initial.hold", "at", message));
        }
        Ok(())
    }
}

/// The links of groups that no grounding joint (ground or slider) reaches: union-find over the
/// links joined by each joint.
fn floating_links(m: &Model) -> Vec<&str> {
    fn find(p: &mut [usize], i: usize) -> usize {
        let mut r = i;
        while p[r] != r {
            r = p[r];
        }
        p[i] = r;
        r
    }
    let mut parent: Vec<usize> = (0..m.links.len()).collect();
    let mut grounded = vec![false; m.links.len()];
    for j in &m.joints {
        let first = j.ends[0].link;
        for e in &j.ends[1..] {
            let (a, b) = (find(&mut parent, first), find(&mut parent, e.link));
            parent[a] = b;
        }
        if j.kind.is_grounding() {
            grounded[first] = true;
        }
    }
    let mut root_grounded = vec![false; m.links.len()];
    for i in 0..m.links.len() {
        if grounded[i] {
            let r = find(&mut parent, i);
            root_grounded[r] = true;
        }
    }
    (0..m.links.len())
        .filter(|&i| {
            let r = find(&mut parent, i);
            !root_grounded[r]
        })
        .map(|i| m.links[i].name.as_str())
        .collect()
}
