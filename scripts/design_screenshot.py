"""Screenshot of the design page for the README gallery (scripts/gallery.sh):
starts `gabortrace design` on a free port, loads the page in headless Chromium with the
given spec, waits until the noise, spectrum and 8 preview passes are shown, saves a PNG.
Usage: python3 scripts/design_screenshot.py path/to/gabortrace spec.json out.png [colour map]"""
import json
import re
import subprocess
import sys

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select, WebDriverWait

binary, spec_path, out = sys.argv[1:4]
colormap = sys.argv[4] if len(sys.argv) > 4 else "viridis"
proc = subprocess.Popen([binary, "design", "--port", "0"], stdout=subprocess.PIPE, text=True)
try:
    url = re.search(r"http://127\.0\.0\.1:\d+/", proc.stdout.readline()).group(0)
    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/bin/chromium"
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1480,1190", "--hide-scrollbars",
              "--force-device-scale-factor=1"):
        opts.add_argument(a)
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
    try:
        d.get(url)
        wait = WebDriverWait(d, 60, poll_frequency=0.1)
        wait.until(lambda d: d.execute_script("return window.gtDesign && gtDesign.ready"))
        d.execute_script("document.getElementById('spec-text').value = arguments[0];", open(spec_path).read())
        d.find_element(By.ID, "import").click()
        wait.until(lambda d: d.execute_script("return gtDesign.imports > 0"))
        Select(d.find_element(By.ID, "cmap-preset")).select_by_value(colormap)
        d.execute_script("gtDesign.previewPasses = 0;")
        wait.until(lambda d: d.execute_script(
            "const t = JSON.stringify(gtDesign.state.spec); return gtDesign.noiseShownSpec === t && "
            "gtDesign.spectrumShownSpec === t && gtDesign.previewPasses >= 8"))
        d.find_element(By.ID, "export").click()
        d.save_screenshot(out)
    finally:
        d.quit()
finally:
    proc.terminate()
    proc.wait()
