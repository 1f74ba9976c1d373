//! One module per group of subcommands.

pub(crate) mod controller_choice;
pub(crate) mod freq;
pub(crate) mod kinematics;
pub(crate) mod montecarlo;
pub(crate) mod pareto;
pub(crate) mod reproduce;
pub(crate) mod simulate;
pub(crate) mod step;
pub(crate) mod tune;
pub(crate) mod tune_plant;
