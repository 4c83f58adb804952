#!/usr/bin/python3
"""The page of `tdswitch-monitor serve` in headless Chromium (selenium), for tests/deploy/
monitor_serve_browser_test.sh and bench/serve_bench.py.

  serve_browser.py live URL RUN CSV DONE_FILE SCREENSHOT
      During a lockstep run: the page lists the run's participants and the TD std pane's point count
      grows between two reads; once DONE_FILE exists (the launch ended), the series the page holds
      equal episodes.csv value for value as the CSV prints them (%.9g), and the TD std pane plots
      the chosen agent's. Screenshot at the end.
  serve_browser.py recorded URL PATH CSV SCREENSHOT
      The recorded run PATH opens from --runs; its switch pane has as many "on" episodes as the CSV.
  serve_browser.py malformed URL BAD_PATH GOOD_PATH
      A run folder with a malformed episodes.csv shows an error naming its line; another still opens.
  serve_browser.py open_time URL PATH
      Prints the seconds from choosing PATH to its panes drawn (a bench, not a test).
Exits 0, or 1 with a message; every wait has a timeout.
"""
import csv
import os
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service


def browser():
    o = webdriver.ChromeOptions()
    o.binary_location = "/usr/bin/chromium"
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--window-size=1400,1300", "--user-data-dir=" + tempfile.mkdtemp(prefix="tdswitch-chromium-")):
        o.add_argument(flag)
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
    d.set_page_load_timeout(120)  # a loaded 2-core machine starts Chromium slowly
    d.set_script_timeout(60)
    return d


def until(what, check, timeout_s, period_s=0.2):
    deadline = time.monotonic() + timeout_s
    while True:
        v = check()
        if v:
            return v
        if time.monotonic() > deadline:
            sys.exit(f"FAIL: timed out after {timeout_s} s waiting for {what}")
        time.sleep(period_s)


def csv_rows(path):
    by_agent = {}
    for r in csv.DictReader(open(path)):
        by_agent.setdefault(r["agent"], []).append(r)
    return by_agent


def g9(v):
    return "%.9g" % v


def compare(page_rows, csv_by_agent):
    """The page's [episode, td_std, td_mean, success_ratio, on] rows against the CSV's, printed as it prints them."""
    if sorted(page_rows) != sorted(csv_by_agent):
        sys.exit(f"FAIL: agents on the page {sorted(page_rows)}, in episodes.csv {sorted(csv_by_agent)}")
    n = 0
    for agent, rows in csv_by_agent.items():
        mine = page_rows[agent]
        if len(mine) != len(rows):
            sys.exit(f"FAIL: {agent}: the page holds {len(mine)} episodes, episodes.csv {len(rows)}")
        for p, r in zip(mine, rows):
            want = (r["episode"], r["td_std"], r["td_mean"], r["success_ratio"], r["learning_on"])
            got = (str(p[0]), g9(p[1]), g9(p[2]), g9(p[3]), str(p[4]))
            if got != want:
                sys.exit(f"FAIL: {agent} episode {r['episode']}: page {got}, episodes.csv {want}")
            n += 1
    return n


def live(url, run, csv_path, done_file, shot):
    d = browser()
    try:
        d.get(url)
        until("the live run listed", lambda: d.execute_script(
            "return (document.getElementById('source').dataset.options || '').includes('live:' + arguments[0]);", run), 90)
        d.execute_script("const s = document.getElementById('source'); s.value = 'live:' + arguments[0];"
                         "s.dispatchEvent(new Event('change'));", run)
        roles = until("the run's participants on the page", lambda: d.execute_script(
            "const r = tdswitch.live.runs[arguments[0]]; return r && r.participants && r.participants.length >= 5 &&"
            " document.getElementById('participants').innerText.includes('plant') ? r.participants.map(p => p.role) : null;", run), 90)
        print("participants on the page:", ", ".join(roles))
        count = "return tdswitch.source === 'live:' + arguments[0] ? tdswitch.graphs.td_std.numRows() : -1;"
        first = until("points in the TD std pane", lambda: (d.execute_script(count, run) or 0) > 1 and d.execute_script(count, run), 120)
        second = until("more points in the TD std pane", lambda: (lambda n: n if n > first else None)(d.execute_script(count, run)), 120)
        print(f"TD std pane: {first} points, then {second}")
        until("the end of the run", lambda: os.path.exists(done_file), 600, 0.5)
        until("the run's end on the page", lambda: d.execute_script("return tdswitch.live.runs[arguments[0]].ended;", run), 30)
        want = csv_rows(csv_path)
        total = sum(len(v) for v in want.values())
        held = "const e = tdswitch.live.runs[arguments[0]].episodes; return Object.values(e).reduce((n, a) => n + a.length, 0);"
        until("every episode on the page", lambda: d.execute_script(held, run) >= total, 30)
        n = compare(d.execute_script("return tdswitch.live.runs[arguments[0]].episodes;", run), want)
        plotted = d.execute_script("return tdswitch.plotted.td_std;")
        agent_rows = [[r[0], r[1]] for r in d.execute_script("return tdswitch.live.runs[arguments[0]].episodes[arguments[1]];", run, plotted["agent"])]
        if plotted["rows"] != agent_rows or d.execute_script("return tdswitch.graphs.td_std.numRows();") != len(agent_rows):
            sys.exit("FAIL: the TD std pane does not plot the held series of " + plotted["agent"])
        print(f"OK: live: {n} rows of episodes.csv equal the page's series value for value; TD std pane {len(agent_rows)} points")
        d.save_screenshot(shot)
    finally:
        d.quit()


