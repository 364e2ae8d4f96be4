"""ROS messages built from numpy: semantic grids -> PointCloud2 / MarkerArray, stats -> DiagnosticArray.

Pure functions (no node, no DDS). A grid is uint8 [X, Y, Z] learning ids of a SceneSpec (0 = empty,
255 = occupied without a label, drawn grey).
"""

from __future__ import annotations

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from olsd_ros.data import pointcloud2 as pc2
from olsd_ros.data.grid_cloud import ClassVoxels, class_voxels
from olsd_ros.node.stats import COMPLETED, FAILED, REJECTED, Snapshot
from olsd_ros.spec import SceneSpec


def to_ros_cloud(cloud: pc2.PointCloud, header: Header) -> PointCloud2:
    """A sensor_msgs/PointCloud2 carrying `cloud` under `header`."""
    msg = PointCloud2(header=header, height=cloud.height, width=cloud.width, is_bigendian=cloud.is_bigendian,
                      point_step=cloud.point_step, row_step=cloud.row_step, is_dense=cloud.is_dense,
                      fields=[PointField(name=f.name, offset=f.offset, datatype=f.datatype, count=f.count)
                              for f in cloud.fields])
    msg.data = cloud.data
    return msg


def delete_all(header: Header) -> Marker:
    return Marker(header=header, action=Marker.DELETEALL)


def semantic_markers(grid: np.ndarray, spec: SceneSpec, header: Header) -> MarkerArray:
    """A DELETEALL, then one CUBE_LIST per present class (namespace = class name, id = learning id)."""
    return class_markers(class_voxels(grid, spec), float(spec.voxel_size), header)


def class_markers(classes: list[ClassVoxels], size: float, header: Header) -> MarkerArray:
    """A DELETEALL, then one CUBE_LIST of `size` m cubes per class group."""
    markers = [delete_all(header)]
    for voxels in classes:
        r, g, b = voxels.rgb
        marker = Marker(header=header, ns=voxels.name, id=voxels.learning_id, type=Marker.CUBE_LIST,
                        action=Marker.ADD, color=ColorRGBA(r=r, g=g, b=b, a=1.0))
        marker.pose.orientation.w = 1.0
        marker.scale.x = marker.scale.y = marker.scale.z = size
        marker.points = [Point(x=x, y=y, z=z) for x, y, z in voxels.centers.tolist()]
        markers.append(marker)
    return MarkerArray(markers=markers)


def status_of(snap: Snapshot, waiting_on: str) -> tuple[bytes, str]:
    """Diagnostic level and message: OK after a completed scan, WARN while waiting / after a rejected
    cloud, ERROR after a pipeline failure."""
    if snap.last_outcome == COMPLETED:
        total = snap.latency.get("total")
        return DiagnosticStatus.OK, f"completed {snap.processed} scans" + (
            f", last in {total.last_ms:.0f} ms" if total else "")
    if snap.last_outcome == REJECTED:
        return DiagnosticStatus.WARN, f"last cloud rejected ({snap.last_rejection})"
    if snap.last_outcome == FAILED:
        return DiagnosticStatus.ERROR, f"completion failed: {snap.last_error}"
    return DiagnosticStatus.WARN, f"waiting for clouds on {waiting_on}"


def diagnostic_array(snap: Snapshot, name: str, hardware_id: str, info: dict[str, str], waiting_on: str,
                     stamp: object) -> DiagnosticArray:
    """/diagnostics message: one status with `info` (device, model dir...), counters and per-stage latency."""
    level, message = status_of(snap, waiting_on)
    values = {
        **info,
        "scans received": snap.received, "scans processed": snap.processed, "queue drops": snap.dropped,
        "rejected": snap.rejected_total,
        **{f"rejected {reason}": count for reason, count in sorted(snap.rejected.items())},
        "last rejection": snap.last_rejection, "input warnings": snap.warnings, "last input warning": snap.last_warning,
        "pipeline errors": snap.errors, "last error": snap.last_error,
    }
    for stage, lat in snap.latency.items():
        values[f"{stage} last ms"] = f"{lat.last_ms:.1f}"
        values[f"{stage} median ms"] = f"{lat.median_ms:.1f}"
    status = DiagnosticStatus(level=level, name=name, message=message, hardware_id=hardware_id,
                              values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])
    return DiagnosticArray(header=Header(stamp=stamp), status=[status])
