#!/usr/bin/env python3
"""A screenshot of the browser station (headless Chromium), for the README.

Usage: station_screenshot.py URL FILE.png [--wait S] [--engage]
  URL: the line motioncue-station (or motioncue-suite --station) printed, with its token.
"""
import sys
import time

from station_browser import browser


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    wait = float(sys.argv[sys.argv.index("--wait") + 1]) if "--wait" in sys.argv else 12
    d = browser()
    try:
        d.get(sys.argv[1])
        time.sleep(wait)
        d.save_screenshot(sys.argv[2])
    finally:
        d.quit()


if __name__ == "__main__":
    main()
