//! oberon-logger: placeholder until its issue lands.
