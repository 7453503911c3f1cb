"""Known answers for the CI's notebook scripts (``.ci/compare_notebook_outputs.py``,
``.ci/changed_notebooks.py``, ``.ci/pinned_kernels.py``): a check that cannot fail
would let a nondeterministic notebook, an unverified one, or one whose outputs
depend on the CPU, through."""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / ".ci" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


compare = _load("compare_notebook_outputs")
changed = _load("changed_notebooks")
kernels = _load("pinned_kernels")


def _notebook(path, *chunks):
    outputs = [{"output_type": "stream", "name": name, "text": text} for name, text in chunks]
    cell = {"cell_type": "code", "source": "", "outputs": outputs, "metadata": {}}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"cells": [cell], "metadata": {}, "nbformat": 4}))


def test_a_stream_cut_into_different_chunks_compares_equal(tmp_path):
    _notebook(tmp_path / "a/n.ipynb", ("stdout", "line 1\nline 2\n"))
    _notebook(tmp_path / "b/n.ipynb", ("stdout", "line 1\n"), ("stdout", "line 2\n"))
    assert compare.main(["x", str(tmp_path / "a"), str(tmp_path / "b")]) == 0


@pytest.mark.parametrize(
    "second",
    [(("stdout", "line 1\nline 3\n"),), (("stdout", "line 1\n"), ("stderr", "line 2\n"))],
    ids=["other text", "other stream"],
)
def test_a_different_text_or_stream_is_a_difference(tmp_path, second):
    _notebook(tmp_path / "a/n.ipynb", ("stdout", "line 1\nline 2\n"))
    _notebook(tmp_path / "b/n.ipynb", *second)
    assert compare.main(["x", str(tmp_path / "a"), str(tmp_path / "b")]) == 1


def test_the_committed_manifest_lists_only_existing_notebooks():
    manifest = changed.read_manifest(changed.MANIFEST)
    assert manifest, "the verified-notebook manifest is empty"
    assert set(manifest) <= set(changed.all_notebooks())


def test_a_notebook_whose_hash_differs_is_unverified():
    notebooks = changed.all_notebooks()
    manifest = {nb: changed.digest(nb) for nb in notebooks}
    assert changed.unverified(manifest) == []
    manifest[notebooks[0]] = "0" * 64
    assert changed.unverified(manifest) == [notebooks[0]]


def test_a_malformed_manifest_line_is_refused_naming_it(tmp_path):
    bad = tmp_path / "m.sha256"
    bad.write_text("not-a-hash notebooks/x.ipynb\n")
    with pytest.raises(SystemExit, match=r"m\.sha256:1: expected"):
        changed.read_manifest(bad)


#: numpy 2.4's dispatch targets on x86-64, and the features of three CPUs.
DISPATCH = ["X86_V3", "X86_V4", "AVX512_ICL", "AVX512_SPR"]
AVX2_ONLY = {"AVX2": True, "FMA3": True, "X86_V3": True, "X86_V4": False}
SKYLAKE_X = {**AVX2_ONLY, "X86_V4": True, "AVX512_ICL": False, "AVX512_SPR": False}
SAPPHIRE_RAPIDS = {**SKYLAKE_X, "AVX512_ICL": True, "AVX512_SPR": True}


@pytest.mark.parametrize(
    ("features", "disabled"),
    [(AVX2_ONLY, None), (SKYLAKE_X, "X86_V4"), (SAPPHIRE_RAPIDS, "X86_V4 AVX512_ICL AVX512_SPR")],
    ids=["avx2", "skylake-x", "sapphire-rapids"],
)
def test_kernels_are_pinned_to_avx2_disabling_only_what_the_cpu_has(features, disabled):
    env, note = kernels.pinned_environment({"HOME": "/h"}, "x86_64", features, DISPATCH)
    assert note is None and env["HOME"] == "/h" and env["OPENBLAS_CORETYPE"] == "Haswell"
    # numpy warns at import about a disabled feature the CPU lacks: only those it has
    assert env.get("NPY_DISABLE_CPU_FEATURES") == disabled


def test_a_cpu_without_avx2_or_not_x86_runs_unpinned_with_a_note():
    for machine, features in [("aarch64", SAPPHIRE_RAPIDS), ("x86_64", {"AVX2": False})]:
        env, note = kernels.pinned_environment({}, machine, features, DISPATCH)
        assert env == {} and "not pinned" in note


def test_the_callers_own_pinning_is_kept():
    own = {"OPENBLAS_CORETYPE": "SkylakeX", "NPY_DISABLE_CPU_FEATURES": "AVX512_SPR"}
    env, _note = kernels.pinned_environment(own, "x86_64", SAPPHIRE_RAPIDS, DISPATCH)
    assert env == own


def test_numpy_imports_without_a_warning_under_the_pinning():
    """On this machine, whatever its CPU: the disabled list is exactly what numpy accepts."""
    code = "import numpy"
    cmd = [sys.executable, str(ROOT / ".ci" / "pinned_kernels.py"), sys.executable, "-W", "error"]
    run = subprocess.run([*cmd, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and "Warning" not in run.stderr, run.stderr
