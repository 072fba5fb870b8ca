"""The robot's body in the plan: the map's clearance field, the footprint rules on nodes and
edges, and the widest passage a no-path reason reports.
"""
