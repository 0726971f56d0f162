"""The GPU side: GLSL shaders and the browser demo."""
