"""From grid plan to driven reference: shortcuts, clothoid corners, the free-space checks
with the robot's body, and the reference path the controller follows.
"""
