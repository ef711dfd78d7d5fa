"""The higher-order wing-rock theory: the full model reduced to orders 3 to 15 along the branch."""
