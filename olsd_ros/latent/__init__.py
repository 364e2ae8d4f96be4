"""Stage 2, latent semantic diffusion: a dual-octree-graph U-Net denoising VAE latents on the depth-5 graph of
stage 1's structure; the latent cache it trains on, its training task, the inference model (generation and
completion) and the known latents of a labeled scan."""

from olsd_ros.latent.blend import known_latents
from olsd_ros.latent.cache import CacheError, build_latent_cache, read_index
from olsd_ros.latent.config import LatentConfig, LatentScale
from olsd_ros.latent.dataset import LatentBatch, LatentCacheDataset, collate_latents
from olsd_ros.latent.graphs import LATENT_DEPTH, canonical_order, latent_graphs, place_scenes, split_scenes
from olsd_ros.latent.model import LatentModel
from olsd_ros.latent.unet import LatentUNet

__all__ = ["LATENT_DEPTH", "CacheError", "LatentBatch", "LatentCacheDataset", "LatentConfig", "LatentModel",
           "LatentScale", "LatentUNet", "build_latent_cache", "canonical_order", "collate_latents", "known_latents",
           "latent_graphs", "place_scenes", "read_index", "split_scenes"]
