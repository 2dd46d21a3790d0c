"""Fixed matplotlib settings and atomic saving: the same inputs give byte-identical files."""

import os
import tempfile

import matplotlib

matplotlib.use("Agg")  # no display; must precede pyplot
import matplotlib.pyplot as plt  # noqa: E402

from .errors import FigureInputError  # noqa: E402

RC = {
    "svg.hashsalt": "ezlift",  # deterministic ids in SVG
    "svg.fonttype": "none",  # text stays <text>: smaller files, searchable labels
    "font.family": "DejaVu Sans",
    "font.size": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 7,
    "figure.dpi": 100,
    "savefig.dpi": 130,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.06,
    "path.simplify": False,
    "image.interpolation": "none",
}

#: Colours: zones red (as in the paper), path blue, start/goal black/green.
ZONE_COLOR = "#c0392b"
PATH_COLOR = "#1f4e9c"
START_COLOR = "#222222"
GOAL_COLOR = "#1b8a3a"

FORMATS = ("png", "svg")
_METADATA = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None}}


def apply():
    matplotlib.rcParams.update(matplotlib.rcParamsDefault)
    matplotlib.rcParams.update(RC)


def check_output_dir(directory):
    """Creates `directory` if missing (its parent must exist) and checks it is writable by
    creating and removing a probe file. Raises FigureInputError."""
    d = os.path.abspath(directory)
    if os.path.exists(d) and not os.path.isdir(d):
        raise FigureInputError(directory, "--out", "exists and is not a directory")
    if not os.path.isdir(d):
        try:
            os.mkdir(d)
        except OSError as e:
            raise FigureInputError(directory, "--out", f"cannot create directory: {e.strerror}") from None
    try:
        fd, probe = tempfile.mkstemp(prefix=".ezlift-probe-", dir=d)
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        raise FigureInputError(directory, "--out", f"not writable: {e.strerror}") from None


class AtomicOutputs:
    """Collects rendered files under temporary names in their target directories and renames
    them all into place on commit(); on failure (or without commit) every temporary is removed,
    so a failed run leaves no partial output."""

    def __init__(self):
        self._pending = []  # (temp, final)

    def save_figure(self, fig, stem, formats=FORMATS):
        """Renders `fig` to STEM.png / STEM.svg (temporary names until commit)."""
        for fmt in formats:
            final = f"{stem}.{fmt}"
            directory = os.path.dirname(os.path.abspath(final))
            try:
                fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(final) + ".", suffix=".tmp", dir=directory)
            except OSError as e:
                raise FigureInputError(final, "(file)", f"cannot write: {e.strerror}") from None
            self._pending.append((tmp, final))
            with os.fdopen(fd, "wb") as f:
                fig.savefig(f, format=fmt, metadata=_METADATA[fmt])
        plt.close(fig)

    def save_text(self, path, text):
        directory = os.path.dirname(os.path.abspath(path))
        fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=directory)
        self._pending.append((tmp, path))
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)

    def commit(self):
        mask = os.umask(0)
        os.umask(mask)
        for tmp, final in self._pending:
            os.chmod(tmp, 0o666 & ~mask)
            os.replace(tmp, final)
        written = [final for _, final in self._pending]
        self._pending = []
        return written

    def discard(self):
        for tmp, _ in self._pending:
            try:
                os.unlink(tmp)
            except OSError:
                pass
        self._pending = []

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        self.discard()
        return False
