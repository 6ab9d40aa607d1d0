"""No NREL 5-MW number in the code: a turbine's data come from its deck and process file
(``turbines/``), never from ``src/`` (the any-turbine issue).  The numeric literals of every
source file (comments and docstrings excluded) are checked against the tell-tale values of
the NREL 5-MW: 5 MW, 122.9 rad/s (1173.7 rpm), gearbox ratio 97, tip radius 63 m and blade
length 61.5 m, tower height 87.6 m, and its rated/maximum generator torques."""
from __future__ import annotations

import io
import tokenize
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src" / "wtsim"

TELL_TALE = {
    5.0e6: "rated power 5 MW",
    122.9096: "rated generator speed 122.9 rad/s",
    1173.7: "rated generator speed 1173.7 rpm",
    97.0: "gearbox ratio 97",
    63.0: "tip radius 63 m",
    61.5: "blade length 61.5 m",
    87.6: "tower height 87.6 m",
    43093.55: "rated generator torque",
    47402.91: "maximum generator torque",
    5296610.0: "rated mechanical power",
}


def _hits(path: Path) -> list[str]:
    out = []
    for tok in tokenize.generate_tokens(io.StringIO(path.read_text()).readline):
        if tok.type != tokenize.NUMBER:
            continue
        try:
            v = float(tok.string.replace("_", ""))
        except ValueError:
            continue
        line = tok.line.strip()
        for ref, what in TELL_TALE.items():
            if abs(v - ref) <= 2e-4 * ref:
                if ref == 5.0e6 and "_pa" in line:          # 50 bar, a pressure bound
                    continue
                if ref == 63.0 and "SwapRecord(" in line:   # avrSWAP record number 63
                    continue
                out.append(f"{path.relative_to(SRC.parent)}:{tok.start[0]}: {tok.string} ({what}): {line[:90]}")
    return out


def test_the_scan_finds_a_planted_constant(tmp_path):
    f = tmp_path / "planted.py"
    f.write_text('"""5e6 in a docstring is fine."""\nRATED = 5.0e6  # and 97 in a comment\nN = 97\n')
    hits = [h.split(": ", 1)[1] for h in _hits_in(f)]
    assert hits == ["5.0e6 (rated power 5 MW): RATED = 5.0e6  # and 97 in a comment", "97 (gearbox ratio 97): N = 97"]


def _hits_in(path: Path) -> list[str]:
    global SRC
    saved, SRC = SRC, path.parent / "x"
    try:
        return _hits(path)
    finally:
        SRC = saved


def test_no_nrel5mw_constant_in_src():
    hits = [h for f in sorted(SRC.rglob("*.py")) for h in _hits(f)]
    assert not hits, "NREL 5-MW numbers in the code (put them in turbines/nrel5mw*/):\n" + "\n".join(hits)
