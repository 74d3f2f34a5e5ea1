# Generated from the OberonSuite message catalogue by `oberon msg gen python clients/python/oberon`
# (serde-generate, protocol 2); do not edit: a test fails when it is stale.
"""serde-generate's Python runtime (serde_types, serde_binary, bincode)."""
