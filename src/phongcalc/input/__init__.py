"""Reading problems: TOML files, command-line flags, OBJ meshes, bundled names."""
