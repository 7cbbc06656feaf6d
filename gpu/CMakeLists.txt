# Filled in by the gpu work.
