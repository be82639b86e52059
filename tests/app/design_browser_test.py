"""The design page (gabortrace design) in a real browser: Debian's chromium, headless,
driven by selenium through Debian's chromedriver. Run by ctest (tests/app/CMakeLists.txt)
through run_browser_tests.py, which skips only when chromium is not installed.

Environment: GABORTRACE_BIN (the binary), GABORTRACE_BUILD_DIR (screenshot and the
measured update rate go there).
"""
import base64
import json
import math
import os
import re
import subprocess
import time
import urllib.error
import urllib.request

import numpy as np
import OpenImageIO as oiio
import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

BIN = os.environ["GABORTRACE_BIN"]
BUILD = os.environ.get("GABORTRACE_BUILD_DIR", os.getcwd())


@pytest.fixture(scope="module")
def server():
    proc = subprocess.Popen([BIN, "design", "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
    assert m, f"no URL in the first line of output: {line!r} (stderr: {proc.stderr.read() if proc.poll() is not None else ''})"
    yield m.group(0)
    assert proc.poll() is None, "the server exited during the tests"
    proc.terminate()
    proc.wait(timeout=10)


@pytest.fixture(scope="module")
def driver(server):
    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/bin/chromium"
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1480,1060",
              "--force-device-scale-factor=1", "--no-first-run", "--disable-extensions"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
    d.set_script_timeout(60)
    d.get(server)
    wait_until(d, "return window.gtDesign && gtDesign.ready && gtDesign.noiseUpdates > 0 && gtDesign.spectrumShownSpec !== null")
    yield d
    d.quit()


def wait_until(d, script, timeout=30):
    WebDriverWait(d, timeout, poll_frequency=0.05).until(lambda d: d.execute_script(script))


def wait_shown(d):
    """Until the noise and spectrum on the page are those of the current state."""
    wait_until(d, "const t = JSON.stringify(gtDesign.state.spec);"
                  "return gtDesign.noiseShownSpec === t && gtDesign.spectrumShownSpec === t")


def exported(d):
    d.find_element(By.ID, "export").click()
    return json.loads(d.find_element(By.ID, "spec-text").get_attribute("value"))


def shown_noise(d):
    """The float32 image the page got from the server and is showing."""
    b64 = d.execute_script(
        "const b = new Uint8Array(gtDesign.lastNoise.buffer); let s = '';"
        "for (let i = 0; i < b.length; i += 0x8000) s += String.fromCharCode.apply(null, b.subarray(i, i + 0x8000));"
        "return [btoa(s), gtDesign.noiseInfo.width, gtDesign.noiseInfo.height];")
    data, w, h = b64
    return np.frombuffer(base64.b64decode(data), dtype="<f4").reshape(h, w)


def set_spec(d, spec):
    """Imports `spec` through the page's Import button and waits until it is shown."""
    n = d.execute_script("return gtDesign.imports")
    d.execute_script("document.getElementById('spec-text').value = arguments[0];", json.dumps(spec))
    d.find_element(By.ID, "import").click()
    wait_until(d, f"return gtDesign.imports > {n}")
    wait_shown(d)


def periodogram_peak(img):
    """Frequency (cycles per pixel) of the strongest lobe of the image's periodogram,
    smoothed over 9 x 9 bins (a raw periodogram is chi-square noisy), DC excluded."""
    n = img.shape[0]
    win = np.outer(np.hanning(n), np.hanning(n))
    P = np.abs(np.fft.fftshift(np.fft.fft2((img - img.mean()) * win))) ** 2
    c = np.cumsum(np.cumsum(np.pad(P, ((4, 4), (4, 4))), 0), 1)
    c = np.pad(c, ((1, 0), (1, 0)))
    S = c[9:, 9:] - c[:-9, 9:] - c[9:, :-9] + c[:-9, :-9]
    yy, xx = np.mgrid[0:n, 0:n]
    S[np.hypot(xx - n // 2, yy - n // 2) < 4] = 0
    py, px = np.unravel_index(np.argmax(S), S.shape)
    return (px - n // 2) / n, (py - n // 2) / n


def test_page_loads_without_console_errors(driver):
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, errors
    assert driver.find_element(By.ID, "error").get_attribute("hidden") is not None
    # The noise canvas shows a noise, not a flat colour.
    spread = driver.execute_script(
        "const d = document.getElementById('noise').getContext('2d').getImageData(0, 0, 512, 512).data;"
        "let s = 0, s2 = 0, n = 0; for (let i = 0; i < d.length; i += 4) { s += d[i+1]; s2 += d[i+1]*d[i+1]; n++; }"
        "return Math.sqrt(s2 / n - (s / n) * (s / n));")
    assert spread > 10, spread


def test_dragging_the_lobe_moves_F0_and_the_measured_peak(driver):
    set_spec(driver, {"layers": [{"type": "anisotropic", "F0": 0.0625, "omega0": 0.7853982, "a": 0.02, "impulses": 30}]})
    before = exported(driver)["layers"][0]
    img0 = shown_noise(driver)
    fx0, fy0 = periodogram_peak(img0)
    assert abs(math.hypot(fx0, fy0) - 0.0625) < 0.012, (fx0, fy0)

    canvas = driver.find_element(By.ID, "spectrum")
    h = driver.execute_script("return gtDesign.handleAt('lobe', 0)")
    target = driver.execute_script("return gtDesign.freqAt(0.15, 0.05)")
    ActionChains(driver, duration=20) \
        .move_to_element_with_offset(canvas, h["x"] - h["width"] / 2, h["y"] - h["height"] / 2) \
        .click_and_hold() \
        .move_by_offset((target["x"] - h["x"]) / 2, (target["y"] - h["y"]) / 2) \
        .move_by_offset((target["x"] - h["x"]) / 2, (target["y"] - h["y"]) / 2) \
        .release().perform()
    wait_shown(driver)
    after = exported(driver)["layers"][0]
    want_F0, want_w0 = math.hypot(0.15, 0.05), math.atan2(0.05, 0.15)
    px = 2 * 0.25 / 384  # one canvas pixel in frequency
    assert abs(after["F0"] - want_F0) < 3 * px, (before, after)
    assert abs(after["omega0"] - want_w0) < 0.05, (before, after)
    assert after["a"] == before["a"]

    img1 = shown_noise(driver)
    fx, fy = periodogram_peak(img1)
    # The lobe at +mu or its mirror at -mu (the spectrum of a real noise is symmetric).
    mu = (after["F0"] * math.cos(after["omega0"]), after["F0"] * math.sin(after["omega0"]))
    dist = min(math.hypot(fx - mu[0], fy - mu[1]), math.hypot(fx + mu[0], fy + mu[1]))
    assert dist < 0.012, ((fx, fy), mu)
    assert abs(math.hypot(fx, fy) - math.hypot(fx0, fy0)) > 0.05


def drag(driver, handle, layer, to_f):
    canvas = driver.find_element(By.ID, "spectrum")
    h = driver.execute_script("return gtDesign.handleAt(arguments[0], arguments[1])", handle, layer)
    t = driver.execute_script("return gtDesign.freqAt(arguments[0], arguments[1])", *to_f)
    ActionChains(driver, duration=20) \
        .move_to_element_with_offset(canvas, h["x"] - h["width"] / 2, h["y"] - h["height"] / 2) \
        .click_and_hold().move_by_offset((t["x"] - h["x"]) / 2, (t["y"] - h["y"]) / 2) \
        .move_by_offset((t["x"] - h["x"]) / 2, (t["y"] - h["y"]) / 2).release().perform()
    wait_shown(driver)


def test_ring_sector_and_width_widgets(driver):
    px = 6 * 2 * 0.25 / 384  # six canvas pixels in frequency (selenium rounds each move to whole pixels)
    set_spec(driver, {"layers": [{"type": "isotropic", "F0": 0.06, "a": 0.02, "impulses": 30},
                                 {"type": "sector", "F0": [0.05, 0.1], "omega0": [0.2, 1.2], "a": 0.02, "impulses": 30}]})
    drag(driver, "ring", 0, (0.1 * math.cos(-math.pi / 4), 0.1 * math.sin(-math.pi / 4)))
    layers = exported(driver)["layers"]
    assert abs(layers[0]["F0"] - 0.1) < px, layers[0]
    drag(driver, "width", 0, (0.13 * math.cos(-math.pi / 4), 0.13 * math.sin(-math.pi / 4)))
    assert abs(exported(driver)["layers"][0]["a"] - 0.03) < px
    # The sector's outer bound and its first angle.
    drag(driver, "F0max", 1, (0.15 * math.cos(0.7), 0.15 * math.sin(0.7)))
    drag(driver, "omega0min", 1, (0.1125 * math.cos(-0.3), 0.1125 * math.sin(-0.3)))
    s = exported(driver)["layers"][1]
    assert abs(s["F0"][1] - 0.15) < px and abs(s["F0"][0] - 0.05) < 1e-6, s
    assert abs(s["omega0"][0] - (-0.3)) < 0.05 and abs(s["omega0"][1] - 1.2) < 1e-6, s


def test_adding_a_layer_changes_the_variance(driver):
    set_spec(driver, {"layers": [{"type": "anisotropic", "impulses": 30}]})
    text = driver.find_element(By.ID, "variance").text
    v0 = float(re.search(r"analytic ([0-9.e+-]+)", text).group(1))
    driver.find_element(By.ID, "add-isotropic").click()
    wait_until(driver, "return gtDesign.state.spec.layers.length === 2")
    wait_shown(driver)
    text = driver.find_element(By.ID, "variance").text
    v1 = float(re.search(r"analytic ([0-9.e+-]+)", text).group(1))
    assert v1 > 1.2 * v0, (v0, v1)  # independent layers: variances add (weight 1 each)
    assert len(exported(driver)["layers"]) == 2
    # Undo takes the layer away again, and the variance with it.
    driver.find_element(By.ID, "undo").click()
    wait_until(driver, "return gtDesign.state.spec.layers.length === 1")
    wait_shown(driver)
    v2 = float(re.search(r"analytic ([0-9.e+-]+)", driver.find_element(By.ID, "variance").text).group(1))
    assert abs(v2 - v0) <= 1e-4 * v0
    driver.find_element(By.ID, "redo").click()
    wait_until(driver, "return gtDesign.state.spec.layers.length === 2")


def test_exported_spec_renders_identically_through_noise_command(driver, tmp_path):
    wait_shown(driver)
    spec = exported(driver)
    shown = shown_noise(driver)
    path = tmp_path / "noise.json"
    path.write_text(driver.find_element(By.ID, "spec-text").get_attribute("value"))
    out = tmp_path / "noise.exr"
    subprocess.run([BIN, "noise", "--spec", str(path), "--size", "512", "-o", str(out), "--quiet"], check=True)
    img = oiio.ImageInput.open(str(out))
    data = img.read_image(oiio.FLOAT).reshape(512, 512)
    img.close()
    assert spec["layers"], spec
    assert np.array_equal(data, shown), np.abs(data - shown).max()


def test_malformed_spec_gets_400_and_the_page_shows_it(driver, server):
    # Straight to the server: 400 and a JSON pointer.
    req = urllib.request.Request(server + "api/noise", data=b'{"spec": {"layers": [{"a": -2}]}}', method="POST")
    with pytest.raises(urllib.error.HTTPError) as e:
        urllib.request.urlopen(req)
    assert e.value.code == 400
    assert json.loads(e.value.read())["pointer"] == "/spec/layers/0/a"
    # Through the page's import.
    before = json.dumps(driver.execute_script("return gtDesign.state.spec"))
    for text, expect in (('{"layers": [{"type": "isotropic", "a": -2}]}', "/layers/0/a"),
                         ('{"type": "isotropic", "omega0": 1}', "/omega0"),
                         ('{"a": 0.05,, }', "spec:1:")):
        driver.execute_script("document.getElementById('spec-text').value = arguments[0];", text)
        driver.find_element(By.ID, "import").click()
        wait_until(driver, "const e = document.getElementById('error'); return !e.hidden && e.textContent.includes(arguments[0])"
                   .replace("arguments[0]", json.dumps(expect)))
        assert "HTTP 400" in driver.find_element(By.ID, "error").text
    assert json.dumps(driver.execute_script("return gtDesign.state.spec")) == before  # nothing taken over
    # The server still serves.
    with urllib.request.urlopen(server) as r:
        assert r.status == 200


def test_live_update_rate(driver):
    """The whole loop (request, 512^2 noise of one 30-impulse layer, transfer, colour map,
    draw) measured in the page, 4 runs of 10 sequential updates: the live path
    shown while dragging (splatted, GaborNoise2D::rasterize) and the exact one shown after.
    ctest runs this test alone (RUN_SERIAL), so other suites do not share the cores."""
    set_spec(driver, {"layers": [{"type": "anisotropic", "impulses": 30}]})
    wait_until(driver, "return gtDesign.previewIdle", timeout=60)  # no preview pass competing
    def rate(exact):  # 4 runs of 10 sequential updates: (best, median, all)
        runs = sorted(driver.execute_async_script(
            f"gtDesign.benchNoise(10, {'true' if exact else 'false'}).then(arguments[arguments.length - 1]);")
            for _ in range(4))
        return runs[-1], runs[2], runs
    live, live_median, live_runs = rate(False)
    exact, exact_median, exact_runs = rate(True)
    with open(os.path.join(BUILD, "design_update_rate.txt"), "w") as f:
        f.write(f"live (while dragging): best {live:.1f}, median {live_median:.1f} updates/s "
                f"(runs {', '.join(f'{r:.1f}' for r in live_runs)}); "
                f"exact: best {exact:.1f}, median {exact_median:.1f} updates/s "
                f"(runs {', '.join(f'{r:.1f}' for r in exact_runs)}); "
                "512^2, one 30-impulse layer, 4 runs of 10 sequential updates in headless chromium\n")
    print(f"live noise: {live:.1f} (median {live_median:.1f}) updates/s dragging, "
          f"{exact:.1f} (median {exact_median:.1f}) updates/s exact")
    # Speed is measured, not asserted (the project's rule: a shared 2-vCPU machine made
    # every threshold flaky, e.g. live 11.5/s vs exact 11.9/s at load 6). The figures go
    # to build/design_update_rate.txt; docs/DESIGN_TOOL.md reports them with the load.
    # What is asserted: both paths deliver every update.
    assert all(r > 0 for r in live_runs + exact_runs), (live_runs, exact_runs)


def test_preview_and_screenshot(driver):
    set_spec(driver, {"seed": 4, "layers": [
        {"type": "anisotropic", "F0": 0.11, "omega0": 0.5, "a": 0.03, "impulses": 30},
        {"type": "isotropic", "weight": 0.5, "F0": 0.05, "a": 0.03, "impulses": 30}]})
    wait_until(driver, "return gtDesign.previewPasses >= 3", timeout=60)
    spread = driver.execute_script(
        "const d = document.getElementById('preview').getContext('2d').getImageData(0, 0, 384, 288).data;"
        "let s = 0, s2 = 0, n = 0; for (let i = 0; i < d.length; i += 4) { s += d[i]; s2 += d[i]*d[i]; n++; }"
        "return Math.sqrt(s2 / n - (s / n) * (s / n));")
    assert spread > 5, spread
    time.sleep(0.3)
    driver.save_screenshot(os.path.join(BUILD, "design_screenshot.png"))
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE" and "400" not in e["message"]]
    assert not errors, errors
