//! One error type for every app: each message starts with the process.

use oberon_client::{ConnectError, PublishError, RecvError};

use crate::mission::MissionError;

#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// Joining the hub failed (the message names the process).
    #[error(transparent)]
    Connect(#[from] ConnectError),
    /// Sending failed (the message names the process and the message).
    #[error(transparent)]
    Publish(#[from] PublishError),
    /// A bad subscription or message (the message names the process).
    #[error(transparent)]
    Recv(#[from] RecvError),
    /// The mission file, or the app's section of it, is wrong.
    #[error("{process}: {source}")]
    Mission {
        process: String,
        #[source]
        source: Box<MissionError>,
    },
    /// Anything else the app reports through `Context::fail`.
    #[error("{process}: {message}")]
    Failed { process: String, message: String },
}

impl AppError {
    pub fn failed(process: &str, message: impl std::fmt::Display) -> AppError {
        AppError::Failed {
            process: process.to_owned(),
            message: message.to_string(),
        }
    }
}
