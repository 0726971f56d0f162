"""The answers of sweeps, spheres, comparisons, listings and benchmarks, as records."""
