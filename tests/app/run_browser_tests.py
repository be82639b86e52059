"""Runs design_browser_test.py with pytest; exit code 77 (ctest: skipped) only when the
browser itself is not installed. Everything else (selenium, numpy, OpenImageIO's Python
module) is required: scripts/install-deps.sh installs it, and a missing one is a failure."""
import os
import sys

if not (os.path.exists("/usr/bin/chromium") and os.path.exists("/usr/bin/chromedriver")):
    print("design_browser: chromium or chromedriver not installed (scripts/install-deps.sh installs them); skipped")
    sys.exit(77)

import pytest  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", "-s", os.path.join(here, "design_browser_test.py")] + sys.argv[1:]))
