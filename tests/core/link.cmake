# The core tests link no model, sensor or filter: they use small models of their own.
