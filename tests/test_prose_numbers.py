"""Every number a chapter states in prose comes from the computation or is asserted.

A number in a Markdown cell passes when it is

* glued (a MyST-NB ``{glue}`` role: the number is computed into the text), or
* asserted: the same value appears as a literal in an ``assert`` line of one
  of the notebook's code cells (a percentage also as its fraction), or
* one of the written exceptions, :data:`EXCEPTIONS`: years, standard
  numbers, equation, table, figure, section, chapter and page numbers,
  citations and links, inline code and file names, labels that number
  things (mode 3, cylinder 1, row 12, 1st gear, 7-DOF, "the clutch (7)"),
  the index and exponent of a symbol in math, and list markers.

Anything else is a finding: a number a reader takes as a result with nothing
in the notebook that checks it.

This check is opt-in per chapter while the chapters are brought into line:
:data:`PROSE_CHAPTERS` lists the notebooks it runs on, and starts empty.  Add
a chapter when its prose passes; never add an exception to make one pass.
``python tests/test_prose_numbers.py [REPORT.md]`` prints (or writes) the
findings of every chapter.
"""

import json
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Notebooks (paths relative to the repository) whose prose this test checks.
#: Chapters are added here as they are brought into line.
PROSE_CHAPTERS = [
    "notebooks/01_driveline_modes.ipynb",
    "notebooks/02_engine_excitation.ipynb",
    "notebooks/03_driveline_forced_response.ipynb",
    "notebooks/04_coupled_vehicle.ipynb",
    "notebooks/05_road_seat_comfort.ipynb",
    "notebooks/06_clutch_stick_slip.ipynb",
    "notebooks/07_shunt_shuffle.ipynb",
    "notebooks/08_shift_transients.ipynb",
    "notebooks/09_missing_physics.ipynb",
    "notebooks/effects/clutch_stick_slip.ipynb",
    "notebooks/effects/coulomb_friction.ipynb",
    "notebooks/effects/cubic_stiffness.ipynb",
    "notebooks/effects/engine_mount_compliance.ipynb",
    "notebooks/effects/gear_lash.ipynb",
    "notebooks/effects/hooke_joint.ipynb",
    "notebooks/effects/none.ipynb",
    "notebooks/effects/nonlinear_stiffness.ipynb",
    "notebooks/effects/tire_compliance.ipynb",
]

#: The allowed exceptions: (name, pattern removed from the prose before numbers are read).
EXCEPTIONS = [
    ("glue", r"\{glue(?::\w+)?\}`[^`]*`"),
    ("roles (citations, cross-references)", r"\{[a-z:]+\}`[^`]*`"),
    ("inline code and file names", r"`[^`]*`"),
    ("link targets", r"\]\([^)]*\)"),
    ("HTML", r"<[^>]+>"),
    (
        "standard numbers",
        r"\b(?:ISO|IEC|SAE|DIN|EN|ASTM|BS|MSL)[\s/]*(?:[A-Z]{1,3}[\s-]?)?\d+"
        r"(?:[-.]\d+)*(?::\d{4})?(?:\s*Annex\s+[A-Z])?",
    ),  # fmt: skip
    (
        "references to equations, tables, figures, sections, pages",
        r"(?i)(?:\b(?:eqs?\.|equations?|tables?|figs?\.|figures?|secs?\.|sections?|chapters?|ch\.|"
        r"appendi(?:x|ces)|pp?\.|pages?|conclusions?|steps?)|§+)\s*\(?\d+(?:[-–.]\d+)*[a-z]?\)?"
        r"(?:\s*(?:,|and|to|or|–|-)\s*\(?\d+(?:[-–.]\d+)*[a-z]?\)?)*",
    ),  # fmt: skip
    (
        "labels that number things",
        r"(?i)\b(?:modes?|cylinders?|rows?|columns?|bodies|body|dofs?|gears?|connections?|"
        r"mounts?|studies|study|runs?|seeds?|records?|orders?|cases?|points?)\s+#?\d+"
        r"(?:\s*(?:,|and|to|–|-)\s*\d+)*",
    ),  # fmt: skip
    ("ordinals and gear names", r"\b\d+(?:st|nd|rd|th)\b|\b\d\s*(?:→|->)\s*\d\b"),
    ("labels in parentheses: the body (7), the gearbox (8, 9)", r"\(\d+(?:\s*[,–-]\s*\d+)*\)"),
    ("model sizes", r"\b\d+\s*-?\s*(?:DOF|degrees?\s+of\s+freedom|cylinder|stroke|speed)\b"),
    ("years", r"\b(?:19|20)\d{2}\b"),
    ("math indices and exponents", r"[_^]\{[^}]*\}|[_^]-?\w"),
    ("list markers", r"(?m)^\s*\d+[.)]\s"),
]

_NUMBER = re.compile(r"(?<![\w.])[-−]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?:\s*%)?(?![\w])")
_LATEX_SCI = re.compile(r"(\d+(?:\.\d+)?)\s*\\times\s*10\^\{?(-?\d+)\}?")
_FENCE = re.compile(r"(?ms)^(`{3,}|~{3,})([^\n]*)\n(.*?)^\1\s*$")
_ASSERT_LITERAL = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w])")


def _prose(markdown):
    """The text of a Markdown cell a reader reads as prose (code fences out, directives kept)."""

    def fence(m):
        info = m.group(2).strip()
        if info.startswith("{") and not info.startswith(("{code", "{glue")):
            return "\n".join(x for x in m.group(3).splitlines() if not x.startswith(":"))
        return ""

    text = _FENCE.sub(fence, markdown)
    text = re.sub(r"(?s)<!--.*?-->", " ", text)
    return _LATEX_SCI.sub(lambda m: f"{m.group(1)}e{m.group(2)}", text)


