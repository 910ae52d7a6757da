//! Why a problem could not be transcribed.

/// An inconsistent problem, transcription or guess; each names the problem and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OcpError {
    /// A transcription option is out of range.
    #[error("problem '{0}': {1}")]
    Transcription(String, String),
    /// The problem's dimensions, bounds, horizon or measurements are inconsistent.
    #[error("problem '{problem}': {message}")]
    Problem {
        /// The problem's name.
        problem: String,
        /// What is wrong.
        message: String,
    },
    /// The initial guess does not fit the problem.
    #[error("initial guess: {0}")]
    Guess(String),
}
