"""Time GraphConv forward and forward+backward on a random (or given) graph; prints median ms per run.

    python scripts/bench_graphconv.py [--nodes 20000] [--degree 7] [--channels 16 32 64] [--threads 2]
                                      [--graph graph.safetensors] [--device cpu]

A random graph has a self loop per node plus (degree - 1) * N random edges of the 6 face types. --graph reads
a safetensors file with int64 tensors edge_index [2, E], edge_type [E], node_type [N] (e.g. a real dual graph).
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import torch

from olsd_ros.nn import GraphConv


def random_graph(n: int, degree: int, num_node_types: int, seed: int = 0) -> dict[str, torch.Tensor]:
    g = torch.Generator().manual_seed(seed)
    m = (degree - 1) * n
    loops = torch.arange(n)
    edge_index = torch.cat([torch.randint(0, n, (2, m), generator=g), torch.stack([loops, loops])], dim=1)
    edge_type = torch.cat([torch.randint(0, 6, (m,), generator=g), torch.full((n,), 6)])
    return {"edge_index": edge_index, "edge_type": edge_type,
            "node_type": torch.randint(0, num_node_types, (n,), generator=g)}


def load_graph(path: str) -> dict[str, torch.Tensor]:
    from safetensors.torch import load_file

    return {k: v.long() for k, v in load_file(path).items() if k in ("edge_index", "edge_type", "node_type")}


def median_ms(fn: Callable[[], None], device: torch.device, runs: int, warmup: int) -> float:
    times = []
    for i in range(warmup + runs):
        if device.type == "cuda":
            torch.cuda.synchronize()
        start = time.perf_counter()
        fn()
        if device.type == "cuda":
            torch.cuda.synchronize()
        if i >= warmup:
            times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


def bench_channels(c: int, graph: dict[str, torch.Tensor], num_node_types: int, device: torch.device, runs: int,
                   warmup: int) -> tuple[float, float]:
    """Median ms of a C -> C GraphConv forward (no grad) and forward + backward."""
    conv = GraphConv(c, c, num_node_types=num_node_types).to(device)
    x = torch.randn(graph["node_type"].shape[0], c, device=device, requires_grad=True)
    tensors = graph["edge_index"], graph["edge_type"], graph["node_type"]

    def forward() -> None:
        with torch.no_grad():
            conv(x, *tensors)

    def forward_backward() -> None:
        conv(x, *tensors).sum().backward()

    return median_ms(forward, device, runs, warmup), median_ms(forward_backward, device, runs, warmup)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nodes", type=int, default=20_000)
    ap.add_argument("--degree", type=int, default=7, help="edges per node, self loop included")
    ap.add_argument("--channels", type=int, nargs="+", default=[16, 32, 64])
    ap.add_argument("--node-types", type=int, default=4)
    ap.add_argument("--graph", help="safetensors file with edge_index, edge_type, node_type")
    ap.add_argument("--threads", type=int, default=torch.get_num_threads())
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--warmup", type=int, default=3)
    args = ap.parse_args()

    torch.set_num_threads(args.threads)
    device = torch.device(args.device)
    graph = load_graph(args.graph) if args.graph else random_graph(args.nodes, args.degree, args.node_types)
    graph = {k: v.to(device) for k, v in graph.items()}
    n, e = graph["node_type"].shape[0], graph["edge_type"].shape[0]
    num_node_types = int(graph["node_type"].max()) + 1
    print(f"GraphConv C -> C, N={n}, E={e}, node types={num_node_types}, threads={torch.get_num_threads()}, "
          f"device={device}, median of {args.runs} after {args.warmup} warm-up")
    print(f"{'C':>4} {'forward ms':>11} {'fwd+bwd ms':>11}")
    for c in args.channels:
        fwd, both = bench_channels(c, graph, num_node_types, device, args.runs, args.warmup)
        print(f"{c:>4} {fwd:>11.2f} {both:>11.2f}")

if __name__ == "__main__":
    main()
