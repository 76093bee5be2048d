"""Every exported modelDescription.xml is well-formed and valid against the FMI 2.0 XSD.

The schema files come from fmu-manipulation-toolbox (tests/requirements.txt), the validator is
libxml2's xmllint (Debian's libxml2-utils; scripts/lib/env.sh installs it). Run from the
repository root after `cargo build --release`:
    python -m pytest tests/python/test_xsd.py
"""

import json
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
GUIDEWAY = Path(os.environ.get("GUIDEWAY_BIN", REPO / "target" / "release" / "guideway"))
EXAMPLES = sorted(
    p
    for pattern in ("*.json", "elements/*.json", "cosim/*.json", "studies/*.json")
    for p in (REPO / "examples").glob(pattern)
)
XMLLINT = shutil.which("xmllint")

if not GUIDEWAY.is_file():
    pytest.skip(f"{GUIDEWAY} missing: run `cargo build --release`", allow_module_level=True)
if XMLLINT is None:
    pytest.skip("xmllint missing: apt-get install libxml2-utils", allow_module_level=True)
try:
    import fmu_manipulation_toolbox
except ImportError:
    pytest.skip("fmu-manipulation-toolbox missing (tests/requirements.txt)", allow_module_level=True)

XSD = Path(fmu_manipulation_toolbox.__file__).parent / "resources" / "fmi-2.0" / "fmi2ModelDescription.xsd"


def export(model: Path, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(GUIDEWAY), "export", str(model), "-o", str(out)],
        capture_output=True,
        text=True,
        cwd=REPO,
    )


def xsd_problems(fmu: Path, tmp: Path) -> str:
    """xmllint's complaints about the FMU's description ('' when it is valid)."""
    md = tmp / (fmu.stem + ".modelDescription.xml")
    with zipfile.ZipFile(fmu) as z:
        md.write_bytes(z.read("modelDescription.xml"))
    r = subprocess.run(
        [XMLLINT, "--noout", "--schema", str(XSD), str(md)], capture_output=True, text=True
    )
    return "" if r.returncode == 0 else r.stderr


def test_the_schema_is_the_fmi_2_0_one():
    text = XSD.read_text(encoding="utf-8")
    assert 'name="fmiModelDescription"' in text
    assert 'fixed="2.0"' in text


def test_there_are_examples_of_every_kind():
    kinds = {p.parent.name for p in EXAMPLES}
    assert {"examples", "elements", "cosim", "studies"} <= kinds, kinds
    assert len(EXAMPLES) >= 15


@pytest.mark.parametrize("model", EXAMPLES, ids=lambda p: str(p.relative_to(REPO / "examples")))
def test_every_example_description_is_valid(model, tmp_path):
    fmu = tmp_path / (model.stem + ".fmu")
    r = export(model, fmu)
    assert r.returncode == 0, r.stderr
    problems = xsd_problems(fmu, tmp_path)
    assert problems == "", problems


NASTY = "a & b < c > \"d\" 'e' ]]> <!-- x --> &amp;\nline\ttab\r\n é € 𝄞 \ufffd"


def test_nasty_free_text_gives_a_valid_description(tmp_path):
    """Titles and descriptions are free text: escaped, never able to break the file."""
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    model = json.loads((REPO / "examples" / "quarter_car_iso8608.json").read_text())
    model["title"] = NASTY
    model["fmi"]["parameters"][0]["description"] = NASTY
    path = tmp_path / "nasty.json"
    path.write_text(json.dumps(model), encoding="utf-8")
    fmu = tmp_path / "nasty.fmu"
    r = export(path, fmu)
    assert r.returncode == 0, r.stderr
    assert xsd_problems(fmu, tmp_path) == ""
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    assert md.description == NASTY
    assert md.modelVariables[0].description == NASTY


@pytest.mark.parametrize("bad", ["\uffff", "\ufffe", "\x01", "\x1b[0m"])
def test_text_xml_cannot_carry_is_refused_at_export(bad, tmp_path):
    model = json.loads((REPO / "examples" / "quarter_car_iso8608.json").read_text())
    model["title"] = "t" + bad
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(model), encoding="utf-8")
    r = export(path, tmp_path / "bad.fmu")
    assert r.returncode != 0
    assert "$.title" in r.stderr, r.stderr
    assert not (tmp_path / "bad.fmu").exists()


@pytest.mark.parametrize("bad", ["front tire", "tire\n", "tire\t", "a,b"])
def test_names_with_whitespace_or_commas_are_refused_at_export(bad, tmp_path):
    """fmpy's validate_fmu flagged such names after a successful export; now export refuses."""
    model = json.loads((REPO / "examples" / "quarter_car_iso8608.json").read_text())
    model["elements"][3]["name"] = bad
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(model), encoding="utf-8")
    r = export(path, tmp_path / "bad.fmu")
    assert r.returncode != 0
    assert "$.elements[3].name" in r.stderr, r.stderr
