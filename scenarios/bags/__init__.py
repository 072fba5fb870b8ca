"""ROS 2 bags: reading maps and recorded runs (``antpath track``) and writing a run as a bag."""
