"""ament_python package definition for olsd_ros."""

from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = "olsd_ros"
HERE = Path(__file__).resolve().parent


def tree(folder: str) -> list[tuple[str, list[str]]]:
    """data_files entries installing every file under `folder` to share/olsd_ros/`folder`."""
    entries: dict[str, list[str]] = {}
    for path in sorted((HERE / folder).rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts:
            rel = path.relative_to(HERE)
            entries.setdefault(f"share/{PACKAGE}/{rel.parent.as_posix()}", []).append(rel.as_posix())
    return sorted(entries.items())


setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*"]),
    package_data={PACKAGE: ["configs/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        *tree("launch_configs"),
        *tree("models"),
    ],
    python_requires=">=3.10",
    install_requires=[
        "setuptools",
        "numpy>=1.24",
        "scipy>=1.10",
        "pyyaml>=6",
        "tqdm>=4.60",
        "matplotlib>=3.7",
        "safetensors>=0.4",
        "rosbags>=0.10",
        "mcap>=1.1",  # stream reading of truncated .mcap files (rosbags needs their index)
        "torch>=2.3",
    ],
    extras_require={"test": ["pytest>=8", "hypothesis>=6", "ruff>=0.5", "diffusers>=0.30"]},
    zip_safe=True,
    maintainer="olsd_ros developers",
    maintainer_email="olsd_ros@example.org",
    description="Online 3D semantic scene completion from LiDAR with octree latent semantic diffusion.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "completion_node = olsd_ros.node.completion_node:main",
            "olsd = olsd_ros.cli.main:main",
        ],
    },
)
