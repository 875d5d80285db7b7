"""The experiment entries' generated result tables are what docs/experiments/tables.py makes
of the committed rows; a table edited by hand, or rows changed under it, is found."""

import pytest

from workflow_util import ROOT, load_script


def tables_module():
    return load_script("docs/experiments/tables.py")


def test_every_generated_table_is_what_its_rows_give():
    assert tables_module().main(["--check"]) == 0, "stale tables: run python docs/experiments/tables.py"


def test_a_table_edited_by_hand_is_stale_and_an_unknown_spec_is_refused():
    module = tables_module()
    text = (ROOT / "docs/experiments/feet.md").read_text()
    marker = "<!-- table: feet_myofullbody_5s (python docs/experiments/tables.py) -->\n"
    assert marker in text
    edited = text.replace("| A | 20/20 |", "| A | 19/20 |", 1)
    assert edited != text
    rewritten, changed = module.render(edited, "feet.md")
    assert changed == ["feet_myofullbody_5s"] and rewritten == text
    with pytest.raises(SystemExit, match="no table spec 'nosuch'"):
        module.render(marker.replace("feet_myofullbody_5s", "nosuch") + "<!-- end table -->\n", "x.md")


def test_the_paired_p_and_values_are_written_as_the_entries_write_them():
    module = tables_module()
    assert module.p_value(1.9e-6) == "2·10⁻⁶" and module.p_value(0.0496) == "0.05"
    assert module.value(0.0225, 1000) == "22.5" and module.value(118.2) == "118" and module.value(-1.25) == "−1.2"
