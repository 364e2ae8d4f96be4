"""Graph neural-network layers on dual octree graphs and the patch encoder/decoder, in pure torch.

All layers take plain tensors (see `olsd_ros.nn.graph_conv` for the graph conventions) and run on any device.
"""

from olsd_ros.nn.blocks import GraphResBlock, TimestepResBlock
from olsd_ros.nn.embedding import timestep_embedding
from olsd_ros.nn.graph_conv import NUM_EDGE_TYPES, GraphConv, GraphLinear, typed_mean, with_node_type
from olsd_ros.nn.norm import GraphGroupNorm
from olsd_ros.nn.patch import PatchDecoder, PatchEncoder, extract_patches, patches_at, scatter_patches
from olsd_ros.nn.resample import GraphDownsample, GraphPool, GraphResample, GraphUnpool, GraphUpsample

__all__ = [
    "NUM_EDGE_TYPES", "GraphConv", "GraphDownsample", "GraphGroupNorm", "GraphLinear", "GraphPool",
    "GraphResBlock", "GraphResample", "GraphUnpool", "GraphUpsample", "PatchDecoder", "PatchEncoder",
    "TimestepResBlock", "extract_patches", "patches_at", "scatter_patches", "timestep_embedding", "typed_mean",
    "with_node_type",
]
