"""The 8-connected graph of Sec. II-A: nodes, usable edges and their Eq. 1 costs, the
directions and grid steps the kernels share.
"""
