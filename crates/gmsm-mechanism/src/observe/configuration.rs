//! What the observables read of a mechanism's configuration: statics and time stepping each
//! provide it.

use crate::grid::LinkProfile;

/// Velocities of one link on the half-step grid: `ẋ`, `ẏ`, `ψ̇`.
#[derive(Debug, Clone, Copy)]
pub struct LinkVelocity<'a> {
    /// `ẋ` per point.
    pub x: &'a [f64],
    /// `ẏ` per point.
    pub y: &'a [f64],
    /// `ψ̇` per point.
    pub psi: &'a [f64],
}

/// What the observables read of a mechanism's configuration.
pub trait Configuration {
    /// The state of link `link` along `u`.
    fn profile(&self, link: usize) -> &LinkProfile;

    /// Its velocities; `None` at rest (statics).
    fn velocity(&self, link: usize) -> Option<LinkVelocity<'_>>;

    /// RK4 steps over a link, `N m`: the full grid the profiles interpolate between.
    fn grid_steps(&self) -> usize;

    /// The velocities of the lumped coordinates ([`crate::joints::Lumped`]); empty at rest.
    fn lumped_velocities(&self) -> Vec<f64> {
        Vec::new()
    }

    /// The links' states at `u = 0` and `u = 1`, stacked in link order.
    fn boundary_states(&self, links: usize) -> (Vec<f64>, Vec<f64>) {
        let stack = |at_end| (0..links).flat_map(|i| self.profile(i).end(at_end).to_vec()).collect();
        (stack(false), stack(true))
    }
}
