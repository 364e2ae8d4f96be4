"""Synthetic SemanticKITTI data: layout, determinism, label ids, ground truth vs scans, errors; the default
sensor's output fixed; the measured KITTI HDL-64E and its structured missing returns."""

import dataclasses
import hashlib
from pathlib import Path

import numpy as np
import pytest

from olsd_ros.cli.main import main
from olsd_ros.data import semantickitti as sk
from olsd_ros.data.sequence import SequenceReader
from olsd_ros.grid.voxelize import occupancy
from olsd_ros.spec import INDOOR_SPEC, KITTI
from olsd_ros.synth import writer
from olsd_ros.synth.ground import GroundMap
from olsd_ros.synth.lidar import (
    KITTI_EGO_BODY,
    KITTI_HDL64E_ELEVATIONS,
    EgoBody,
    LidarConfig,
    ReturnModel,
    Scan,
    cast,
    hdl64e,
    hdl64e_kitti,
    indoor_lidar,
)
from olsd_ros.synth.primitives import BOX, CYLINDER, PrimitiveList
from olsd_ros.synth.scene import Path as RoadPath
from olsd_ros.synth.scene import Scene
from olsd_ros.synth.street import street_scene
from olsd_ros.synth.truth import frame_truth
from olsd_ros.synth.writer import SynthError, SynthOptions, synthesize, synthesize_sequence
from olsd_ros.taxonomy import INDOOR, SEMANTIC_KITTI

SMALL = hdl64e(columns=360)  # HDL-64E beams, coarse azimuth: fast tests


