"""Builders for the things of a street, each a few primitives placed at (x, y, yaw) on the ground.

A builder adds its parts to a PrimitiveList; with x = y = yaw = 0 it gives a body in its own
frame (x forward), as movers need. Sizes are metres, heights from the ground (z = `base`).
"""

from __future__ import annotations

import numpy as np

from olsd_ros.synth.primitives import BOX, CYLINDER, ELLIPSOID, PrimitiveList


class Placer:
    """Adds parts given in an object's frame (dx forward, dy left, z up) to a list, at a world pose."""

    def __init__(self, out: PrimitiveList, x: float, y: float, yaw: float, base: float = 0.0,
                 instance: int = 0) -> None:
        self.out, self.x, self.y, self.yaw, self.base, self.instance = out, x, y, yaw, base, instance

    def part(self, kind: int, dx: float, dy: float, z: float, size: tuple[float, float, float], label: int,
             albedo: float, porosity: float = 0.0, yaw: float = 0.0) -> None:
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        center = (self.x + c * dx - s * dy, self.y + s * dx + c * dy, self.base + z)
        self.out.add(kind, center, size, self.yaw + yaw, label, albedo, self.instance, porosity)


def car(p: Placer, rng: np.random.Generator, label: int = 10) -> tuple[float, float]:
    """A car (body, cabin, four wheels); returns its half length and half width."""
    half_l, half_w = rng.uniform(1.9, 2.45), rng.uniform(0.85, 0.95)
    body_h = rng.uniform(0.32, 0.42)
    paint = float(rng.choice([0.06, 0.12, 0.2, 0.3, 0.45]))
    p.part(BOX, 0.0, 0.0, 0.3 + body_h, (half_l, half_w, body_h), label, paint)
    cabin_h = rng.uniform(0.25, 0.35)
    p.part(BOX, -0.1 * half_l, 0.0, 0.3 + 2 * body_h + cabin_h, (0.55 * half_l, 0.92 * half_w, cabin_h), label,
           0.08, porosity=0.2)
    for fx in (-0.68, 0.68):
        for fy in (-1.0, 1.0):
            p.part(BOX, fx * half_l, fy * (half_w - 0.12), 0.32, (0.32, 0.11, 0.32), label, 0.1)
    return half_l, half_w


def truck(p: Placer, rng: np.random.Generator, label: int = 18) -> tuple[float, float]:
    """A box truck or van: a cab and a tall cargo box."""
    half_l, half_w = rng.uniform(2.6, 4.5), rng.uniform(1.0, 1.25)
    height = rng.uniform(2.2, 3.2)
    p.part(BOX, -0.6, 0.0, 0.4 + height / 2, (half_l - 0.6, half_w, height / 2), label, rng.uniform(0.3, 0.6))
    p.part(BOX, half_l - 0.6, 0.0, 0.4 + 0.8, (0.6, half_w * 0.95, 0.8), label, 0.2)
    for fx in (-0.7, 0.7):
        for fy in (-1.0, 1.0):
            p.part(BOX, fx * half_l, fy * (half_w - 0.15), 0.4, (0.4, 0.14, 0.4), label, 0.1)
    return half_l, half_w


def person(p: Placer, rng: np.random.Generator, label: int = 30) -> None:
    """Legs, torso and head, 1.55-1.95 m tall."""
    k = rng.uniform(0.9, 1.12)
    albedo = rng.uniform(0.15, 0.45)
    p.part(BOX, 0.0, 0.0, 0.42 * k, (0.12, 0.16, 0.42 * k), label, albedo)
    p.part(ELLIPSOID, 0.0, 0.0, 1.13 * k, (0.16, 0.24, 0.34 * k), label, albedo)
    p.part(ELLIPSOID, 0.0, 0.0, 1.6 * k, (0.11, 0.1, 0.13 * k), label, 0.3)


def bicycle(p: Placer, rng: np.random.Generator, label: int = 11) -> None:
    """Two wheels and a frame with a saddle, ~1.75 m long."""
    albedo = rng.uniform(0.2, 0.5)
    for dx in (-0.55, 0.55):
        p.part(BOX, dx, 0.0, 0.34, (0.33, 0.02, 0.33), label, albedo)
    p.part(BOX, 0.0, 0.0, 0.62, (0.5, 0.03, 0.12), label, albedo)
    p.part(BOX, 0.5, 0.0, 0.95, (0.04, 0.3, 0.03), label, albedo)


def bicyclist(p: Placer, rng: np.random.Generator, label: int = 31) -> None:
    """A rider on a bicycle, both labelled as the rider (SemanticKITTI's convention)."""
    bicycle(p, rng, label)
    albedo = rng.uniform(0.2, 0.45)
    p.part(BOX, -0.1, 0.0, 0.85, (0.12, 0.16, 0.3), label, albedo)
    p.part(ELLIPSOID, 0.05, 0.0, 1.35, (0.3, 0.22, 0.3), label, albedo, yaw=0.0)
    p.part(ELLIPSOID, 0.25, 0.0, 1.72, (0.11, 0.1, 0.13), label, 0.3)


