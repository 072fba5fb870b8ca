"""The ant colonies (Eq. 6-8): the iterations, the ants' walk, the guidance field, the local
search and re-routing of the iteration-best path, warm starts.
"""
