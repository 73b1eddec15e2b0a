//! The one error type of this library.

use thiserror::Error;

/// What can go wrong when talking to the arena core.
///
/// The simulation itself never fails: bad wheel speeds are sanitised (see
/// [`crate::robot::WheelSpeeds::sanitised`]). Errors come from parsing outside input.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ArenaError {
    /// A task name that is neither `phototaxis` nor `tmaze`.
    #[error("unknown task `{given}`: expected `phototaxis` or `tmaze`")]
    UnknownTask {
        /// The text that was given.
        given: String,
    },
}
