"""Truncated, overwritten or incomplete bags (mcap and sqlite3): reading yields only intact scans and then raises
a DataFormatError naming the bag and how many scans were read; nothing else escapes, bag_info alike."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from olsd_ros.data import bags
from olsd_ros.errors import DataFormatError

pytestmark = pytest.mark.filterwarnings("ignore:.*nominal axis permutation:UserWarning")

STORAGES = ("mcap", "sqlite3")
CUTS = (0.0, 0.001, 0.25, 0.5, 0.75, 0.99, -1)
"""Where a copy of the bag's data file is cut: a share of its size, or -1 for the last byte only."""
OVERWRITES = (0.002, 0.1, 0.35, 0.6, 0.85, 0.999)
"""Where 64 bytes of 0xA5 are written over a copy of the data file, as a share of its size."""


@pytest.fixture(scope="module")
def intact(tmp_path_factory, kitti_seq) -> dict[str, tuple[Path, list[bags.CloudFrame]]]:
    """{storage: (labelled bag of the real sample, its scans)}."""
    root = tmp_path_factory.mktemp("intact")
    out = {}
    for storage in STORAGES:
        bag = bags.write_kitti_bag(kitti_seq, root / storage, storage=storage, with_labels=True, progress=False)
        out[storage] = bag, list(bags.read_clouds(bag))
    return out


def damaged_copy(intact: dict, storage: str, tmp_path: Path) -> tuple[Path, Path]:
    """(a copy of the bag, its data file)."""
    bag = shutil.copytree(intact[storage][0], tmp_path / f"bag_{storage}")
    return bag, next(p for p in bag.iterdir() if p.suffix in (".mcap", ".db3"))


def same_frame(a: bags.CloudFrame, b: bags.CloudFrame) -> bool:
    return (a.stamp_ns == b.stamp_ns and a.frame_id == b.frame_id and np.array_equal(a.xyz, b.xyz)
            and np.array_equal(a.intensity, b.intensity) and np.array_equal(a.labels, b.labels))


def read_until_error(bag: Path) -> tuple[list[bags.CloudFrame], DataFormatError | None]:
    """The scans yielded and the DataFormatError that ended the read (None: read to the end)."""
    frames = []
    try:
        frames.extend(bags.read_clouds(bag))
    except DataFormatError as exc:
        return frames, exc
    return frames, None


def assert_names_bag_and_count(exc: DataFormatError, bag: Path, read: int) -> None:
    text = str(exc)
    assert text.startswith(f"{bag}: ") and "re-record" in text, text
    counts = [int(n) for n in re.findall(r"(?:read the |\[)(\d+) scans", text)]
    assert counts == [read], text


@pytest.mark.parametrize("storage", STORAGES)
@pytest.mark.parametrize("cut", CUTS)
def test_truncated_bag_keeps_the_intact_scans_then_names_the_damage(intact, tmp_path, storage, cut):
    bag, data = damaged_copy(intact, storage, tmp_path)
    raw = data.read_bytes()
    data.write_bytes(raw[: len(raw) - 1 if cut == -1 else int(len(raw) * cut)])
    frames, exc = read_until_error(bag)
    expected = intact[storage][1]
    assert exc is not None
    assert_names_bag_and_count(exc, bag, len(frames))
    assert all(same_frame(a, b) for a, b in zip(frames, expected, strict=False))
    if storage == "mcap" and cut in (0.5, -1):  # complete chunks survive: about half, or all scans
        assert len(frames) >= (len(expected) // 2 - 1 if cut == 0.5 else len(expected))
    try:  # the index of a .db3 cut by one byte may still read; a cut .mcap has none
        assert bags.bag_info(bag)["message_count"] == 3 * len(expected) + 1 and storage == "sqlite3"
    except DataFormatError as info_error:
        assert str(info_error).startswith(f"{bag}: unreadable, truncated or corrupt bag")


@pytest.mark.parametrize("storage", STORAGES)
@pytest.mark.parametrize("where", OVERWRITES)
def test_overwritten_bytes_never_escape_as_a_raw_error(intact, tmp_path, storage, where):
    bag, data = damaged_copy(intact, storage, tmp_path)
    raw = bytearray(data.read_bytes())
    at = int(len(raw) * where)
    raw[at: at + 64] = b"\xa5" * 64
    data.write_bytes(bytes(raw))
    frames, exc = read_until_error(bag)
    expected = intact[storage][1]
    if exc is not None:
        assert_names_bag_and_count(exc, bag, len(frames))
    # no chunk checksum is written (rosbags writes CRC 0), so bytes inside point data go unnoticed: one scan at most
    changed = sum(not same_frame(a, b) for a, b in zip(frames, expected, strict=False))
    assert changed <= 1 and len(frames) <= len(expected)
    assert exc is not None or len(frames) == len(expected)


@pytest.mark.parametrize("storage", STORAGES)
def test_missing_metadata_or_data_file_is_named(intact, tmp_path, storage):
    bag, data = damaged_copy(intact, storage, tmp_path)
    data.unlink()
    with pytest.raises(DataFormatError, match=rf"^{re.escape(str(bag))}: unreadable, truncated or corrupt bag"):
        list(bags.read_clouds(bag))
    (bag / "metadata.yaml").unlink()
    for read in (lambda: list(bags.read_clouds(bag)), lambda: bags.bag_info(bag)):
        with pytest.raises(DataFormatError, match=r"not a ROS 2 bag \(no metadata.yaml\).*ros2 bag reindex"):
            read()


@pytest.mark.parametrize("storage", STORAGES)
def test_garbage_metadata_is_a_clear_error(intact, tmp_path, storage):
    bag, _ = damaged_copy(intact, storage, tmp_path)
    (bag / "metadata.yaml").write_bytes(b"rosbag2_bagfile_information: [\x00\xff")
    for read in (lambda: list(bags.read_clouds(bag)), lambda: bags.bag_info(bag)):
        with pytest.raises(DataFormatError, match=rf"^{re.escape(str(bag))}: unreadable, truncated or corrupt bag"):
            read()


def test_early_stop_on_a_truncated_bag_raises_nothing(intact, tmp_path):
    bag, data = damaged_copy(intact, "mcap", tmp_path)
    data.write_bytes(data.read_bytes()[: data.stat().st_size * 3 // 4])
    reader = bags.read_clouds(bag)
    first = next(reader)
    reader.close()
    assert same_frame(first, intact["mcap"][1][0])
