"""Pictures: the camera, sphere images, meshes, plots."""