def prose_numbers(markdown):
    """Numbers left in a Markdown cell once the exceptions are removed.

    Parameters
    ----------
    markdown : str
        The cell source.

    Returns
    -------
    list of tuple
        ``(number text, value, context)``; ``value`` a float (a percentage
        as written, e.g. 17 for "17 %").
    """
    text = _prose(markdown)
    for _, pattern in EXCEPTIONS:
        text = re.sub(pattern, " ", text)
    out = []
    for m in _NUMBER.finditer(text):
        token = m.group(0)
        value = float(token.rstrip("% ").replace("−", "-"))
        context = " ".join(text[max(0, m.start() - 40) : m.end() + 40].split())
        out.append((token.strip(), value, context))
    return out


def asserted_values(code_cells):
    """Numeric literals that appear in ``assert`` lines of code cells.

    Parameters
    ----------
    code_cells : list of str
        Sources of the code cells.

    Returns
    -------
    set of float
        The literals' values.
    """
    values = set()
    for src in code_cells:
        for line in src.splitlines():
            if "assert" in line:
                values.update(float(v) for v in _ASSERT_LITERAL.findall(line))
    return values


def _is_asserted(token, value, asserted):
    if any(abs(value - a) <= 1e-12 * max(1.0, abs(a)) for a in asserted):
        return True
    return token.endswith("%") and any(abs(value / 100 - a) <= 1e-12 for a in asserted)


def findings(path):
    """Prose numbers of a notebook that are neither glued, asserted nor an exception.

    Parameters
    ----------
    path : pathlib.Path
        The notebook.

    Returns
    -------
    list of tuple
        ``(cell index, number, context)``.
    """
    nb = json.loads(Path(path).read_text(encoding="utf-8"))
    cells = nb["cells"]
    code = ["".join(c["source"]) for c in cells if c["cell_type"] == "code"]
    asserted = asserted_values(code)
    out = []
    for i, cell in enumerate(cells):
        if cell["cell_type"] != "markdown":
            continue
        for token, value, context in prose_numbers("".join(cell["source"])):
            if not _is_asserted(token, value, asserted):
                out.append((i, token, context))
    return out


def chapters():
    """Every chapter and effect page, relative to the repository."""
    paths = sorted((ROOT / "notebooks").glob("*.ipynb")) + sorted(
        (ROOT / "notebooks" / "effects").glob("*.ipynb")
    )
    return [str(p.relative_to(ROOT)) for p in paths]


# -- the scanner itself, on known text (always run) ------------------------
@pytest.mark.parametrize(
    ("text", "numbers"),
    [
        ("The shuffle is at 2.6 Hz in first gear.", ["2.6"]),
        ("Eq. 7.3 and Table 4-2 (p. 27), Figure 5, §6.2.1 and section 3.2.1.", []),
        ("ISO 2631-1:1997 and ISO 8608, 1999 and 2004 {cite:p}`kong_2008`.", []),
        ("The value {glue:text}`shunt:.3g` m/s^2 is glued.", []),
        ("mode 3, cylinder 1, rows 2 to 5, the 1st gear, a 7-DOF model, the 1→2 upshift.", []),
        ("the clutch (7), the gearbox (8, 9), the throws (2–5), at (4.03 Hz)", ["4.03"]),
        ("$k_{12} = 5000$ and $J_1$; $k_2 = 9\\times10^6$ N/m.", ["5000", "9e6"]),
        ("about 17 % lower", ["17 %"]),
        ("1. first item\n2. second item with 0.5 s", ["0.5"]),
        ("```python\nx = 3.5\n```\nno number here", []),
        ("```{note}\nA note with 40 ms.\n```", ["40"]),
    ],
)
def test_prose_numbers_known_answers(text, numbers):
    assert [t for t, _, _ in prose_numbers(text)] == numbers


def test_a_number_in_an_assert_counts_and_a_near_one_does_not(tmp_path):
    nb = {
        "cells": [
            {"cell_type": "code", "source": ["assert abs(f - 2.6) < 0.05\n", "x = 9.31"]},
            {"cell_type": "markdown", "source": ["At 2.6 Hz, not 9.31 Hz, and 17 % less."]},
            {"cell_type": "code", "source": ["assert 0.16 < r < 0.18"]},
        ]
    }
    path = tmp_path / "nb.ipynb"
    path.write_text(json.dumps(nb), encoding="utf-8")
    assert [n for _, n, _ in findings(path)] == ["9.31", "17 %"]


def test_prose_chapters_exist():
    assert set(PROSE_CHAPTERS) <= set(chapters())


# -- the chapters brought into line (opt-in) ---------------------------------
@pytest.mark.parametrize("chapter", PROSE_CHAPTERS)
def test_chapter_prose_numbers_are_glued_or_asserted(chapter):
    found = findings(ROOT / chapter)
    assert not found, "; ".join(f"cell {i}: {n} ({ctx})" for i, n, ctx in found[:20])


def report():
    """The findings of every chapter as Markdown."""
    lines = ["# Prose numbers neither glued nor asserted", ""]
    lines.append(
        "Generated by `python tests/test_prose_numbers.py`. A number counts as checked when it "
        "is glued, appears as a literal in an `assert` of the same notebook, or falls under "
        "the exceptions of `EXCEPTIONS` (years, standards, equation/table/figure/section "
        "numbers, citations, labels such as 'mode 3', math indices)."
    )
    for chapter in chapters():
        found = findings(ROOT / chapter)
        lines += ["", f"## {chapter}: {len(found)}", ""]
        lines += [f"- cell {i}: **{n}** — …{ctx}…" for i, n, ctx in found]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    text = report()
    if len(sys.argv) > 1:
        Path(sys.argv[1]).write_text(text, encoding="utf-8")
    else:
        print(text)
