"""The exact trace search behind the A* backend, and the fast first answer (docs/synthesis.md)."""
