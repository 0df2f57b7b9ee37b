import struct
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TEST_DATA = ROOT / "tests" / "data"


@pytest.fixture
def third_party_data():
    """The folder of the third-party meshes the tests use (tests/data/, see its PROVENANCE.md)."""
    return TEST_DATA


@pytest.fixture
def box_stl(tmp_path):
    """A binary STL of a 10 x 20 x 30 box (in whatever unit the test says)."""
    v = [(0, 0, 0), (10, 0, 0), (10, 20, 0), (0, 20, 0), (0, 0, 30), (10, 0, 30), (10, 20, 30), (0, 20, 30)]
    f = [
        (0, 2, 1),
        (0, 3, 2),
        (4, 5, 6),
        (4, 6, 7),
        (0, 1, 5),
        (0, 5, 4),
        (1, 2, 6),
        (1, 6, 5),
        (2, 3, 7),
        (2, 7, 6),
        (3, 0, 4),
        (3, 4, 7),
    ]
    data = bytearray(b" " * 80) + struct.pack("<I", len(f))
    for tri in f:
        data += struct.pack("<3f", 0, 0, 0)
        for i in tri:
            data += struct.pack("<3f", *v[i])
        data += b"\0\0"
    path = tmp_path / "box.stl"
    path.write_bytes(bytes(data))
    return path
