# The package itself: its files, the stubs matching the compiled module, readable help().
import ast
import os
import pathlib
import pydoc

import ezlift
import ezlift._ezlift as core

PACKAGE = pathlib.Path(ezlift.__file__).parent


def test_package_files():
    for f in ("__init__.py", "__init__.pyi", "_ezlift.pyi", "montecarlo.py", "montecarlo.pyi", "risk.py", "risk.pyi", "py.typed"):
        assert (PACKAGE / f).is_file(), f
    assert ezlift.__version__.count(".") == 2 and "@" not in ezlift.__version__
    assert set(ezlift.__all__) <= set(dir(ezlift))


def test_stubs_match_the_compiled_module():
    stub = ast.parse((PACKAGE / "_ezlift.pyi").read_text())
    top = {n.name for n in stub.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    assert top == {n for n in dir(core) if not n.startswith("__")}
    for cls in (n for n in stub.body if isinstance(n, ast.ClassDef)):
        members = {n.name for n in cls.body if isinstance(n, ast.FunctionDef)}
        members |= {n.target.id for n in cls.body if isinstance(n, ast.AnnAssign)}
        real = {n for n in vars(getattr(core, cls.name)) if not n.startswith("_")}
        missing = real - members
        assert not missing, f"{cls.name}: add {sorted(missing)} to python/ezlift/_ezlift.pyi"
    for f in ("__init__.pyi", "montecarlo.pyi"):
        ast.parse((PACKAGE / f).read_text())


def test_help_reads_well():
    for obj in (ezlift.plan, ezlift.AnalyticChecker, ezlift.MeshChecker, ezlift.Scenario, ezlift.Zone,
                ezlift.CollisionChecker.in_collision, ezlift.verify, ezlift.montecarlo.run, ezlift.mesh_zones):
        text = pydoc.render_doc(obj, renderer=pydoc.plaintext)
        assert len(text) > 200, obj
    assert "GIL" in ezlift.plan.__doc__ and "InputError" in ezlift.plan.__doc__
    assert os.fspath(PACKAGE)
