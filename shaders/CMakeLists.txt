# Filled in by the shaders work.
