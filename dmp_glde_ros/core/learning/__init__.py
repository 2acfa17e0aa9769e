"""Learning a DMP from demonstrations: costs, PI^BB, forcing-term fit, two-phase training."""
