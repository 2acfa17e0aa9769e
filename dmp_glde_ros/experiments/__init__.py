"""The paper's experiments (Fig. 3/4, Table II), run from ``dmp-glde reproduce``."""
