"""Atomic folder writes (data/atomic.py), used by every writer of bags, results and synthetic sequences."""

from __future__ import annotations

import pytest

from olsd_ros.data.atomic import atomic_dir


def test_atomic_dir_replaces_on_success_and_keeps_the_old_folder_on_failure(tmp_path):
    target = tmp_path / "out"
    with atomic_dir(target) as tmp:
        assert not tmp.exists() and tmp.parent.parent == tmp_path
        tmp.mkdir()
        (tmp / "a.txt").write_text("first")
    assert (target / "a.txt").read_text() == "first"
    with pytest.raises(RuntimeError), atomic_dir(target) as tmp:
        tmp.mkdir()
        (tmp / "a.txt").write_text("half")
        raise RuntimeError("killed")
    assert (target / "a.txt").read_text() == "first"
    with atomic_dir(target) as tmp:
        tmp.mkdir()
        (tmp / "b.txt").write_text("second")
    assert sorted(p.name for p in target.iterdir()) == ["b.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no temp folders left
