# The ezlift command line (added with the CLI).
