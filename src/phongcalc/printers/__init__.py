"""Output: one printer per format, user text escaped, every number formatted once."""
