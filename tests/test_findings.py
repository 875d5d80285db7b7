"""docs/findings.md is what docs/findings.py makes of the committed rows, names every paper
finding, and the README points to it near its top."""

import re

from workflow_util import ROOT, load_script


def findings_module():
    return load_script("docs/findings.py")


def test_the_findings_page_is_generated_from_the_committed_rows():
    text = findings_module().render()
    assert (ROOT / "docs/findings.md").read_text() == text, "docs/findings.md is stale: run python docs/findings.py"


def test_every_finding_has_its_number_interval_test_verdict_and_command():
    module = findings_module()
    text = module.render()
    rows = [line for line in text.splitlines() if re.match(r"\| \d+ \|", line)]
    assert {int(line.split("|")[1]) for line in rows} == set(module.PAPER)
    for line in rows:
        cells = [c.strip() for c in line.split("|")[1:-1]]
        assert cells[7] in {"supported", "contradicted", "inconclusive at this n"}, line
        assert ", p = " in cells[6], line
        source = cells[9].strip("`")
        assert f"- `{source}`: `" in text, f"no command for {source}"
    assert len(text.splitlines()) < 60  # two screens


def test_the_readme_points_to_the_findings_near_its_top():
    head = (ROOT / "README.md").read_text().splitlines()[:30]
    assert any("docs/findings.md" in line for line in head)
