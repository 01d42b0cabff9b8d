//! The integration tests, in one binary: each file a module (one link and one compile of the
//! shared helpers in `common.rs`, where a binary per file linked the library 32 times).

mod common;

mod bistable_beam;
mod bodies;
mod cli;
mod cli_fuzz;
mod compliant_guide;
mod contact;
mod curved_links;
mod distributed_loads;
mod docs;
mod elastica;
mod energy_audit;
mod error_estimate;
mod extrapolate;
mod follower;
mod four_bar;
mod holds;
mod impacts;
mod initial_velocity;
mod inputs;
mod link_options;
mod load_paths;
mod lying;
mod modes;
mod nothing_lost;
mod paths_through_contact;
mod pendulum;
mod point_loads;
mod reactions;
mod rigid;
mod robot_arm;
mod section_forces;
mod shifted_march;
mod slider_crank;
mod spin_up;
mod springs;
mod statics;
mod stiff;
mod stops;
mod strips;
mod tapered;
mod timoshenko;
mod tolerance;
mod very_flexible;
