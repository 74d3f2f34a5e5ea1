//! oberon-vsi: placeholder until its issue lands.
