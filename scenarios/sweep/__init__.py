"""``antpath sweep``: the grid of settings and seeds, tasks in-process or on Dask, the journal,
the table, summary and figures.
"""
