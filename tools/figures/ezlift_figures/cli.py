"""Command line of the figure tools (called by `ezlift figures` and `ezlift plan --figure`).

    ezlift_figures.py all --scenario S --path P --out DIR [--mesh ZONES.obj]
    ezlift_figures.py plan --scenario S [--path P] --output FILE.png|FILE.svg
    ezlift_figures.py montecarlo --trials DIR|trials.jsonl --out DIR
    ezlift_figures.py risk --sweep DIR --output FILE.png|FILE.svg   (DIR written by `ezlift risk`)

Exit codes: 0 success, 1 internal error, 2 bad input (one line "ezlift: FILE: FIELD: REASON"),
6 matplotlib/numpy missing. Every file is rendered under a temporary name and renamed at the end.
"""

import argparse
import json
import os
import sys

from . import errors

FIGURES = ("plan_view", "lifted_view", "heading_slices", "snapshots", "turn_rate")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse prints usage + exits 2 otherwise)
        print(f"ezlift: <argument>: (usage): {message}", file=sys.stderr)
        sys.exit(errors.EXIT_BAD_INPUT)


def _parser():
    p = _Parser(prog="ezlift_figures.py", description="Draw ezlift's figures (PNG + SVG) with matplotlib.")
    p.add_argument("--list", action="store_true", help="print the written files on stdout")
    p.add_argument("--dpi", type=float, help="PNG resolution (default 130)")
    sub = p.add_subparsers(dest="command", required=True)
    a = sub.add_parser("all", help="figures 1-5 of a scenario and a path into a directory")
    a.add_argument("--scenario", required=True)
    a.add_argument("--path", required=True)
    a.add_argument("--out", required=True)
    a.add_argument("--mesh", help="zone meshes (.obj from `ezlift mesh`) for the lifted view")
    a.add_argument("--only", help="comma-separated subset of: " + ",".join(FIGURES))
    a.add_argument("--color-by-margin", action="store_true", help="colour the path by its local margin")
    pl = sub.add_parser("plan", help="the plan view alone (FILE.png and FILE.svg)")
    pl.add_argument("--scenario", required=True)
    pl.add_argument("--path")
    pl.add_argument("--output", required=True)
    pl.add_argument("--color-by-margin", action="store_true", help="colour the path by its local margin")
    m = sub.add_parser("montecarlo", help="Monte Carlo plots from trials.jsonl")
    m.add_argument("--trials", required=True)
    m.add_argument("--out", required=True)
    r = sub.add_parser("risk", help="the length-versus-risk figure of an `ezlift risk` directory")
    r.add_argument("--sweep", required=True)
    r.add_argument("--output", required=True)
    return p


def run_all(scenario_file, path_file, out_dir, mesh_file=None, only=None, color_by_margin=False):
    """Writes figures 1-5 (and snapshots.json) into out_dir; returns the written paths."""
    from . import mesh_obj, model
    scenario = model.load_scenario(scenario_file)
    path = model.load_path(path_file, require_solved=True)
    names = FIGURES if not only else tuple(only)
    for n in names:
        if n not in FIGURES:
            raise errors.FigureInputError("<argument>", "--only", f"unknown figure '{n}' (one of {', '.join(FIGURES)})")
    meshes = mesh_obj.load_obj_groups(mesh_file) if (mesh_file and "lifted_view" in names) else None
    # matplotlib is imported only now: bad inputs fail fast
    from . import heading_slices, lifted_view, plan_view, snapshots, style, turn_rate
    style.check_output_dir(out_dir)
    builders = {
        "plan_view": lambda: plan_view.draw(scenario, path, color_by_margin=color_by_margin),
        "lifted_view": lambda: lifted_view.draw(scenario, path, meshes, color_by_margin=color_by_margin),
        "heading_slices": lambda: heading_slices.draw(scenario, path),
        "snapshots": lambda: snapshots.draw(scenario, path),
        "turn_rate": lambda: turn_rate.draw(scenario, path),
    }
    with style.AtomicOutputs() as out:
        for n in names:
            out.save_figure(builders[n](), os.path.join(out_dir, n))
        if "snapshots" in names:
            snaps = snapshots.states(scenario, path)
            doc = {"speed": scenario.speed, "path_length": path.length,
                   "snapshots": [{"t": t, "state": [x, y, psi]} for (t, x, y, psi) in snaps]}
            out.save_text(os.path.join(out_dir, "snapshots.json"), json.dumps(doc, indent=1) + "\n")
        return out.commit()