def tree(p: Placer, rng: np.random.Generator, scale: float = 1.0) -> None:
    """A trunk (71) and one or two foliage crowns (70)."""
    trunk_h = rng.uniform(1.6, 3.4) * scale
    r_trunk = rng.uniform(0.1, 0.28) * scale
    p.part(CYLINDER, 0.0, 0.0, trunk_h / 2 + 0.3, (r_trunk, r_trunk, trunk_h / 2 + 0.3), 71, rng.uniform(0.25, 0.4))
    radius = rng.uniform(1.8, 4.5) * scale
    height = rng.uniform(1.8, 3.8) * scale
    albedo = rng.uniform(0.3, 0.45)
    p.part(ELLIPSOID, 0.0, 0.0, trunk_h + 0.8 * height, (radius, radius * rng.uniform(0.8, 1.0), height), 70,
           albedo, porosity=0.25, yaw=rng.uniform(0, np.pi))
    if rng.random() < 0.4:
        dx, dy = rng.normal(0.0, 0.4 * radius, 2)
        p.part(ELLIPSOID, dx, dy, trunk_h + 1.4 * height, (0.7 * radius, 0.7 * radius, 0.8 * height), 70, albedo,
               porosity=0.25)


def bush(p: Placer, rng: np.random.Generator) -> None:
    r = rng.uniform(0.5, 1.6)
    h = rng.uniform(0.4, 1.1)
    p.part(ELLIPSOID, 0.0, 0.0, 0.6 * h, (r, r * rng.uniform(0.6, 1.0), h), 70, rng.uniform(0.3, 0.45),
           porosity=0.15, yaw=rng.uniform(0, np.pi))


def lamp_post(p: Placer, rng: np.random.Generator) -> None:
    """A street lamp: a tall pole with an arm reaching over the road (+y side)."""
    h = rng.uniform(5.5, 9.0)
    r = rng.uniform(0.07, 0.13)
    albedo = rng.uniform(0.15, 0.35)
    p.part(CYLINDER, 0.0, 0.0, h / 2, (r, r, h / 2), 80, albedo)
    p.part(BOX, 0.0, 0.7, h - 0.1, (0.06, 0.8, 0.06), 80, albedo)


def pole(p: Placer, rng: np.random.Generator) -> None:
    """A bare pole: a bollard (~1 m), a traffic-light or utility pole (3-9 m)."""
    h = rng.uniform(0.8, 1.2) if rng.random() < 0.3 else rng.uniform(3.0, 9.0)
    r = rng.uniform(0.05, 0.15)
    p.part(CYLINDER, 0.0, 0.0, h / 2, (r, r, h / 2), 80, rng.uniform(0.15, 0.4))


def sign_post(p: Placer, rng: np.random.Generator) -> None:
    """A thin pole (80) with one or two sign plates (81) facing along x."""
    h = rng.uniform(2.4, 3.4)
    p.part(CYLINDER, 0.0, 0.0, h / 2, (0.045, 0.045, h / 2), 80, 0.3)
    half = rng.uniform(0.3, 0.45)
    p.part(BOX, 0.05, 0.0, h - half, (0.02, half, half), 81, rng.uniform(0.5, 0.9))
    if rng.random() < 0.4:
        p.part(BOX, 0.05, 0.0, h - 2.3 * half, (0.02, half, 0.2), 81, rng.uniform(0.5, 0.9))


def fence(p: Placer, length: float, height: float, albedo: float) -> None:
    """A thin fence panel along x."""
    p.part(BOX, 0.0, 0.0, height / 2, (length / 2, 0.04, height / 2), 51, albedo)


def hedge(p: Placer, rng: np.random.Generator, length: float, height: float) -> None:
    p.part(ELLIPSOID, 0.0, 0.0, 0.5 * height, (0.6 * length, rng.uniform(0.45, 0.8), height * 0.6), 70,
           rng.uniform(0.3, 0.45), porosity=0.1)


def building(p: Placer, rng: np.random.Generator, half_l: float, half_d: float, height: float) -> None:
    """A block (50) whose front face is at dy = 0 (the block extends towards +y), with an
    occasional annex, balcony rows or a ground-floor shop front."""
    albedo = rng.uniform(0.3, 0.6)
    p.part(BOX, 0.0, half_d, height / 2, (half_l, half_d, height / 2), 50, albedo)
    if rng.random() < 0.3:  # a lower wing stepped back
        wl = half_l * rng.uniform(0.3, 0.6)
        wx = rng.choice([-1.0, 1.0]) * (half_l + wl)
        p.part(BOX, wx, half_d + 2.0, height * 0.3, (wl, half_d * 0.8, height * 0.3), 50, albedo)
    if rng.random() < 0.35 and height > 6:  # balconies
        for z in np.arange(3.2, height - 1.0, 3.0):
            p.part(BOX, 0.0, -0.5, z, (half_l * 0.8, 0.5, 0.06), 50, albedo)
    if rng.random() < 0.3:  # a recessed shop front: the facade above overhangs it
        p.part(BOX, 0.0, -0.4, 3.6, (half_l, 0.4, 0.4), 50, albedo)
