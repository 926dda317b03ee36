//! planfig: sampling-based path planning (standard and improved RRT), seeded experiments,
//! and publication-ready figures and reports.
//!
//! The library is organised by domain: [`scene`] (file format and validation),
//! [`geometry`] (obstacles and exact collision tests), [`robot`] (arms: DH kinematics,
//! capsule links, certified joint-space motions), [`planner`] (the RRT family),
//! [`path`] (pruning and B-spline smoothing), [`experiment`] (seeded runs, metrics and
//! result files). The `planfig` binary is thin glue over these modules ([`cli`]).

#![warn(missing_docs)]

pub mod cli;
pub mod diff;
pub mod experiment;
pub mod export;
pub mod figure;
pub mod fsutil;
pub mod geometry;
pub mod import;
pub mod number;
pub mod path;
pub mod planner;
pub mod reference;
pub mod render;
pub mod report;
pub mod robot;
pub mod scene;
pub mod size;
pub mod stats;
pub mod total_order;
