#!/usr/bin/env python3
"""The browser station in a real browser (headless Chromium through Selenium) against the
running suite on loopback: the page without the token is refused; with it, it loads and shows the
mode; an invalid parameter shows its reason and sends nothing; a set is stored from the page;
ENGAGE with its confirmation brings the base to ENGAGED; the plots change between two screenshots
taken while flying (kept, with one at tablet size, where the page must fit); EMERGENCY STOP by key
(Escape) and by button stops the base, checked on the platform's own state (the console's status)
and its log. Every process is stopped at the end, pass or fail.

Usage: station_browser.py BUILD_DIR DOMAIN PORT [--screenshot FILE.png]
"""
import os
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support import expected_conditions as EC
from selenium.common.exceptions import TimeoutException
from selenium.webdriver.support.ui import WebDriverWait

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIGS = os.path.join(HERE, "..", "..", "configs")


LOOP_SERVICES = ("flight", "washout", "actuators", "platform")


def realtime_permitted():
    """Whether this process may give its children SCHED_FIFO (root, or an RLIMIT_RTPRIO)."""
    return os.geteuid() == 0 or resource.getrlimit(resource.RLIMIT_RTPRIO)[0] > 0


class Suite:
    def __init__(self, bins, domain, tmp):
        self.bins, self.domain, self.tmp, self.procs = bins, str(domain), tmp, []

    def start(self, svc, *args, ready=True):
        log = open(os.path.join(self.tmp, svc + ".log"), "w")
        # The loop services real-time wherever the test may give it, as the C++ tests' suites
        # (tests/integration/suite_fixture.hpp) run them: at normal priority, beside the other
        # tests of a ctest -j2 run, the chain stalled past the base's 50 ms watchdog and the base
        # faulted mid-test ("actuator commands stopped").
        if svc in LOOP_SERVICES and realtime_permitted():
            args = (*args, "--realtime")
        p = subprocess.Popen([os.path.join(self.bins, "motioncue-" + svc), "--domain", self.domain,
                              *args], stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append((svc, p))
        if ready:
            self.wait_log(svc, "motioncue-%s: ready" % svc, 30)
        return p

    def log(self, svc):
        with open(os.path.join(self.tmp, svc + ".log")) as f:
            return f.read()

    def wait_log(self, svc, text, timeout):
        end = time.time() + timeout
        while time.time() < end:
            if text in self.log(svc):
                return
            time.sleep(0.1)
        raise AssertionError("%s never said %r:\n%s" % (svc, text, self.log(svc)))

    def status(self):
        return subprocess.run([os.path.join(self.bins, "motioncue-console"), "--domain",
                               self.domain, "status"], capture_output=True, text=True).stdout

    def stop(self):
        for _, p in reversed(self.procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for _, p in self.procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)


def periodic_scenario(tmp):
    """A smooth track, periodic over 4 s (the suite's tests' own), replayed with --repeat."""
    import math
    csv = os.path.join(tmp, "periodic.csv")
    with open(csv, "w") as f:
        f.write("t,fx,fy,fz,p,q,r,on_ground,touchdown,turbulence\n")
        w = 2 * math.pi / 4.0
        for k in range(2000):
            t = k / 500.0
            f.write("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,0,0,0\n" % (
                t, 1.5 * math.sin(w * t), 0.8 * math.sin(2 * w * t), -9.80665 + 0.6 * math.sin(w * t),
                0.1 * math.sin(w * t), 0.05 * math.sin(2 * w * t), 0.04 * math.cos(w * t)))
    yaml = os.path.join(tmp, "periodic.yaml")
    with open(yaml, "w") as f:
        f.write("name: periodic\ntype: csv\nfile: periodic.csv\n")
    return yaml


def browser():
    o = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1280,720", "--autoplay-policy=no-user-gesture-required"):
        o.add_argument(a)
    o.binary_location = "/usr/bin/chromium"
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def mode_is(driver, text, timeout=60):
    WebDriverWait(driver, timeout).until(
        EC.text_to_be_present_in_element((By.ID, "mode"), text),
        "the page never showed %r (it shows %r)" % (text, driver.find_element(By.ID, "mode").text))


def clear_answer(d):
    d.execute_script("document.getElementById('answer').textContent = '';")


def answer_is(d, text, timeout=20):
    WebDriverWait(d, timeout).until(
        EC.text_to_be_present_in_element((By.ID, "answer"), text),
        "the answer never said %r (it says %r)" % (text, d.find_element(By.ID, "answer").text))


def invalid_parameter_sends_nothing(d, s):
    """An out-of-bounds value shows its reason on the page, and no request reaches the
    supervisor (it logs each one it gets)."""
    d.find_element(By.CSS_SELECTOR, "#params-box summary").click()
    field = WebDriverWait(d, 10).until(EC.presence_of_element_located(
        (By.CSS_SELECTOR, 'input[data-name="sway_roll.W3"]')))
    before = s.log("supervisor").count(": request ")
    field.clear()
    field.send_keys("1e9")
    clear_answer(d)
    d.find_element(By.CSS_SELECTOR, 'button[data-set="sway_roll.W3"]').click()
    answer_is(d, "is outside")
    assert "refused" in d.find_element(By.ID, "answer").get_attribute("class")
    time.sleep(1)  # an absence: anything sent would have reached the supervisor by now
    assert s.log("supervisor").count(": request ") == before, s.log("supervisor")
    field.clear()
    field.send_keys("60")  # and a valid one is sent and applied
    clear_answer(d)
    d.find_element(By.CSS_SELECTOR, 'button[data-set="sway_roll.W3"]').click()
    answer_is(d, "params: done")
    s.wait_log("supervisor", "applied", 10)
    d.execute_script("document.getElementById('params-box').open = false; window.scrollTo(0, 0);")


def store_a_set(d, store):
    """The set stored from the page, under a name, in the station's directory; a second store
    under that name is refused with the reason until 'replace' is ticked."""
    d.find_element(By.ID, "store-name").send_keys("from-the-page")
    clear_answer(d)
    d.find_element(By.ID, "store").click()
    answer_is(d, "params: done")
    path = os.path.join(store, "from-the-page.yaml")
    assert os.path.exists(path), os.listdir(store) if os.path.isdir(store) else store
    with open(path) as f:
        assert "sway_roll.W3 50 -> 60" in f.read(), "the stored set lacks the change"
    clear_answer(d)
    d.find_element(By.ID, "store").click()
    answer_is(d, "stored already")
    d.find_element(By.ID, "replace").click()
    clear_answer(d)
    d.find_element(By.ID, "store").click()
    answer_is(d, "params: done")


def fits_a_tablet(d, screenshot):
    """At 768 x 1024 (a tablet, portrait) nothing is wider than the screen, and the emergency
    stop is on it, whole, without scrolling."""
    d.set_window_size(768, 1024)
    time.sleep(0.5)  # the layout
    wide = d.execute_script("return document.documentElement.scrollWidth - window.innerWidth")
    over = d.execute_script(
        "return Array.from(document.querySelectorAll('body *')).filter((e) =>"
        " e.getBoundingClientRect().right > window.innerWidth + 1).slice(0, 5).map((e) =>"
        " e.tagName + '#' + e.id + '.' + e.className + ' ' + Math.round(e.getBoundingClientRect().right));")
    assert wide <= 0, "the page is %d px wider than a tablet's screen: %s" % (wide, over)
    r = d.execute_script("const r = document.getElementById('estop').getBoundingClientRect();"
                         "return [r.left, r.top, r.right, r.bottom, window.innerWidth];")
    assert r[0] >= 0 and r[1] >= 0 and r[2] <= r[4] and r[3] <= 400, r
    if screenshot:
        d.save_screenshot(screenshot.replace(".png", "-tablet.png"))
    d.set_window_size(1280, 720)


def run(bins, domain, port, screenshot, tmp):
    s = Suite(bins, domain, tmp)
    d = None
    try:
        aw4g = os.path.join(CONFIGS, "washout", "AW4G.yaml")
        s.start("supervisor", "--params", aw4g)
        s.start("platform")
        s.start("actuators")
        s.start("washout", "--params", aw4g)
        s.start("flight", "--scenario", periodic_scenario(tmp), "--wait-subscribers", "1",
                "--repeat", ready=False)
        store = os.path.join(tmp, "sets")
        s.start("station", "--listen", "127.0.0.1:%d" % port, "--store-dir", store)
        url = re.search(r"open (http://\S+)", s.log("station")).group(1)
        d = browser()
        d.get("http://127.0.0.1:%d/" % port)  # without the token
        assert "the station's token is needed" in d.page_source, d.page_source[:300]
        assert "EMERGENCY STOP" not in d.page_source, "the page without the token"
        d.get(url)
        mode_is(d, "MOTION PARKED")
        assert "token=" not in d.current_url, "the token left in the address bar"
        invalid_parameter_sends_nothing(d, s)
        store_a_set(d, store)

        d.find_element(By.ID, "engage").click()
        WebDriverWait(d, 10).until(EC.alert_is_present()).accept()  # the confirmation
        mode_is(d, "MOTION ENGAGED")
        time.sleep(3)  # the plots fill
        first = d.get_screenshot_as_png()
        time.sleep(1.5)
        second = d.get_screenshot_as_png()
        assert first != second, "the plots did not change while flying"
        if screenshot:
            with open(screenshot, "wb") as f:
                f.write(second)
        fits_a_tablet(d, screenshot)

        d.find_element(By.TAG_NAME, "body").send_keys(Keys.ESCAPE)  # the key
        mode_is(d, "EMERGENCY STOP")
        assert "EMERGENCY STOP" in s.status(), s.status()
        assert "motion command" in s.log("platform") and "says motioncue-station session" in \
            s.log("platform"), s.log("platform")
        mode_is(d, "(PARKED)")
        d.find_element(By.ID, "reset").click()
        mode_is(d, "MOTION PARKED")
        d.find_element(By.ID, "engage").click()
        WebDriverWait(d, 10).until(EC.alert_is_present()).accept()
        mode_is(d, "MOTION ENGAGED")
        d.find_element(By.ID, "estop").click()  # the button
        mode_is(d, "EMERGENCY STOP")
        assert "EMERGENCY STOP" in s.status(), s.status()
        # Each of the five commands the page sent has its line in the platform's own log, naming
        # the browser session (the logger thread writes within 50 ms).
        end = time.time() + 5
        while s.log("platform").count("(says motioncue-station session") < 5 and time.time() < end:
            time.sleep(0.1)
        assert s.log("platform").count("(says motioncue-station session") >= 5, s.log("platform")
        print("station_browser: all checks passed")
        return 0
    finally:
        if d is not None:
            d.quit()
        s.stop()


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    bins = os.path.join(sys.argv[1], "services")
    screenshot = sys.argv[5] if len(sys.argv) > 5 and sys.argv[4] == "--screenshot" else None
    with tempfile.TemporaryDirectory() as tmp:
        try:
            return run(bins, int(sys.argv[2]), int(sys.argv[3]), screenshot, tmp)
        except (AssertionError, TimeoutException) as e:
            print("station_browser: FAILED: %s" % e)
            for svc in ("station", "platform"):
                print("--- %s.log\n%s" % (svc, open(os.path.join(tmp, svc + ".log")).read()[-3000:]))
            return 1


if __name__ == "__main__":
    sys.exit(main())
