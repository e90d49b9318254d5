"""The repository documents itself from its code: generated pages stay current, one version."""

import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ET

from conftest import REPO


def test_the_variable_page_is_generated_from_the_model_descriptions():
    proc = subprocess.run([sys.executable, str(REPO / "scripts" / "fmu_variables.py"), "--check"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_the_cli_and_both_fmus_carry_one_version(run_fogmwd):
    version = run_fogmwd("--version").stdout.split()[-1]
    for xml in (REPO / "modelDescription" / "modelDescription.xml", REPO / "drillmodel" / "modelDescription.xml"):
        root = ET.parse(xml).getroot()
        assert root.get("version") == version, xml
        assert root.get("generationTool") == f"fogmwd {version}", xml
    changelog = (REPO / "CHANGELOG.md").read_text()
    assert f"## {version}" in changelog, "CHANGELOG.md has no entry for the current version"


def test_the_results_script_makes_every_section(fogmwd_bin, tmp_path):
    # A smoke run (2 seeds on the first stands) of the script that writes docs/results.md.
    out = tmp_path / "results.md"
    proc = subprocess.run([sys.executable, str(REPO / "scripts" / "results.py"), "--quick", "--out", str(out),
                           "--fogmwd", fogmwd_bin], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    text = out.read_text()
    for heading in ("## The paper's set-up", "## Beyond the paper", "## Consistency", "## The recorded vehicle log"):
        assert heading in text, heading
    assert "Made at commit" in text and "`fogmwd simulate --runs 2 --seed 1 --smooth --json" in text
    assert "nan" not in text.lower().replace("nanometre", "")


# A folder beside the checkout, as a relative path or as a quoted path part.
NEEDLES = ("../" + "sha" + "red", chr(34) + "sha" + "red" + chr(34))


def test_no_tracked_file_names_a_path_outside_the_repository():
    files = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True).stdout.split()
    if not files:  # not a git checkout (an exported tree): nothing to check against
        return
    outside = []
    for name in files:
        path = REPO / name
        if path.suffix in {".imu", ".png", ".bin", ".parquet"} or not path.is_file():
            continue
        text = path.read_text(errors="ignore")
        # The needles are assembled so that this file does not match itself.
        if any(needle in text for needle in NEEDLES):
            outside.append(name)
    assert not outside, outside
