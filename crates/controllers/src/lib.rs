#![doc = include_str!("../README.md")]
#![no_std]

pub mod adrc;
mod error;
pub mod fopid;
mod paper;
pub mod pid;

pub use adrc::LinearAdrc;
pub use error::{ControllerError, Result};
pub use fopid::{
    FractionalPid, OUSTALOUP_MAX_ORDER, OUSTALOUP_MAX_SECTIONS, Oustaloup, OustaloupBand,
};
pub use paper::{ANGEL_VIOLA_2018_PRINTED, ROBUST_PID_EQ32, angel_viola_2018};
pub use pid::{
    ANGEL_VIOLA_SETTLING_BAND, EQ23_FILTER_RATIO, ParallelPid, PolePlacement, StandardPid,
    eq23_filter,
};
