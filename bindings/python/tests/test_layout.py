"""The ctypes structs and constants against pnpkit.h: a C program, written from the ctypes
definitions and compiled with the system's cc at test time, prints every struct's size and
alignment, every field's offset and size, and every constant; each must equal ctypes' own."""
import ctypes
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import REPO
from pnpkit import _abi

INCLUDE = Path(os.environ.get("PNPKIT_INCLUDE_DIR", REPO / "core" / "include"))
# The header's macros and enumerators, by name; the configuration enums by their JSON names.
CONSTANTS = {k: v for k, v in sorted(vars(_abi).items()) if re.fullmatch(r"PNP_[A-Z0-9_]+", k) and not callable(v)}
CONSTANTS.update({f"PNP_POINTS_{name.upper()}": v for v, name in _abi.POINT_CONFIGURATIONS.items()})
CONSTANTS.update({f"PNP_RAYS_{name.upper()}": v for v, name in _abi.RAY_CONFIGURATIONS.items()})


def program():
    lines = ["#include <stddef.h>", "#include <stdio.h>", '#include "pnpkit/pnpkit.h"', "int main(void) {"]
    for name, struct in _abi.STRUCTS.items():
        lines.append(f'  printf("{name} size %zu align %zu\\n", sizeof({name}), _Alignof({name}));')
        for field, _ in struct._fields_:
            lines.append(f'  printf("{name}.{field} offset %zu size %zu\\n", offsetof({name}, {field}), '
                         f'sizeof((({name}*)0)->{field}));')
    for c in CONSTANTS:
        lines.append(f'  printf("{c} %.17g\\n", (double)({c}));')
    lines += ["  return 0;", "}"]
    return "\n".join(lines) + "\n"


def expected():
    out = []
    for name, struct in _abi.STRUCTS.items():
        out.append(f"{name} size {ctypes.sizeof(struct)} align {ctypes.alignment(struct)}")
        for field, ctype in struct._fields_:
            out.append(f"{name}.{field} offset {getattr(struct, field).offset} size {ctypes.sizeof(ctype)}")
    out += [f"{c} {float(v):.17g}" for c, v in CONSTANTS.items()]
    return out


@pytest.fixture(scope="module")
def c_layout(tmp_path_factory):
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if cc is None:
        pytest.skip("no C compiler (cc) to check the struct layout against pnpkit.h")
    if not (INCLUDE / "pnpkit" / "pnpkit.h").exists():
        pytest.skip(f"no pnpkit.h under {INCLUDE} (set PNPKIT_INCLUDE_DIR)")
    d = tmp_path_factory.mktemp("layout")
    (d / "layout.c").write_text(program())
    subprocess.run([cc, "-std=c11", "-I", str(INCLUDE), "-o", str(d / "layout"), str(d / "layout.c")], check=True)
    return subprocess.run([str(d / "layout")], check=True, capture_output=True, text=True).stdout.splitlines()


def test_every_struct_field_and_constant_matches_the_header(c_layout):
    assert len(c_layout) == len(expected())
    mismatches = [(c, p) for c, p in zip(c_layout, expected()) if c != p]
    assert not mismatches, "C (pnpkit.h) vs ctypes:\n" + "\n".join(f"  {c}  !=  {p}" for c, p in mismatches)


def test_every_struct_of_the_header_is_mirrored():
    header = (INCLUDE / "pnpkit" / "pnpkit.h").read_text()
    structs = set(re.findall(r"typedef struct (pnp_[a-z0-9_]+_t)", header))
    assert structs == set(_abi.STRUCTS)
