"""ezlift's figures: plan view, lifted view, heading-plane slices, snapshots, turn rate and
Monte Carlo plots, drawn with matplotlib (Agg) from ezlift's own output files. See cli.py."""
