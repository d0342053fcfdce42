#!/usr/bin/python3
"""The usual alternative to `deflect warp`, for docs/performance.md: an OpenCV pipeline.

    read the PNG -> build the sample map with numpy (the same formula, T_all = T_n o ... o T_0,
    touching only the pixels each disc can reach) -> cv2.remap bilinearly -> write the PNG.

Usage:
    warp_opencv.py make-input OUT.png [--size 4096]      deterministic RGBA test picture
    warp_opencv.py warp IN.png SCENE.json OUT.png         the whole pipeline, once (for hyperfine)
    warp_opencv.py stages IN.png SCENE.json [--runs 7]   median time of each stage
    warp_opencv.py compare A.png B.png                    how far two outputs differ

Conventions match deflect's: pixel (i, j) has its centre at (i + 0.5, j + 0.5); the output pixel
at p shows the input at T_all(p); outside samples repeat the edge (cv2.BORDER_REPLICATE = clamp).
cv2.remap addresses pixel centres at integers, so the map holds T_all(p) - 0.5.
"""
import argparse
import json
import statistics
import sys
import time

import cv2
import numpy as np


def load_deflectors(scene_path):
    with open(scene_path) as f:
        scene = json.load(f)
    return [(np.array(d["center"], float), np.array(d["gravity"], float), float(d["radius"]))
            for d in scene["deflectors"]]


def box(center, radius, w, h):
    """Pixel rows/columns whose centres can lie in the disc, clipped to the image."""
    x0 = max(0, int(np.floor(center[0] - radius - 0.5)))
    x1 = min(w, int(np.ceil(center[0] + radius + 0.5)))
    y0 = max(0, int(np.floor(center[1] - radius - 0.5)))
    y1 = min(h, int(np.ceil(center[1] + radius + 0.5)))
    return x0, x1, y0, y1


def build_map(deflectors, w, h):
    """map_x, map_y (float32, cv2 convention) with map(p) = T_all(p) - 0.5."""
    map_x = np.empty((h, w), np.float32)
    map_y = np.empty((h, w), np.float32)
    map_x[:] = np.arange(w, dtype=np.float32) + 0.5
    map_y[:] = (np.arange(h, dtype=np.float32) + 0.5)[:, None]
    for i, (c, g, r) in enumerate(deflectors):
        # A pixel's current position lies in disc i only if the pixel is in disc i's box or an
        # earlier disc that meets disc i moved it there (each T_k keeps its own disc).
        x0, x1, y0, y1 = box(c, r, w, h)
        for k in range(i):
            ck, _, rk = deflectors[k]
            if np.linalg.norm(ck - c) <= r + rk:
                a0, a1, b0, b1 = box(ck, rk, w, h)
                x0, x1, y0, y1 = min(x0, a0), max(x1, a1), min(y0, b0), max(y1, b1)
        if x0 >= x1 or y0 >= y1:
            continue
        px = map_x[y0:y1, x0:x1]
        py = map_y[y0:y1, x0:x1]
        dx = px - c[0]
        dy = py - c[1]
        s = 1.0 - (dx * dx + dy * dy) * (1.0 / (r * r))
        np.maximum(s, 0.0, out=s)
        s *= s
        px += (g[0] * s).astype(np.float32)
        py += (g[1] * s).astype(np.float32)
    map_x -= 0.5
    map_y -= 0.5
    return map_x, map_y


def remap(image, map_x, map_y):
    return cv2.remap(image, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)


def read(path):
    image = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if image is None:
        sys.exit(f"{path}: cannot read")
    return image


def write(path, image):
    # OpenCV's default PNG setting is already its fastest: zlib level 1 (Z_BEST_SPEED).
    if not cv2.imwrite(path, image):
        sys.exit(f"{path}: cannot write")


def cmd_warp(args):
    image = read(args.input)
    h, w = image.shape[:2]
    map_x, map_y = build_map(load_deflectors(args.scene), w, h)
    write(args.output, remap(image, map_x, map_y))