def open_recorded(d, url, path):
    d.get(url)
    until("the recorded runs listed", lambda: d.execute_script(
        "return document.getElementById('source').dataset.options || '';").find("run:" + path) >= 0, 30)
    t0 = time.monotonic()
    d.execute_script("const s = document.getElementById('source'); s.value = 'run:' + arguments[0];"
                     "s.dispatchEvent(new Event('change'));", path)
    until("the recorded run drawn", lambda: d.execute_script(
        "return tdswitch.recorded && tdswitch.recorded.path === arguments[0] && (tdswitch.recorded.error ||"
        " (tdswitch.recorded.view && tdswitch.graphs.switch.numRows() > 1));", path), 60, 0.02)
    return time.monotonic() - t0


def recorded(url, path, csv_path, shot):
    d = browser()
    try:
        open_recorded(d, url, path)
        want = csv_rows(csv_path)
        agent = d.execute_script("return tdswitch.plotted.switch.agent;")
        on_page = sum(1 for r in d.execute_script("return tdswitch.plotted.switch.rows;") if r[1] == 1)
        on_csv = sum(1 for r in want[agent] if r["learning_on"] == "1")
        if on_page != on_csv:
            sys.exit(f"FAIL: recorded {path}: switch pane of {agent} has {on_page} 'on' episodes, episodes.csv {on_csv}")
        n = compare(d.execute_script("return tdswitch.recorded.view.agents;"), want)
        changes = d.execute_script("return tdswitch.recorded.view.changes.length;")
        print(f"OK: recorded {path}: switch pane of {agent}: {on_page} 'on' episodes as in episodes.csv; {n} rows equal; {changes - 1} changes marked")
        d.save_screenshot(shot)
    finally:
        d.quit()


def malformed(url, bad, good):
    d = browser()
    try:
        open_recorded(d, url, bad)
        text = d.find_element("id", "status").text
        if "line 3" not in text or bad not in text:
            sys.exit(f"FAIL: malformed {bad}: the page says '{text}', not its file and line")
        print(f"OK: malformed run: the page says '{text}'")
        open_recorded(d, url, good)
        if d.execute_script("return tdswitch.recorded.error || null;"):
            sys.exit("FAIL: the good run did not open after the malformed one")
        print(f"OK: {good} still opens")
    finally:
        d.quit()


def open_time(url, path):
    d = browser()
    try:
        s = open_recorded(d, url, path)
        rows = d.execute_script("return tdswitch.graphs.td_std.numRows();")
        print(f"open {path}: {s:.3f} s in headless Chromium ({rows} points in the TD std pane, decimated:"
              f" {d.execute_script('return tdswitch.recorded.view.decimated;')}; in the page:"
              f" {d.execute_script('return JSON.stringify(tdswitch.recorded.timing);')})")
        t0 = time.monotonic()
        d.execute_script("zoomed(40001, 40500);")  # as a zoom by the mouse calls it
        until("the zoomed window at full resolution", lambda: d.execute_script(
            "const v = tdswitch.recorded.view; return v.from === 40001 && !v.decimated && tdswitch.graphs.td_std.numRows() === 500;"), 60, 0.02)
        print(f"zoom to episodes 40001-40500: {time.monotonic() - t0:.3f} s to full resolution (500 points)")
    finally:
        d.quit()


if __name__ == "__main__":
    mode, args = sys.argv[1], sys.argv[2:]
    {"live": live, "recorded": recorded, "malformed": malformed, "open_time": open_time}[mode](*args)
