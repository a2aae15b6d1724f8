#!/usr/bin/python3
"""report.html in a real browser: `wayguide run` (with obstacles, κ and α gains) and `wayguide
campaign` each write one; headless Chromium loads it from disk with the network off and

  - no script error: the page's own count (<html data-errors>, which catches uncaught errors,
    rejected promises and console.error) is 0, and the browser's console shows no error;
  - every plot drawn: <html data-plots> equals the number of plot <div>s;
  - plots on the screen: a screenshot with enough non-white pixels, several distinct colours,
    and each guidance law's colour from tools/wayguide_style.py.

    report_html_test.py WAYGUIDE_BINARY SOURCE_DIR WORK_DIR

Exits 77 (skipped, with the reason) only where /usr/bin/chromium is absent.
"""
import os
import re
import shutil
import signal
import subprocess
import sys

CHROMIUM = "/usr/bin/chromium"
SKIP = 77
LAWS = ["agsmc", "asmc", "super_twisting"]


def fail(message):
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def run(argv, log):
    with open(log, "w") as f:
        rc = subprocess.call(argv, stdout=f, stderr=subprocess.STDOUT)
    if rc != 0:
        fail(f"{' '.join(argv)} exited {rc}:\n{open(log).read()}")
    return open(log).read()


def chromium(args, url, timeout=240, attempts=2):
    """Runs headless Chromium on `url`. A browser that has not exited after `timeout` s (it hangs
    now and then on a loaded machine, before the page is even read) is killed with its whole
    process group and started again with a fresh profile; the page's own failures are not
    retried: they come back as the exit status and the log."""
    for attempt in range(1, attempts + 1):
        profile = args["profile"] + ("" if attempt == 1 else f"-attempt{attempt}")
        argv = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
                "--enable-unsafe-swiftshader", "--no-first-run", "--disable-extensions",
                "--disable-background-networking", "--enable-logging=stderr", "--v=0",
                "--virtual-time-budget=60000", "--user-data-dir=" + profile] + args["extra"] + [url]
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             start_new_session=True)
        try:
            out, err = p.communicate(timeout=timeout)
            return p.returncode, out.decode("utf-8", "replace"), err.decode("utf-8", "replace")
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.communicate()
            print(f"note: chromium did not exit within {timeout} s (attempt {attempt} of "
                  f"{attempts}); killed", file=sys.stderr)
    fail(f"chromium did not exit within {timeout} s in {attempts} attempts: {url}")


def console_errors(log):
    """Console lines of the page that report an error (the browser's own notes on its software
    WebGL are not the page's)."""
    out = []
    for line in log.splitlines():
        if ":CONSOLE" not in line or "GL Driver Message" in line or "WebGL" in line:
            continue
        if re.search(r"Uncaught|Error|error|Failed|failed", line):
            out.append(line)
    return out


def hex_rgb(colour):
    return tuple(int(colour[i:i + 2], 16) for i in (1, 3, 5))


