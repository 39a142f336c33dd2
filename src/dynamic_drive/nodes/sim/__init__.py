"""The pybullet_sim node's parts: one class per thing it publishes (``*_output``) or listens to (``*_inputs``),
how its stepping loop meets the graph (``stepping``), and its topics (``topics``)."""
