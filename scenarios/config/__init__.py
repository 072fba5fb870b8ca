"""Scenario files: reading and validating them (loader, schema, map files, events), the
budget every command checks before any work, and the generated key reference.
"""