def check_pixels(png, colours, label):
    import matplotlib.image as mpimg
    import numpy as np

    img = mpimg.imread(png)[:, :, :3]
    rgb = (img * 255).round().astype(int)
    non_white = np.any(rgb < 235, axis=2)
    share = non_white.mean()
    quantised = (rgb // 16).reshape(-1, 3)
    distinct = len({tuple(c) for c in quantised[::7]})
    print(f"{label}: {rgb.shape[1]}x{rgb.shape[0]} screenshot, {100 * share:.1f} % non-white, "
          f"{distinct} distinct colours")
    if share < 0.015:
        fail(f"{label}: only {100 * share:.2f} % of the screenshot is not white: plots not drawn")
    if distinct < 12:
        fail(f"{label}: {distinct} distinct colours in the screenshot: plots not drawn")
    for law, colour in colours.items():
        target = np.array(hex_rgb(colour))
        near = np.all(np.abs(rgb - target) <= 24, axis=2).sum()
        if near < 150:
            fail(f"{label}: {law}'s colour {colour} covers {near} pixels: its curves are not drawn")
        print(f"{label}: {law} ({colour}): {near} pixels")


def check_page(path, work, colours, label):
    html = open(path, encoding="utf-8").read()
    if re.search(r"<script[^>]+src=|<link[^>]+href=\"?https?:", html):
        fail(f"{label}: report.html loads something from elsewhere")
    plots = len(re.findall(r'<div class="plot" id=', html))
    if plots < 2:
        fail(f"{label}: report.html has {plots} plots")
    profile = os.path.join(work, f"profile-{label}")
    url = "file://" + os.path.abspath(path)
    rc, dom, log = chromium({"profile": profile, "extra": ["--dump-dom"]}, url)
    if rc != 0:
        fail(f"{label}: chromium --dump-dom exited {rc}:\n{log[-3000:]}")
    m = re.search(r'<html[^>]*data-errors="(\d+)"[^>]*data-plots="(\d+)"', dom)
    if not m:
        fail(f"{label}: the page's scripts did not run (no data-errors/data-plots on <html>)")
    errors, drawn = int(m.group(1)), int(m.group(2))
    last = re.search(r'data-last-error="([^"]*)"', dom)
    print(f"{label}: {drawn}/{plots} plots drawn, {errors} script errors")
    if errors:
        fail(f"{label}: {errors} script errors, the last: {last.group(1) if last else '?'}")
    if drawn != plots:
        fail(f"{label}: {drawn} of {plots} plots drawn")
    bad = console_errors(log)
    if bad:
        fail(f"{label}: console errors:\n" + "\n".join(bad))
    shot = os.path.join(work, f"{label}.png")
    rc, _, log = chromium({"profile": profile, "extra": ["--window-size=1400,2400",
                                                         "--hide-scrollbars",
                                                         f"--screenshot={shot}"]}, url)
    if rc != 0 or not os.path.isfile(shot):
        fail(f"{label}: chromium --screenshot exited {rc}:\n{log[-3000:]}")
    bad = console_errors(log)
    if bad:
        fail(f"{label}: console errors:\n" + "\n".join(bad))
    check_pixels(shot, colours, label)


def main(argv):
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    wayguide, source, work = argv[1], argv[2], argv[3]
    if not os.access(CHROMIUM, os.X_OK):
        print(f"SKIPPED: {CHROMIUM} is not installed (Debian package chromium; "
              "scripts/setup.sh installs it): report.html not checked in a browser")
        return SKIP
    sys.path.insert(0, os.path.join(source, "tools"))
    import wayguide_style as style

    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    # A run: the paper's scenario with two obstacles beside its path, three laws (κ and α).
    scenario = os.path.join(work, "scenario.yaml")
    with open(os.path.join(source, "experiments/paper/scenario.yaml"), encoding="utf-8") as f:
        text = f.read()
    with open(scenario, "w", encoding="utf-8") as f:
        f.write(text + "\nenvironment:\n  obstacles:\n"
                "    - {type: box, min: [1.4, 0.2, 0], max: [1.8, 0.6, 1.2]}\n"
                "    - {type: cylinder, center: [-0.5, 0.5], radius: 0.15, z_min: 0, z_max: 1.5}\n")
    out = os.path.join(work, "run")
    log = run([wayguide, "run", scenario, "-g", ",".join(LAWS), "--reproducible", "-o", out],
              os.path.join(work, "run.log"))
    if "plotting" not in log or ".partial." in log:
        fail(f"the run's plotting printed no progress, or the temporary folder's name:\n{log}")
    if not os.path.isfile(os.path.join(out, "obstacles.json")):
        fail("the run wrote no obstacles.json")
    for f in ["fig4_paths.png", "fig4_paths.pdf", "fig3_super_twisting.pdf"]:
        if not os.path.isfile(os.path.join(out, "figures", f)):
            fail(f"the run wrote no figures/{f}")
    check_page(os.path.join(out, "report.html"), work,
               {law: style.law_style(law)[0] for law in LAWS}, "run")
    # A campaign: two settings (one a sweep), two laws, two seeds.
    campaign = os.path.join(work, "campaign.yaml")
    with open(campaign, "w", encoding="utf-8") as f:
        f.write(f"name: browser\nscenarios: [{os.path.join(source, 'experiments/paper/scenario.yaml')}]\n"
                "methods: [agsmc, super_twisting]\nseeds: [1, 2]\n"
                "settings:\n"
                "  - name: noisy\n"
                "    set: {simulation.duration: 4}\n"
                "    measurement: {position_noise: 0.002}\n"
                "  - sweep: {name: pole, path: reference.pole, values: [1, 2]}\n"
                "    set: {simulation.duration: 4}\n"
                "trajectories: {seed: 1, settings: [noisy]}\n")
    cout = os.path.join(work, "campaign")
    log = run([wayguide, "campaign", campaign, "-j", "2", "--progress", "never", "-o", cout],
              os.path.join(work, "campaign.log"))
    if "plotting" not in log:
        fail(f"the campaign's report printed no progress:\n{log}")
    check_page(os.path.join(cout, "report.html"), work,
               {law: style.law_style(law)[0] for law in ["agsmc", "super_twisting"]}, "campaign")
    print("report.html: no console error, every plot drawn, in headless Chromium")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