def run_plan(scenario_file, path_file, output, color_by_margin=False):
    """Writes the plan view as STEM.png and STEM.svg (output ends in .png or .svg)."""
    from . import model
    stem, ext = os.path.splitext(output)
    if ext.lower() not in (".png", ".svg"):
        raise errors.FigureInputError(output, "--figure", "must end in .png or .svg (both are written)")
    scenario = model.load_scenario(scenario_file)
    path = model.load_path(path_file, require_solved=False) if path_file else None
    if path is not None and path.status != "solved":
        path = None
    directory = os.path.dirname(os.path.abspath(output))
    if not os.path.isdir(directory):
        raise errors.FigureInputError(output, "--figure", "directory does not exist")
    from . import plan_view, style
    style.check_output_dir(directory)
    with style.AtomicOutputs() as out:
        out.save_figure(plan_view.draw(scenario, path, color_by_margin=color_by_margin), stem)
        return out.commit()


def run_montecarlo(trials, out_dir):
    from . import montecarlo_data
    data = montecarlo_data.load_trials(trials)
    unit = montecarlo_data.budget_unit(trials)
    from . import montecarlo, style
    style.check_output_dir(out_dir)
    with style.AtomicOutputs() as out:
        out.save_figure(montecarlo.draw(data, unit), os.path.join(out_dir, "montecarlo"))
        return out.commit()


def run_risk(sweep_dir, output):
    """Writes the risk trade-off figure as STEM.png and STEM.svg."""
    from . import model
    stem, ext = os.path.splitext(output)
    if ext.lower() not in (".png", ".svg"):
        raise errors.FigureInputError(output, "--output", "must end in .png or .svg (both are written)")
    pareto_file = os.path.join(sweep_dir, "pareto.json")
    sweep = model._read_json(pareto_file)
    if not isinstance(sweep, dict) or not isinstance(sweep.get("levels"), list) or sweep.get("kind") not in ("scales", "max_risks"):
        raise errors.FigureInputError(pareto_file, "(root)", "not a pareto.json written by ezlift risk")
    scenario = model.load_scenario(os.path.join(sweep_dir, "scenario.json"))
    from . import risk_front, style
    paths = {}
    for i in risk_front.representative(sweep["levels"]):
        f = sweep["levels"][i].get("path_file")
        if f:
            paths[i] = model.load_path(os.path.join(sweep_dir, os.path.basename(f)), require_solved=True)
    style.check_output_dir(os.path.dirname(os.path.abspath(output)))
    with style.AtomicOutputs() as out:
        out.save_figure(risk_front.draw(sweep, scenario, paths), stem)
        return out.commit()


PACKAGES = {"numpy": "python3-numpy", "matplotlib": "python3-matplotlib"}


def missing_dependency_message(modules):
    """One line naming the Debian packages of the missing Python modules."""
    mods = " and ".join(f"'{m}'" for m in modules)
    pkgs = " ".join(PACKAGES[m] for m in modules)
    plural = len(modules) > 1
    return (f"ezlift figures: the Python module{'s' if plural else ''} {mods} {'are' if plural else 'is'} "
            f"missing for {sys.executable}: install the Debian package{'s' if plural else ''} {pkgs} "
            f"(sudo apt-get install {pkgs}, or run tools/setup.sh)")


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        if args.dpi is not None:
            if not (10 <= args.dpi <= 1200):
                raise errors.FigureInputError("<argument>", "--dpi", "must be in [10, 1200]")
            from . import style
            style.RC["savefig.dpi"] = args.dpi
        if args.command == "all":
            only = [s.strip() for s in args.only.split(",") if s.strip()] if args.only else None
            written = run_all(args.scenario, args.path, args.out, args.mesh, only, args.color_by_margin)
        elif args.command == "plan":
            written = run_plan(args.scenario, args.path, args.output, args.color_by_margin)
        elif args.command == "risk":
            written = run_risk(args.sweep, args.output)
        else:
            written = run_montecarlo(args.trials, args.out)
    except errors.FigureInputError as e:
        print(f"ezlift: {e}", file=sys.stderr)
        return errors.EXIT_BAD_INPUT
    except ImportError as e:
        if (e.name or "").split(".")[0] in ("matplotlib", "numpy") or "matplotlib" in str(e) or "numpy" in str(e):
            print(missing_dependency_message(["matplotlib"] if "matplotlib" in str(e) or (e.name or "").startswith("matplotlib") else ["numpy"]),
                  file=sys.stderr)
            return errors.EXIT_MISSING_DEPENDENCY
        raise
    except Exception as e:  # a bug: one line, not a traceback
        print(f"ezlift: internal error in the figure tools: {type(e).__name__}: {e}", file=sys.stderr)
        return errors.EXIT_INTERNAL
    if args.list:
        for w in written:
            print(w)
    return errors.EXIT_OK
