//! oberon-sampler: placeholder until its issue lands.
