"""Linear dynamical systems of a DMP: closed forms, exact discretization, batched rollouts."""
