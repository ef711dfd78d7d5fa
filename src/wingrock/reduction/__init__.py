"""The general reduction engine: the Hopf normal form of any polynomial system to any odd order, and the
names of the theory's orders."""
