"""Reading the zone meshes exported by `ezlift mesh --output X.obj` (assimp's OBJ: global
vertices, then one group `g NAME` of triangles per zone; lifted frame x, y LU, psi rad)."""

import numpy as np

from .errors import FigureInputError


def load_obj_groups(file_path):
    """{name: (vertices (n, 3), triangles (m, 3) int)} for every group with faces. Line
    primitives (an exported path) are ignored. Raises FigureInputError."""
    src = str(file_path)
    verts = []
    faces = {}
    current = None
    try:
        with open(src, "r", encoding="utf-8", errors="strict") as f:
            for lineno, line in enumerate(f, 1):
                parts = line.split()
                if not parts or parts[0].startswith("#"):
                    continue
                tag = parts[0]
                if tag == "v":
                    try:
                        verts.append((float(parts[1]), float(parts[2]), float(parts[3])))
                    except (IndexError, ValueError):
                        raise FigureInputError(src, f"line {lineno}", "bad vertex") from None
                elif tag in ("g", "o"):
                    current = " ".join(parts[1:]) or f"mesh_{len(faces)}"
                elif tag == "f":
                    try:
                        idx = [int(p.split("/")[0]) for p in parts[1:]]
                    except ValueError:
                        raise FigureInputError(src, f"line {lineno}", "bad face") from None
                    idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
                    if len(idx) < 3 or min(idx) < 0 or max(idx) >= len(verts):
                        raise FigureInputError(src, f"line {lineno}", "face index out of range")
                    tris = faces.setdefault(current or "mesh_0", [])
                    for j in range(1, len(idx) - 1):  # fan-triangulate polygons
                        tris.append((idx[0], idx[j], idx[j + 1]))
    except FileNotFoundError:
        raise FigureInputError(src, "(file)", "no such file") from None
    except IsADirectoryError:
        raise FigureInputError(src, "(file)", "is a directory, not a file") from None
    except UnicodeDecodeError:
        raise FigureInputError(src, "(file)", "not a text OBJ file") from None
    except OSError as e:
        raise FigureInputError(src, "(file)", f"cannot read: {e.strerror}") from None
    if not faces:
        raise FigureInputError(src, "(file)", "no triangle meshes (expected an OBJ from ezlift mesh)")
    v = np.array(verts, dtype=float)
    out = {}
    for name, tris in faces.items():
        t = np.array(tris, dtype=int)
        used, inverse = np.unique(t.ravel(), return_inverse=True)
        out[name] = (v[used], inverse.reshape(t.shape))
    return out
