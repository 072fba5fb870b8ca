"""The exact optimum on the same graph (Dijkstra), the yardstick of every plan."""
