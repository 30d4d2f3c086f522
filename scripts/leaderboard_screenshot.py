"""Save the top of the generated leaderboard page as docs/leaderboard.png (the README's picture), in
headless Chromium through Playwright:  .venv/bin/python scripts/leaderboard_screenshot.py"""

import shutil
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[1]


def main(page: Path = ROOT / "leaderboard" / "index.html", out: Path = ROOT / "docs" / "leaderboard.png") -> None:
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        raise SystemExit("needs Chromium: sudo bash scripts/system-packages.sh")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox", "--disable-gpu"])
        tab = browser.new_page(viewport={"width": 1280, "height": 900})
        tab.goto(page.as_uri())
        tab.wait_for_load_state("load")
        tab.screenshot(path=str(out))
        browser.close()
    print(f"wrote {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
