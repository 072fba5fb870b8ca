"""Output files: atomic writes and folders, the run's JSON and CSV exports and the rerun
recording.
"""
