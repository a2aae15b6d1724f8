"""docs/results.md is what scripts/make-results.sh writes from the current code: for every
shipped campaign, every table its quick mode's report has (a heading per scenario and setting)
is on the page under the same heading, with the same columns, and with a row for each law the
quick report ranks there. The page's numbers come from the full runs, which a test cannot fly;
its tables' shape and rows come from the campaign files and tools/campaign_report.py, which it
can: a page left from older code or edited by hand fails here.

ctest runs it with WAYGUIDE_BINARY (the `wayguide` command) and WAYGUIDE_SOURCE_DIR."""

import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("WAYGUIDE_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("WAYGUIDE_BINARY", SOURCE / "build" / "wayguide"))
CAMPAIGNS = ["paper", "comparison", "robustness", "tuning", "global_term"]


def tables(text, level):
    """{heading: (header line, [law names])} of the Markdown tables under `level` headings."""
    out, heading, lines = {}, None, text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith(level + " "):
            heading = line[len(level) + 1:].strip()
        elif heading and line.startswith("| rank |"):
            laws = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                laws.append(row.split("|")[2].strip().strip("`"))
            out[heading] = (line, laws)
            heading = None
    return out


@pytest.mark.parametrize("name", CAMPAIGNS)
def test_the_page_has_every_table_of_the_quick_report(name, tmp_path):
    flown = subprocess.run([str(BINARY), "campaign", str(SOURCE / "experiments" / name /
                                                          "campaign.yaml"), "--quick",
                            "--no-plots", "--progress", "never", "-o", str(tmp_path / "c")],
                           capture_output=True, text=True, check=False)
    assert flown.returncode in (0, 1), flown.stderr
    report = subprocess.run(["/usr/bin/python3", str(SOURCE / "tools" / "campaign_report.py"),
                             str(tmp_path / "c"), "--no-figures", "--no-html", "-q"],
                            capture_output=True, text=True, check=False)
    assert report.returncode == 0, report.stderr
    quick = tables((tmp_path / "c" / "report" / "tables.md").read_text(encoding="utf-8"), "###")
    page = tables((SOURCE / "docs" / "results.md").read_text(encoding="utf-8"), "####")
    assert quick, name
    for heading, (header, laws) in quick.items():
        assert heading in page, f"docs/results.md has no table '#### {heading}' ({name})"
        assert page[heading][0] == header, (heading, page[heading][0], header)
        missing = set(laws) - set(page[heading][1])
        assert not missing, f"'{heading}' on the page lacks {sorted(missing)}"
