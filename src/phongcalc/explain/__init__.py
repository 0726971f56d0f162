"""Derivations: the steps of the one computation, as records that keep their inputs."""
