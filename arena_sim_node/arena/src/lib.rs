//! Pure simulation core of the arena (MODEL.md §5–§7): an e-puck-like differential-drive
//! robot with light, IR and bump sensors in the phototaxis arena or the T-maze, and the
//! two tasks' rules and fitness.
//!
//! Pure: no DDS, no clocks, no files. Every random draw comes from the trial's own
//! ChaCha8 RNG seeded from a `u64`, in a fixed order, so a trial reruns bit-identically.
//! Wheel speeds come in as rad/s; this crate knows nothing about the controller. It is a
//! crate of its own (a library and nothing else) so that purity is a crate boundary: the
//! `arena_sim` node is the `arena_sim_node` crate over it.
//!
//! ```
//! use snn_arena::{Task, Trial, WheelSpeeds};
//! let mut trial = Trial::new(Task::TMaze, 1);
//! while !trial.is_done() {
//!     let inputs = trial.observation().sensors.network_inputs();
//!     let turn = inputs[4] > 0.3; // something close on the right
//!     let wheels = if turn { WheelSpeeds::new(1.4, 2.8) } else { WheelSpeeds::new(2.8, 2.8) };
//!     trial.step(wheels);
//! }
//! assert!(trial.fitness() <= 8000.0);
//! ```

pub mod error;
pub mod geometry;
pub mod live_view;
pub mod messages;
pub mod reading;
pub mod reference;
pub mod robot;
pub mod sensors;
pub mod task;
pub mod trial;
pub mod world;

pub use error::ArenaError;
pub use reading::ArenaReading;
pub use robot::{Pose, WheelSpeeds, ROBOT_STEP_SECONDS};
pub use sensors::SensorValues;
/// Declares a reading option (the grammar's, [`snn_msgs::reading`]).
pub use snn_msgs::reading_choice;
pub use task::Task;
pub use trial::{Observation, Trial, TrialPhases, TrialProgress};
