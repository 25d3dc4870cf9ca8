"""The paper's scenarios as case files, with their maps (installed as ``tabula.examples``; the studio's bundled examples)."""
