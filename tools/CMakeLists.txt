# Filled in by the tools work.
