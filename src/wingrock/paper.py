"""What the paper states, in one place, for the comparison tables (Go & Ramnath, Sec. IV)."""

#: "the onset of wing rock (mu = 0) in this case is alpha0 = 29.23 deg" (Sec. IV, Fig. 4).
ONSET_DEG = 29.23
#: Sec. IV: "The response is stable for 29.1 deg and shows wing rock for alpha0 = 29.4 deg".
STABLE_DEG, WING_ROCK_DEG, LIMIT_CYCLE_DEG = 29.1, 29.4, 31.0
