"""What the paper states, in one place, for the comparison tables (Go & Ramnath, Sec. IV)."""

#: "the onset of wing rock (mu = 0) in this case is alpha0 = 29.23 deg" (Sec. IV, Fig. 4).
ONSET_DEG = 29.23
#: Fig. 6: initial condition (beta0, phi0, theta0) = (0.058, 0.1, 0.03) rad.
INITIAL_CONDITION = {"beta": 0.058, "phi": 0.1, "theta": 0.03}
#: Sec. IV: "The response is stable for 29.1 deg and shows wing rock for alpha0 = 29.4 deg".
STABLE_DEG, WING_ROCK_DEG, LIMIT_CYCLE_DEG = 29.1, 29.4, 31.0
