"""The package's version is the C library's: core/include/pnpkit/version.h is the one version file,
and this test fails when the copies here (pyproject takes __version__) or in wasm/package.json lag."""
import json
import re

import pnpkit
from conftest import REPO


def header_version():
    text = (REPO / "core" / "include" / "pnpkit" / "version.h").read_text()
    return tuple(int(re.search(rf"#define PNP_VERSION_{part} (\d+)", text).group(1)) for part in ("MAJOR", "MINOR", "PATCH"))


def test_package_version_is_the_header_version():
    assert pnpkit.__version__ == "%d.%d.%d" % header_version()
    assert pnpkit.EXPECTED_MAJOR == header_version()[0]


def test_npm_package_version_is_the_header_version():
    package = json.loads((REPO / "wasm" / "package.json").read_text())
    assert package["version"] == "%d.%d.%d" % header_version()


def test_loaded_library_is_this_version():
    assert pnpkit.version() == pnpkit.__version__
