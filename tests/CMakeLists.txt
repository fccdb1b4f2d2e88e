# Tests come next.
