# Filled in by the editor work.
