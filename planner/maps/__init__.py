"""Map files: Moving AI ``.map``, ROS map_server YAML + image, plain images, and the
occupancy map the grid's nodes are built on.
"""
