"""What a person reads: the terminal tables, plots, the paper's figures and the tracking
regression baselines.
"""
