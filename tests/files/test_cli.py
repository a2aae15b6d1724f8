"""The bash completion and the man page generated at build time name every subcommand and
option that the binary's own --help reports."""

import os
import pathlib
import re
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("WAYGUIDE_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("WAYGUIDE_BINARY", SOURCE / "build" / "wayguide"))
SHARE = pathlib.Path(os.environ.get("WAYGUIDE_SHARE", BINARY.parent / "share"))
COMPLETION = SHARE / "bash-completion" / "completions" / "wayguide"


def help_of(*command):
    r = subprocess.run([str(BINARY), *command, "--help"], capture_output=True, text=True,
                       check=True)
    return r.stdout


def subcommands(*command):
    text = help_of(*command)
    if "SUBCOMMANDS:" not in text.upper():
        return []
    listing = re.split(r"(?i)subcommands:\n", text)[1]
    return re.findall(r"^  ([a-z]+)\b", listing, flags=re.M)


def options(*command):
    """The options --help lists (lines "  -o,--out TEXT ...", "  --set TEXT ...")."""
    return sorted(set(re.findall(r"^  (?:-[A-Za-z],)?(--[a-z][a-z0-9-]*)", help_of(*command),
                                 flags=re.M)))


def complete(*words):
    """What the completion offers after `wayguide WORDS...` (the last word being typed)."""
    line = " ".join(["wayguide", *words])
    script = (f"source {COMPLETION}; COMP_WORDS=(wayguide {' '.join(words)}); "
              f"COMP_CWORD={len(words)}; COMP_LINE='{line}'; _wayguide; "
              "printf '%s\\n' \"${COMPREPLY[@]}\"")
    r = subprocess.run(["bash", "-c", script], capture_output=True, text=True, check=True)
    return set(r.stdout.split())


def commands():
    out = [()]
    for name in subcommands():
        out.append((name,))
        out.extend((name, sub) for sub in subcommands(name))
    return out


def test_the_completion_offers_every_subcommand_and_option():
    assert COMPLETION.is_file(), COMPLETION
    top = subcommands()
    assert "run" in top
    assert set(top) <= complete("")
    for command in commands():
        offered = complete(*command, "--")
        missing = [o for o in options(*command) if o not in offered]
        assert not missing, (command, missing)
    assert "--set" in complete("run", "--")
    assert complete("run", "--progress", "") == {"auto", "always", "never"}
    assert complete("run", "--pro") == {"--progress"}


def test_the_man_page_documents_every_subcommand():
    page = SHARE / "man" / "man1" / "wayguide.1"
    if not page.exists():
        pytest.skip("help2man is not installed: no man page")
    text = page.read_text()
    for name in subcommands():
        assert f"wayguide {name}" in text, name
    assert "EXIT STATUS" in text and "--set" in text.replace("\\-", "-")


@pytest.mark.parametrize("args, says", [
    (["run", "--guidence", "agsmc"], "unknown option '--guidence' for 'wayguide run'; "
                                     "did you mean '--guidance'?"),
    (["run", "--no-plot"], "did you mean '--no-plots'?"),
    (["rnu"], "unknown command 'rnu'; did you mean 'run'?"),
    (["campaign", "merge", "--ot", "x"], "for 'wayguide campaign merge'; did you mean '--out'?"),
    (["run", "--log-evry=2"], "did you mean '--log-every'?"),
])
def test_a_misspelt_command_or_option_is_named_with_the_closest(args, says):
    r = subprocess.run([str(BINARY), *args], capture_output=True, text=True, check=False)
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith("wayguide: error: "), r.stderr
    assert says in r.stderr, r.stderr


def test_every_command_line_error_says_wayguide_error():
    # CLI11's own errors too: a value it cannot read, an option it does not know at all.
    for args in (["run", "--log-every", "x"], ["run", "--zzzzzzzzzz"], []):
        r = subprocess.run([str(BINARY), *args], capture_output=True, text=True, check=False)
        assert r.returncode == 2, (args, r.stderr)
        assert r.stderr.startswith("wayguide: error: "), (args, r.stderr)
    # After `--` nothing is an option, and a correct command line is left alone.
    r = subprocess.run([str(BINARY), "run", "--", "--guidence"], capture_output=True, text=True,
                       check=False)
    assert "did you mean" not in r.stderr


def test_a_step_count_out_of_range_says_so_in_a_line():
    r = subprocess.run([str(BINARY), "run", "--log-every", "0"], capture_output=True, text=True,
                       check=False)
    assert r.returncode == 2
    first = r.stderr.splitlines()[0]
    assert first == ("wayguide: error: --log-every: must be a whole number of steps, 1 or more, "
                     "got 0"), first


@pytest.mark.parametrize("command", [()] + [(c,) for c in ("run", "campaign", "identify", "plan")])
def test_help_fits_a_hundred_columns_and_keeps_every_word(command):
    text = help_of(*command)
    too_long = [line for line in text.splitlines() if len(line) > 100]
    assert not too_long, too_long
    # Wrapping moves words, it never drops one: every choice of --guidance is still listed.
    if command == ("run",):
        flat = re.sub(r"\s+", "", text)
        for law in ("agsmc_capped", "super_twisting", "unsupervised"):
            assert law in flat


def test_an_output_folder_named_like_an_option_gets_its_figures(tmp_path):
    # "-h" reached the plotting script as its first argument, which argparse read as --help.
    r = subprocess.run([str(BINARY), "run", "--out=-h", "--set", "simulation.duration=2"],
                       cwd=tmp_path, capture_output=True, text=True, check=False)
    assert r.returncode in (0, 1), r.stderr
    assert "figures were not drawn" not in r.stderr, r.stderr
    assert any((tmp_path / "-h" / "figures").glob("*.png")), r.stderr


def test_a_campaign_in_worker_processes_reports_its_progress(tmp_path):
    """The comparison campaign holds the MPC, so -j 2 flies it in two worker processes, which
    report nothing themselves: the parent counts their journals and prints the same lines as a
    campaign on threads, the failed runs among them, and a last line once merged."""
    out = tmp_path / "c"
    r = subprocess.run([str(BINARY), "campaign", SOURCE / "experiments/comparison/campaign.yaml",
                        "--quick", "--no-plots", "-j", "2", "--progress", "always", "-o", out],
                       capture_output=True, text=True, check=False)
    assert r.returncode in (0, 1), r.stderr  # 1: some runs did not complete
    assert "2 worker processes" in r.stderr, r.stderr
    lines = [tuple(map(int, m)) for m in
             re.findall(r"campaign 'comparison': (\d+)/(\d+) runs, (\d+) failed", r.stderr)]
    rows = (out / "runs.csv").read_text().splitlines()[1:]
    total = len(rows)
    assert any(done < total for done, _, _ in lines), r.stderr  # while the workers fly
    assert all(t == total for _, t, _ in lines)
    assert [d for d, _, _ in lines] == sorted(d for d, _, _ in lines)  # never goes back
    header = (out / "runs.csv").read_text().splitlines()[0].split(",")
    status = header.index("status")
    not_completed = sum(1 for row in rows if row.split(",")[status] != "completed")
    assert lines[-1] == (total, total, not_completed), r.stderr


def test_a_dry_run_estimates_the_campaigns_time_from_a_sample_of_each_law():
    """--dry-run flies nothing but a 2 s sample of each law's first run, and says what the whole
    campaign would cost from it; the combinations are still listed on stdout, alone."""
    r = subprocess.run([str(BINARY), "campaign", SOURCE / "experiments/paper/campaign.yaml",
                        "--dry-run", "-j", "2"], capture_output=True, text=True, check=True)
    assert r.stdout.splitlines() == ["paper\tpaper"], r.stdout
    m = re.search(r"^estimate: about (\d+) s of CPU, about (\d+) s on 2 at once \(.*CPU per "
                  r"simulated second: (.*)\)$", r.stderr, flags=re.M)
    assert m, r.stderr
    cpu, wall = int(m.group(1)), int(m.group(2))
    assert cpu >= 1 and wall <= cpu, r.stderr
    laws = re.findall(r"(\S+) [0-9.e+-]+ ms", m.group(3))
    assert laws == ["agsmc", "unsupervised", "mpc", "mpc-do"], m.group(3)


def test_an_interrupted_campaign_report_leaves_the_earlier_one(tmp_path):
    """Ctrl-C while the report's figures are drawn: the report folder and report.html are the
    earlier ones, byte for byte, and no part of the new report is left beside them."""
    import signal

    out = tmp_path / "c"
    r = subprocess.run([str(BINARY), "campaign", SOURCE / "experiments/paper/campaign.yaml",
                        "--quick", "-q", "--no-plots", "-o", out],
                       capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    script = [os.environ.get("WAYGUIDE_TEST_PYTHON", "/usr/bin/python3"),
              str(SOURCE / "tools" / "campaign_report.py"), str(out)]
    assert subprocess.run(script, capture_output=True, check=False).returncode == 0

    def snapshot():
        files = sorted(p for p in tmp_path.rglob("*") if p.is_file() and "trajectories" not in p.parts)
        return {p.relative_to(tmp_path): p.read_bytes() for p in files}

    before = snapshot()
    # A new title changes tables.md, which is written before the first figure.
    p = subprocess.Popen(script + ["--title", "another title"], stderr=subprocess.PIPE, text=True)
    seen = []
    for line in p.stderr:
        seen.append(line)
        if "plotting 1/" in line:
            p.send_signal(signal.SIGINT)
            break
    rest = p.stderr.read()
    assert p.wait(timeout=60) == 130, "".join(seen) + rest
    assert "interrupted" in rest, rest
    assert snapshot() == before
    assert not [q for q in out.iterdir() if ".partial" in q.name]


def test_the_figures_are_drawn_by_the_interpreter_wayguide_python_names(tmp_path):
    """A venv's or conda's python draws the figures when WAYGUIDE_PYTHON names it; a missing one
    is a warning that names it, and the results stay whole."""
    marker = tmp_path / "used"
    wrapper = tmp_path / "python"
    wrapper.write_text(f"#!/bin/sh\ntouch '{marker}'\nexec /usr/bin/python3 \"$@\"\n")
    wrapper.chmod(0o755)
    env = dict(os.environ, WAYGUIDE_PYTHON=str(wrapper))
    r = subprocess.run([str(BINARY), "run", "--set", "simulation.duration=1", "-o", tmp_path / "a"],
                       env=env, capture_output=True, text=True, check=False)
    assert r.returncode in (0, 1), r.stderr
    assert marker.exists(), r.stderr
    assert any((tmp_path / "a" / "figures").glob("*.png")), r.stderr
    env["WAYGUIDE_PYTHON"] = str(tmp_path / "absent")
    r = subprocess.run([str(BINARY), "run", "--set", "simulation.duration=1", "-o", tmp_path / "b"],
                       env=env, capture_output=True, text=True, check=False)
    assert r.returncode in (0, 1), r.stderr
    assert f"no figures: {tmp_path / 'absent'}" in r.stderr, r.stderr
    assert "WAYGUIDE_PYTHON" in r.stderr, r.stderr
    assert (tmp_path / "b" / "summary.csv").exists()