def median_time(fn, runs):
    """Median wall and CPU (this process, all threads) seconds, and the last result."""
    walls, cpus = [], []
    for _ in range(runs):
        t, c = time.perf_counter(), time.process_time()
        result = fn()
        walls.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
    return (statistics.median(walls), statistics.median(cpus)), result


def cmd_stages(args):
    deflectors = load_deflectors(args.scene)
    threads = cv2.getNumThreads()
    t_read, image = median_time(lambda: read(args.input), args.runs)
    h, w = image.shape[:2]
    t_map, (map_x, map_y) = median_time(lambda: build_map(deflectors, w, h), args.runs)
    t_remap, out = median_time(lambda: remap(image, map_x, map_y), args.runs)
    cv2.setNumThreads(1)
    t_remap1, _ = median_time(lambda: remap(image, map_x, map_y), args.runs)
    cv2.setNumThreads(threads)
    t_write, _ = median_time(lambda: write(args.output, out), args.runs)
    print(f"opencv {cv2.__version__}, {threads} threads, {w}x{h}x{image.shape[2]}, "
          f"{len(deflectors)} deflectors, median of {args.runs} runs: wall ms, cpu ms")
    total = [sum(t[i] for t in (t_read, t_map, t_remap, t_write)) for i in (0, 1)]
    for name, t in (("read png", t_read), ("build map (numpy)", t_map), ("cv2.remap", t_remap),
                    ("cv2.remap 1 thread", t_remap1), ("write png", t_write), ("total", total)):
        print(f"  {name:18s} {t[0] * 1e3:8.1f} {t[1] * 1e3:8.1f}")


def cmd_make_input(args):
    """A smooth picture with edges, text-like detail and mild noise: compresses like a photo."""
    n = args.size
    rng = np.random.default_rng(7)
    y, x = np.mgrid[0:n, 0:n].astype(np.float32) / n
    b = 127 + 100 * np.sin(9 * x + 4 * np.sin(5 * y))
    g = 127 + 100 * np.sin(7 * y + 3 * np.cos(6 * x))
    r = 127 + 100 * np.cos(11 * (x - y))
    grid = ((np.floor(x * 64) + np.floor(y * 64)) % 2) * 40 - 20
    noise = rng.normal(0, 3, (n, n)).astype(np.float32)
    bgr = np.stack([b + grid + noise, g + noise, r - grid + noise], axis=-1)
    alpha = 155 + 100 * x
    image = np.concatenate([bgr, alpha[..., None]], axis=-1)
    write(args.output, np.clip(image + 0.5, 0, 255).astype(np.uint8))


def cmd_compare(args):
    a = read(args.a).astype(np.int32)
    b = read(args.b).astype(np.int32)
    if a.shape != b.shape:
        sys.exit(f"shapes differ: {a.shape} vs {b.shape}")
    d = np.abs(a - b)
    print(f"max |difference| {d.max()} levels, mean {d.mean():.4f}, "
          f"{(d > 1).mean() * 100:.3f}% of samples differ by more than 1")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("make-input")
    s.add_argument("output")
    s.add_argument("--size", type=int, default=4096)
    s.set_defaults(fn=cmd_make_input)
    s = sub.add_parser("warp")
    s.add_argument("input")
    s.add_argument("scene")
    s.add_argument("output")
    s.set_defaults(fn=cmd_warp)
    s = sub.add_parser("stages")
    s.add_argument("input")
    s.add_argument("scene")
    s.add_argument("--output", default="/tmp/warp_opencv_stages.png")
    s.add_argument("--runs", type=int, default=7)
    s.set_defaults(fn=cmd_stages)
    s = sub.add_parser("compare")
    s.add_argument("a")
    s.add_argument("b")
    s.set_defaults(fn=cmd_compare)
    args = p.parse_args()
    args.fn(args)


if __name__ == "__main__":
    main()
