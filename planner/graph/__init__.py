"""The 8-connected graph of Sec. II-A: nodes, usable edges, Eq. 1 edge costs, the colony's
weight tables, and its updates when threats or blocks appear (re-planning).
"""
