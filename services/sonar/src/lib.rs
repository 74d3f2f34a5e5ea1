//! oberon-sonar: the sonar driver library (in progress).
