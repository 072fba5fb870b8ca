"""The run: the runner that wires planner -> controller + sim -> metrics, the closed loop,
online re-planning, the safe stop and the wheel-PI tuning check.
"""
