//! oberon-pid: placeholder until its issue lands.