@pytest.fixture(scope="module")
def kitti_seq(tmp_path_factory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("synth")
    return synthesize_sequence(out, seed=3, opts=SynthOptions("kitti", frames=6, lidar=SMALL), progress=False)


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_layout_reads_back(kitti_seq):
    folder, stats = kitti_seq
    reader = SequenceReader(folder, KITTI.grid)
    assert len(reader) == 6 and reader.voxel_frame_ids() == [0, 5]
    assert np.allclose(np.diff(reader.times), 0.1, atol=2e-3)
    assert np.allclose(reader.poses[0], np.eye(4), atol=1e-9)
    for frame in reader:
        assert frame.labels is not None and len(frame.labels) == len(frame.scan) == stats["points"][frame.index]
        assert set(frame.voxels) == ({"bin", "label", "invalid", "occluded"} if frame.index % 5 == 0 else set())
        rot = frame.pose[:3, :3]
        assert np.allclose(rot @ rot.T, np.eye(3), atol=1e-6)
    # the car drives forward along its own x axis, on flat ground, at most ~1.2 m per frame
    step = np.linalg.inv(reader.poses[:-1]) @ reader.poses[1:]
    assert (step[:, 0, 3] > -1e-3).all() and (step[:, 0, 3] < 1.3).all()
    assert np.abs(step[:, 1, 3]).max() < 0.1 and np.abs(reader.poses[:, 2, 3]).max() < 0.1
    tr = sk.read_calib(folder / "calib.txt")["Tr"]
    assert np.allclose(tr[:3, :3] @ tr[:3, :3].T, np.eye(3), atol=1e-9) and np.linalg.det(tr[:3, :3]) > 0
    assert not [p for p in folder.parent.iterdir() if p.name.startswith(".")]  # no partial folder left


def test_labels_are_semantickitti_raw_ids(kitti_seq):
    folder, _ = kitti_seq
    reader = SequenceReader(folder, KITTI.grid)
    seen = set()
    for frame in reader:
        SEMANTIC_KITTI.to_learning(frame.labels, f"frame {frame.index}")
        seen |= set(np.unique(frame.labels & 0xFFFF).tolist())
        if frame.voxels:
            SEMANTIC_KITTI.to_learning(frame.voxels["label"], "voxel labels")
    assert {40, 50, 70} <= seen or {40, 70, 72} <= seen  # road and vegetation, buildings or terrain
    assert (np.unique(reader.frame(0).labels >> 16) > 0).any()  # things carry instance ids


def test_hit_voxels_are_occupied_in_ground_truth(kitti_seq):
    folder, stats = kitti_seq
    reader = SequenceReader(folder, KITTI.grid)
    for f in reader.voxel_frame_ids():
        frame = reader.frame(f)
        hit = occupancy(frame.scan, KITTI)
        assert np.array_equal(hit, frame.voxels["bin"])
        assert (frame.voxels["label"][hit] > 0).mean() >= 0.99
        # observed voxels are never invalid; the frame's own misses include all invalid ones
        assert not (frame.voxels["invalid"] & ~frame.voxels["occluded"]).any()
        assert not (hit & frame.voxels["occluded"]).any()
    assert min(stats["covered"]) > 0.85  # the analytic surfaces alone already hold most hits


def test_deterministic_for_a_seed_and_varied_across_seeds(tmp_path):
    opts = SynthOptions("kitti", frames=2, gt_every=2, lidar=hdl64e(columns=180))
    a = _files(synthesize_sequence(tmp_path / "a", 11, opts=opts, progress=False)[0])
    b = _files(synthesize_sequence(tmp_path / "b", 11, opts=opts, progress=False)[0])
    assert a.keys() == b.keys() and all(a[k] == b[k] for k in a)
    c = _files(synthesize_sequence(tmp_path / "c", 12, opts=opts, progress=False)[0])
    assert c["velodyne/000000.bin"] != a["velodyne/000000.bin"]
    assert c["voxels/000000.label"] != a["voxels/000000.label"]


def test_streets_vary_and_cars_move():
    times = np.arange(6) / 10.0
    counts = []
    for seed in range(3):
        scene = street_scene(np.random.default_rng(seed), times)
        counts.append(np.bincount(scene.static.label, minlength=300)[[10, 50, 70, 80]])
        moved = [np.linalg.norm(m.placed(0.5).center[0] - m.placed(0.0).center[0]) for m in scene.movers]
        assert scene.movers and max(moved) > 1.0
    assert len({tuple(c) for c in counts}) == 3


def test_residential_streets_are_greener_and_closer_built():
    for seed in range(2):  # the same seeds, drawn as the mixed streets and as residential ones
        share = {}
        for residential in (0.0, 1.0):
            rng = np.random.default_rng(seed)
            scan = cast(street_scene(rng, np.zeros(1), residential), 0.0, hdl64e(columns=180), rng)
            building = scan.label == 50
            near = float(np.median(np.linalg.norm(scan.points[building, :2], axis=1)))
            share[residential] = (np.mean(scan.label == 70), np.mean(scan.label == 72), near)
        (veg, terrain, near), (veg_r, terrain_r, near_r) = share[0.0], share[1.0]
        assert veg_r > veg and terrain_r < terrain  # hedges and street trees; the gardens paved
        assert near_r < 20.0 < near  # a row of houses along the sidewalk


def test_yards_are_close_paved_and_open_to_the_sky():
    """A yard (--yard): the robot's sensor 0.5-1.3 m up in a paved courtyard, walls a few metres away, sky above
    the upper rings; the yard share draws nothing when 0, so the streets of before stay as they were."""
    from olsd_ros.synth.lidar import ring32_measured

    times = np.arange(20) / 10.0
    for seed in range(3):
        scene = writer.make_scene("kitti", np.random.default_rng(seed), times, yard=1.0)
        assert 0.5 <= scene.mount <= 1.3
        rng = np.random.default_rng(seed)
        scans = [cast(scene, t, ring32_measured(columns=360), rng) for t in (0.0, float(times[-1]))]
        for scan in scans:
            r = np.linalg.norm(scan.points[:, :3], axis=1)
            assert np.median(r) < 10.0  # close range (a street: 10 m)
            ground = np.isin(scan.label, (44, 48, 49, 72))
            assert abs(np.median(scan.points[ground, 2]) + scene.mount) < 0.1
            solid = ~np.isin(scan.label, (40, 44, 48, 49, 60, 72))
            assert r[solid].min() > 0.5  # the robot drives clear of everything, and stays in the yard
            assert len(scan.points) < 0.97 * 32 * 360  # open sky: the upper rings miss
    for seed in range(2):
        street = street_scene(np.random.default_rng(seed), times)
        same = writer.make_scene("kitti", np.random.default_rng(seed), times, yard=0.0)
        np.testing.assert_array_equal(street.static.center, same.static.center)


def _digest(scan: Scan) -> str:
    return hashlib.sha256(scan.points.tobytes() + scan.label.tobytes() + scan.instance.tobytes()).hexdigest()


def test_full_hdl64e_scan_is_realistic():
    rng = np.random.default_rng(5)
    scan = cast(street_scene(rng, np.zeros(1)), 0.0, hdl64e(), rng)
    assert 100_000 <= len(scan.points) <= 135_000  # real HDL-64E scans in KITTI: ~120k
    # the default sensor's output, computed before hdl64e_kitti was added: the models were trained on it
    assert len(scan.points) == 124_457
    assert _digest(scan) == "179ea37bd03baa448ec2406ad934e9eaa4b22fe6f653a1a8c52be1eb5d94b41c"
    r = np.linalg.norm(scan.points[:, :3], axis=1)
    assert r.min() >= 2.0 and r.max() <= 80.0
    inten = scan.points[:, 3]
    assert inten.min() >= 0.0 and inten.max() < 1.0 and 0.15 < np.median(inten) < 0.45
    z = scan.points[:, 2]
    assert abs(np.median(z[scan.label == 40]) + 1.73) < 0.1  # road 1.73 m below the sensor


def test_indoor_preset(tmp_path):
    opts = SynthOptions("indoor", frames=2, gt_every=1, lidar=indoor_lidar(columns=512))
    folder, _ = synthesize_sequence(tmp_path, 4, opts=opts, progress=False)
    reader = SequenceReader(folder, INDOOR_SPEC.grid)
    assert reader.voxel_frame_ids() == [0, 1]
    frame = reader.frame(1)
    INDOOR.to_learning(frame.labels, "indoor labels")
    gt = INDOOR.to_learning(frame.voxels["label"], "indoor voxels")
    assert {1, 2} <= set(np.unique(gt).tolist())  # floor and walls
    hit = occupancy(frame.scan, INDOOR_SPEC)
    assert (gt[hit] > 0).mean() >= 0.99
    assert {2} <= set(np.unique(frame.labels).tolist())


def _pole_truth(rule: str) -> tuple[np.ndarray, np.ndarray]:
    """Pole voxels (bool [X, Y, Z]) of a 0.12 m pole 10 m ahead by a thin-solid rule, and the voxel centres in
    the world (float [X, Y, Z, 3])."""
    n = 240
    ground = GroundMap(np.full((n, n), 40, np.uint16), np.zeros((n, n), bool), np.full((n, n), 0.25, np.float32),
                       np.array([-60.0, -60.0]), 0.5, 0.15, 40)
    solids = PrimitiveList()
    solids.add(CYLINDER, (10.07, 0.33, 2.0), (0.06, 0.06, 2.0), 0.0, 80, 0.3)
    scene = Scene(ground, solids.build(), ego=RoadPath.from_points(np.array([[0.0, 0.0], [100.0, 0.0]])),
                  bounce=0.0)
    raw, _ = frame_truth(scene, 0.0, KITTI, np.zeros((0, 4), np.float32), np.zeros(0, np.uint32), thin_rule=rule)
    axes = [KITTI.lower[a] + (np.arange(KITTI.grid[a]) + 0.5) * KITTI.voxel_size for a in range(3)]
    pose = scene.sensor_pose(0.0)
    centres = np.stack(np.meshgrid(*axes, indexing="ij"), -1) @ pose[:3, :3].T + pose[:3, 3]
    return raw == 80, centres


def test_overlap_truth_paints_thin_poles_as_thin_as_they_are():
    widened, centres = _pole_truth("widened")
    overlap, _ = _pole_truth("overlap")
    layers = [z for z in range(KITTI.grid[2]) if overlap[:, :, z].any()]
    assert len(layers) >= 15  # the pole's 4 m above the ground, none of it lost between samples
    per_layer = np.array([overlap[:, :, z].sum() for z in layers])
    assert per_layer.min() >= 1 and per_layer.max() <= 4
    assert np.mean([widened[:, :, z].sum() for z in layers]) >= 4 > per_layer.mean()
    assert not (overlap & ~widened).any()
    # every voxel painted holds part of the pole: its centre within the pole's radius + half a voxel diagonal
    dist = np.linalg.norm(centres[overlap][:, :2] - [10.07, 0.33], axis=1)
    assert dist.max() <= 0.06 + 0.03 + KITTI.voxel_size * np.sqrt(0.5)


def test_bad_thin_truth_rule_is_reported():
    with pytest.raises(SynthError, match="thin_truth"):
        SynthOptions("kitti", thin_truth="fat").check()


@pytest.mark.parametrize("argv", [["--preset", "outdoor"], ["--frames", "0"], ["--sequences", "0"],
                                  ["--seed", "-1"], ["--gt-every", "0"],
                                  ["--first", "99", "--sequences", "2"], ["--first", "-1"],
                                  ["--residential", "1.5"], ["--preset", "indoor", "--residential", "0.5"],
                                  ["--yard", "-0.1"], ["--preset", "indoor", "--yard", "0.5"]])
def test_bad_arguments_are_reported(tmp_path, argv, capsys):
    assert main(["synth", "--out", str(tmp_path), "--no-progress", *argv]) == 2
    assert "error" in capsys.readouterr().err
    assert not (tmp_path / "sequences").exists() or not any((tmp_path / "sequences").iterdir())


def test_existing_sequence_is_kept_and_failures_leave_nothing(tmp_path, monkeypatch):
    opts = SynthOptions("kitti", frames=1, lidar=hdl64e(columns=90))
    (tmp_path / "sequences" / "00").mkdir(parents=True)
    with pytest.raises(SynthError, match="exists"):
        synthesize(tmp_path, 0, 1, opts, progress=False)

    def boom(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(writer, "frame_truth", boom)
    with pytest.raises(RuntimeError):
        synthesize_sequence(tmp_path / "fresh", 0, opts=opts, progress=False)
    assert list((tmp_path / "fresh" / "sequences").iterdir()) == []


def test_first_index_writes_the_same_sequence_as_a_full_run(tmp_path):
    opts = SynthOptions("kitti", frames=1, lidar=hdl64e(columns=90))
    full = synthesize(tmp_path / "full", 4, 2, opts, progress=False)
    (tail,) = synthesize(tmp_path / "tail", 4, 1, opts, progress=False, first=1)
    assert tail.name == "01" and not (tmp_path / "tail" / "sequences" / "00").exists()
    files = sorted(p.relative_to(full[1]) for p in full[1].rglob("*") if p.is_file())
    assert files and all((full[1] / f).read_bytes() == (tail / f).read_bytes() for f in files)
    assert (full[0] / "velodyne" / "000000.bin").read_bytes() != (tail / "velodyne" / "000000.bin").read_bytes()


def test_ring32_sensor_preset_scans_32_rings(tmp_path):
    from olsd_ros.bench.sim_real import ring_of
    from olsd_ros.synth.lidar import SENSORS, ring32

    lidar = ring32(columns=120)
    (seq,) = synthesize(tmp_path, 2, 1, SynthOptions("kitti", frames=1, gt_every=1, lidar=lidar), progress=False)
    scan = sk.read_scan(seq / "velodyne" / "000000.bin")
    assert 0.7 * 32 * 120 < len(scan) <= 32 * 120
    rings = np.bincount(ring_of(scan[:, :3], lidar), minlength=32)
    assert len(rings) == 32 and (rings > 0).sum() >= 28  # every ring returns (the top ones may see sky)
    assert set(SENSORS) == {"hdl64e", "hdl64e_kitti", "ring32", "ring32_measured", "indoor32"}
    assert len(SENSORS["ring32"]().elevations) == 32


def test_synth_cli_offers_every_sensor():
    from olsd_ros.cli.synth import SENSOR_NAMES
    from olsd_ros.synth.lidar import SENSORS

    assert SENSOR_NAMES == tuple(SENSORS)


def test_default_sensor_writes_what_it_wrote_before(tmp_path):
    """`olsd synth --preset kitti` without --sensor must keep writing the files the shipped models were trained
    on: a scan and a whole small sequence, digests computed before hdl64e_kitti was added."""
    assert SynthOptions("kitti").sensor == hdl64e() and hdl64e().returns is None
    rng = np.random.default_rng(7)
    scan = cast(street_scene(rng, np.zeros(1)), 0.0, hdl64e(columns=360), rng)
    assert len(scan.points) == 21_503
    assert _digest(scan) == "4058b9541307e00177102bdcd7190b64daca4a4fd8d418b9e63737b5bb5a3653"
    opts = SynthOptions("kitti", frames=2, gt_every=2, lidar=hdl64e(columns=180))
    folder, _ = synthesize_sequence(tmp_path, 11, opts=opts, progress=False)
    digest = hashlib.sha256()
    for p in sorted(folder.rglob("*")):
        if p.is_file():
            digest.update(str(p.relative_to(folder)).encode())
            digest.update(p.read_bytes())
    assert digest.hexdigest() == "f744239307ec32d00144beecebde82d57e18ba75718770391dc34e478830d121"


def test_kitti_sensor_has_the_measured_beam_table():
    lidar = hdl64e_kitti()
    el = np.asarray(lidar.elevations)
    assert lidar.elevations == KITTI_HDL64E_ELEVATIONS and len(el) == 64 and lidar.columns == 2083
    assert (np.diff(el) < 0).all()  # top first, strictly falling
    assert el[0] == pytest.approx(2.629) and el[-1] == pytest.approx(-23.741)
    gaps = -np.diff(el)  # two blocks, neither evenly spaced like the old table's
    assert 0.30 < gaps[:31].mean() < 0.38 and 0.45 < gaps[32:].mean() < 0.53 and gaps.std() > 0.05
    assert not np.allclose(el, hdl64e().elevations, atol=0.1)
    assert lidar.returns is not None and lidar.returns.body == KITTI_EGO_BODY


def test_ego_body_takes_the_steep_rays_near_the_car():
    body = EgoBody(drop=0.73, front=2.0, back=2.0, half_front=1.0, half_back=1.0)
    down = np.radians(25.0)
    dirs = np.array([[np.cos(down), 0.0, -np.sin(down)],  # crosses the plane 1.57 m ahead: inside
                     [-np.cos(down), 0.0, -np.sin(down)],  # 1.57 m behind: inside
                     [0.0, np.cos(down), -np.sin(down)],  # 1.57 m to the left: beyond the 1 m half width
                     [np.cos(0.2), 0.0, -np.sin(0.2)],  # shallow: crosses 3.6 m ahead
                     [1.0, 0.0, 0.0]])  # level
    assert body.blocks(dirs).tolist() == [True, True, False, False, False]
    hit_t = np.array([1.0, 10.0, 10.0, 10.0, 10.0])  # the first ray meets something before the body's plane
    assert body.blocks(dirs, hit_t).tolist() == [False, True, False, False, False]


def _test_scene() -> Scene:
    """A flat road with three dark or bright walls: a dark and a bright one along the road on either side (seen
    at glancing incidence, 8-20 m), a dark one across it 25 m ahead (seen head-on)."""
    n = 240
    ground = GroundMap(np.full((n, n), 40, np.uint16), np.zeros((n, n), bool), np.full((n, n), 0.25, np.float32),
                       np.array([-60.0, -60.0]), 0.5, 0.15, 40)
    walls = PrimitiveList()
    walls.add(BOX, (14.0, 3.1, 1.5), (6.0, 0.1, 1.5), 0.0, 50, 0.06, instance=1)  # dark, glancing
    walls.add(BOX, (14.0, -3.1, 1.5), (6.0, 0.1, 1.5), 0.0, 50, 0.5, instance=2)  # bright, glancing
    walls.add(BOX, (25.0, 0.0, 1.5), (0.1, 1.5, 1.5), 0.0, 50, 0.06, instance=3)  # dark, head-on
    return Scene(ground, walls.build(), ego=RoadPath.from_points(np.array([[0.0, 0.0], [100.0, 0.0]])), bounce=0.0)


def _returned_shares(scene: Scene, lidar: LidarConfig) -> dict[str, float]:
    """Share of the rays that reach each wall / the ground close ahead / the ground under the lowest 8 beams that
    come back (against the same sensor that loses nothing)."""
    kept = cast(scene, 0.0, lidar, np.random.default_rng(0))
    every = cast(scene, 0.0, dataclasses.replace(lidar, dropout=0.0, returns=ReturnModel(0.0, 0.0, 1.0)),
                 np.random.default_rng(0))

    def groups(scan: Scan) -> dict[str, np.ndarray]:
        xyz = scan.points[:, :3]
        near_front = (np.hypot(xyz[:, 0], xyz[:, 1]) < 4.5) & (np.abs(np.arctan2(xyz[:, 1], xyz[:, 0])) < 0.26)
        steep = np.degrees(np.arctan2(xyz[:, 2], np.hypot(xyz[:, 0], xyz[:, 1]))) < lidar.elevations[-8] + 0.1
        ground = scan.instance == 0
        out = {f"wall {i}": scan.instance == i for i in (1, 2, 3)}
        return out | {"ground ahead": ground & near_front, "lowest beams": ground & steep}

    k, e = groups(kept), groups(every)
    assert all(e[g].sum() > 200 for g in e)
    return {g: k[g].sum() / e[g].sum() for g in e}


def test_structured_missing_returns_against_the_old_dropout():
    scene = _test_scene()
    old, new = _returned_shares(scene, hdl64e()), _returned_shares(scene, hdl64e_kitti())
    # the old sensor loses the same ~3% everywhere on this scene
    assert all(0.93 < v <= 1.0 for v in old.values()), old
    # the new one: the car's body takes the lowest beams ahead of it, and much of them all round ...
    assert new["ground ahead"] < 0.1 and new["lowest beams"] < 0.8 and new["lowest beams"] < old["lowest beams"] - 0.15
    # ... dark surfaces seen at a glancing angle drop, bright ones or dark ones seen head-on hardly
    assert new["wall 1"] < new["wall 2"] - 0.2 and new["wall 1"] < new["wall 3"] - 0.2
    assert new["wall 2"] > 0.95 and new["wall 3"] > 0.95
    assert new["wall 1"] < old["wall 1"] - 0.2


def test_kitti_sensor_sequence(tmp_path):
    opts = SynthOptions("kitti", frames=1, gt_every=1, lidar=hdl64e_kitti(columns=180))
    folder, stats = synthesize_sequence(tmp_path, 3, opts=opts, progress=False)
    frame = SequenceReader(folder, KITTI.grid).frame(0)
    SEMANTIC_KITTI.to_learning(frame.labels, "labels")
    assert 0.6 * 64 * 180 < len(frame.scan) == stats["points"][0] < 64 * 180
    assert (frame.voxels["label"][occupancy(frame.scan, KITTI)] > 0).mean() >= 0.99
