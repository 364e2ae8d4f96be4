"""The node's allocator setting: glibc's mmap threshold pinned unless the environment already sets it."""

import platform

import pytest

from olsd_ros.node import memory


def test_pins_the_threshold_on_glibc(monkeypatch):
    monkeypatch.delenv(memory.ENV, raising=False)
    calls = []

    class FakeLibc:
        def mallopt(self, param, value):
            calls.append((param.value, value.value))
            return 1

    monkeypatch.setattr(memory.ctypes, "CDLL", lambda name: FakeLibc())
    monkeypatch.setattr(memory.ctypes.util, "find_library", lambda name: "libc.so.6")
    assert memory.pin_mmap_threshold(4096) is True
    assert calls == [(memory.M_MMAP_THRESHOLD, 4096)]


def test_environment_wins_and_failures_are_quiet(monkeypatch):
    monkeypatch.setenv(memory.ENV, "131072")
    monkeypatch.setattr(memory.ctypes, "CDLL", lambda name: pytest.fail("must not touch libc"))
    assert memory.pin_mmap_threshold() is False
    monkeypatch.delenv(memory.ENV)
    monkeypatch.setattr(memory.ctypes.util, "find_library", lambda name: None)
    assert memory.pin_mmap_threshold() is False
    monkeypatch.setattr(memory.ctypes.util, "find_library", lambda name: "libc.so.6")

    def broken(name):
        raise OSError("no libc")

    monkeypatch.setattr(memory.ctypes, "CDLL", broken)
    assert memory.pin_mmap_threshold() is False


def test_real_glibc_accepts_it(monkeypatch):
    monkeypatch.delenv(memory.ENV, raising=False)
    if platform.libc_ver()[0] != "glibc":
        pytest.skip("not glibc")
    assert memory.pin_mmap_threshold() is True
