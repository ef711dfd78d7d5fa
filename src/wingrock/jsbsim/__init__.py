"""JSBSim aircraft in the project's frames: the import of an aircraft's XML (its aerodynamic functions and
tables), the open-loop variant with the controls fixed at trim, JSBSim's own trims, linearisation and
simulations as the independent judge, and the project's linear lateral frames (the paper's and the
extended one) with the onset budget between them."""
