"""wingrock: Go & Ramnath's three-degree-of-freedom wing-rock theory, rebuilt from the appendix data."""
