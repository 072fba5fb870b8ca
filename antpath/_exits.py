"""Exit codes and words of the handled signals, importable before anything else.

No imports: the console script reads this table while its real signal handlers
(:mod:`antpath._cleanup`, which needs ``signal`` and ``threading``) are still being imported.
"""

#: Exit code and word of each handled signal (128 + the signal number).
SIGNALS: dict[str, tuple[int, str]] = {
    "SIGINT": (130, "interrupted"),
    "SIGTERM": (143, "terminated"),
    "SIGHUP": (129, "hung up"),
}
