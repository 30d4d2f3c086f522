"""index.html in a real browser (headless Chromium through Playwright): the tables render with the
expected rows, sorting and a filter work, the plots load, no console error, and a hostile plugin
name stays text. A screenshot is saved as a test artifact (tests/artifacts/leaderboard.png)."""

import copy
import shutil
from pathlib import Path

import pytest

from benchsuite import leaderboard, planning, plugins
from benchsuite.cell import run_cell

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
ARGS = ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
        "--disable-component-update", "--disable-sync"]
ARTIFACTS = Path(__file__).parent / "artifacts"
HOSTILE = "<img src=x onerror=alert(1)><script>alert(2)</script>"

pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="needs Chromium: sudo bash scripts/system-packages.sh")


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    from playwright.sync_api import sync_playwright

    policies = tmp_path_factory.mktemp("policies")
    base = run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0), policy_dir=policies)
    records = [run_cell(planning.rescore_source(base, "map-noise", policies))]  # lqr's row gets a map
    for algorithm, scores in (("lqr", [190.0, 196.0, 199.0]), (HOSTILE, [10.0, 20.0]), ("slow", [50.0, 60.0])):
        for seed, score in enumerate(scores):
            r = copy.deepcopy(base)
            r.update(seed=seed, algorithm=algorithm, key=f"noisy-cartpole-v0/noisy/{algorithm}/smoke/seed{seed}")
            r["metrics"]["return"] = score
            r["curve"] = [{"step": 0, "value": score / 2}, {"step": 10, "value": score}]
            records.append(r)
    out = tmp_path_factory.mktemp("board")
    leaderboard.write(leaderboard.render(records), out)
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        tab = browser.new_page(viewport={"width": 1400, "height": 1000})
        errors, dialogs = [], []
        tab.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        tab.on("pageerror", lambda e: errors.append(str(e)))
        tab.on("dialog", lambda d: (dialogs.append(d.message), d.dismiss()))
        tab.goto((out / "index.html").as_uri())
        tab.wait_for_load_state("load")
        ARTIFACTS.mkdir(exist_ok=True)
        tab.screenshot(path=str(ARTIFACTS / "leaderboard.png"), full_page=True)
        yield tab, errors, dialogs
        browser.close()


def _algorithms(tab, protocol="noisy"):
    return tab.eval_on_selector_all(f"table[data-protocol={protocol}] tbody tr",
                                    "rows => rows.map(r => r.cells[0].textContent)")


def test_tables_render_the_expected_rows_without_console_errors(page):
    tab, errors, _ = page
    names = _algorithms(tab)
    assert names[:3] == ["lqr", "slow", HOSTILE]  # ours, best first
    assert {"lqr", "sac", "pd-sac"} <= set(names[3:])  # then the published rows of 003
    assert tab.locator("h2").all_text_contents() == ["Across tasks", "Reproduction", "noisy-cartpole-v0"]  # 003's
    # report comes from noisy-cartpole-v1, v0's relative that reports it (its lines here: not run)
    v1 = plugins.get_task("noisy-cartpole-v1")
    assert tab.locator("#reproduction tbody tr").count() == len(v1.published) + len(v1.claims) == 15
    assert "provenance" not in tab.locator("#aggregate th").all_text_contents()  # rows have it, an aggregate has none
    iqms = tab.eval_on_selector_all("#aggregate tbody tr", "rows => rows.map(r => r.cells[4].textContent)")
    assert len(iqms) == 3 and all(" range [" in c for c in iqms)  # 2-3 seeds on one task: their range, as in the rows
    assert "provenance" in tab.locator("table[data-protocol=noisy] th").all_text_contents()
    assert errors == []


def test_clicking_a_column_sorts_and_clicking_again_reverses(page):
    tab, _, _ = page
    header = tab.locator("table[data-protocol=noisy] th", has_text="mean [95% CI]")
    header.click()
    descending = _algorithms(tab)
    assert descending == ["lqr", "lqr", "pd-sac", "slow", "sac", HOSTILE]  # 199.2 (published), 195, 165.6, ...
    assert "desc" in header.get_attribute("class")
    header.click()
    assert _algorithms(tab) == list(reversed(descending)) and "asc" in header.get_attribute("class")


def test_a_filter_keeps_only_matching_rows(page):
    tab, _, _ = page
    tab.select_option("#filter-budget", "published")
    assert set(_algorithms(tab)) == {"lqr", "sac", "pd-sac"}
    assert tab.locator("tr.published").count() == tab.locator("tbody tr").count() == 6  # both protocols
    tab.select_option("#filter-budget", "")
    assert HOSTILE in _algorithms(tab)


def test_plots_load(page):
    tab, _, _ = page
    sizes = tab.eval_on_selector_all(".plots img", "imgs => imgs.map(i => [i.complete, i.naturalWidth])")
    assert sizes and all(done and width > 0 for done, width in sizes)


def test_a_rows_map_is_a_thumbnail_in_its_row_linking_to_the_figure(page):
    tab, _, _ = page
    maps = tab.eval_on_selector_all("table[data-protocol=noisy] tbody tr", """rows => rows.map(r => {
        const a = r.querySelector("a img") && r.querySelector("a");
        return [r.cells[0].textContent + " " + r.cells[1].textContent,
                a ? [a.getAttribute("href"), a.firstChild.complete, a.firstChild.naturalWidth] : null];
    })""")
    href, loaded, width = dict(maps)["lqr smoke"]
    assert href == "plots/noisy-cartpole-v0-smoke-lqr-from-noisy-map.svg" and loaded and width > 0
    assert dict(maps)["slow smoke"] is None and dict(maps)["lqr published"] is None
    assert not tab.eval_on_selector_all(".plots img", "imgs => imgs.filter(i => i.src.endsWith('-map.svg')).length")


def test_a_hostile_plugin_name_is_text_and_never_runs(page):
    tab, errors, dialogs = page
    assert dialogs == [] and errors == []
    assert tab.locator("td", has_text="<script>alert(2)</script>").count() >= 1  # shown literally
    assert tab.locator("img[src=x]").count() == 0 and tab.locator("tbody script").count() == 0
