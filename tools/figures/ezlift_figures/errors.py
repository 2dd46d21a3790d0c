"""Errors and exit codes of the figure tools (the same codes as the ezlift command)."""

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
#: matplotlib or numpy is missing (install Debian's python3-matplotlib / python3-numpy).
EXIT_MISSING_DEPENDENCY = 6


class FigureInputError(Exception):
    """Bad user input: the one-line message "FILE: FIELD: REASON" (like ezlift's InputError)."""

    def __init__(self, file, field, reason):
        self.file = str(file)
        self.field = field
        self.reason = reason
        super().__init__(f"{self.file}: {field}: {reason}")
