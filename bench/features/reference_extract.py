#!/usr/bin/env python3
"""NumPy baseline of the HumanML3D feature extraction, written from
docs/motion-representation.md#extraction (float32 where upstream is float32, the
Gaussian smoothing in float64 with SciPy). Used by bench_features as the baseline.

usage: reference_extract.py JOINTS.npy LENGTHS.npy OUT.npy
  JOINTS (sum T, 22, 3) float64 clips back to back; LENGTHS (N,) int64 frames per clip.
  OUT (sum (T-1), 263) float32. Prints "frames_per_s <wall> <cpu>" (extraction only;
  frames per second of wall time and of process CPU time).
"""
import sys
import time

import numpy as np
from scipy.ndimage import gaussian_filter1d

F32 = np.float32
PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19]
RAW = np.array([[0, 0, 0], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, -1, 0],
                [0, 1, 0], [0, -1, 0], [0, -1, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1],
                [0, 1, 0], [1, 0, 0], [-1, 0, 0], [0, 0, 1], [0, -1, 0], [0, -1, 0],
                [0, -1, 0], [0, -1, 0], [0, -1, 0], [0, -1, 0]], dtype=np.float64)
CHAINS = [[0, 2, 5, 8, 11], [0, 1, 4, 7, 10], [0, 3, 6, 9, 12, 15],
          [9, 14, 17, 19, 21], [9, 13, 16, 18, 20]]
LENS = np.array([0, 0.103073968, 0.109883368, 0.131568243, 0.393623201, 0.390188226,
                 0.143190215, 0.432433081, 0.425643345, 0.057364735, 0.143381819,
                 0.149419073, 0.219360053, 0.137486768, 0.143382833, 0.103039219,
                 0.131614046, 0.122984378, 0.256840005, 0.263091744, 0.266011722,
                 0.269876403])
FEET = [7, 10, 8, 11]
THRESHOLD = 0.002


def qmul(q, r):
    w = q[..., 0] * r[..., 0] - q[..., 1] * r[..., 1] - q[..., 2] * r[..., 2] - q[..., 3] * r[..., 3]
    x = q[..., 0] * r[..., 1] + q[..., 1] * r[..., 0] + q[..., 2] * r[..., 3] - q[..., 3] * r[..., 2]
    y = q[..., 0] * r[..., 2] - q[..., 1] * r[..., 3] + q[..., 2] * r[..., 0] + q[..., 3] * r[..., 1]
    z = q[..., 0] * r[..., 3] + q[..., 1] * r[..., 2] - q[..., 2] * r[..., 1] + q[..., 3] * r[..., 0]
    return np.stack([w, x, y, z], axis=-1)


def qinv(q):
    return q * np.array([1, -1, -1, -1], dtype=q.dtype)


def qrot(q, v):
    u = q[..., 1:]
    uv = np.cross(u, v)
    uuv = np.cross(u, uv)
    return v + 2 * (q[..., :1] * uv + uuv)


def qbetween(a, b):
    a, b = a.astype(F32), b.astype(F32)
    v = np.cross(a, b)
    w = np.sqrt((a ** 2).sum(-1) * (b ** 2).sum(-1)) + (a * b).sum(-1)
    q = np.concatenate([w[..., None], v], axis=-1)
    return q / np.sqrt((q ** 2).sum(-1, keepdims=True))


def six_d(q):
    r, i, j, k = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    s = 2.0 / (q * q).sum(-1)
    cols = [1 - s * (j * j + k * k), s * (i * j + k * r), s * (i * k - j * r),
            s * (i * j - k * r), 1 - s * (i * i + k * k), s * (j * k + i * r)]
    return np.stack(cols, axis=-1).astype(F32)


def retarget(p):
    """5.2 closed form, float64."""
    def blen(frame, j):
        return np.linalg.norm(frame[j] - frame[PARENTS[j]])
    scale = (LENS[5] + LENS[8]) / (blen(p[0], 5) + blen(p[0], 8))
    q = np.zeros_like(p)
    q[:, 0] = scale * p[:, 0]
    for chain in CHAINS:
        for a, b in zip(chain[:-1], chain[1:]):
            d = p[:, b] - p[:, a]
            q[:, b] = q[:, a] + LENS[b] * d / np.linalg.norm(d, axis=-1, keepdims=True)
    return q


def extract(p):
    p = retarget(np.asarray(p, dtype=np.float64))
    p[..., 1] -= p[..., 1].min()
    p = p - np.array([p[0, 0, 0], 0, p[0, 0, 2]])
    across = (p[0, 2] - p[0, 1]) + (p[0, 17] - p[0, 16])
    across /= np.linalg.norm(across)
    fwd = np.cross([0, 1, 0], across)
    fwd /= np.linalg.norm(fwd)
    q0 = qbetween(fwd, np.array([0, 0, 1]))
    g = qrot(np.broadcast_to(q0, p.shape[:-1] + (4,)), p.astype(F32))
    # contacts (squared displacement, strict), docs/motion-representation.md#foot-contacts
    disp = ((g[1:, FEET] - g[:-1, FEET]) ** 2).sum(-1)
    contacts = (disp < THRESHOLD).astype(F32)
    # root rotation: hip-sign quirk, Gaussian smoothing, r[0] = identity
    # (docs/motion-representation.md#root-rotation)
    across = (g[:, 1] - g[:, 2]) + (g[:, 17] - g[:, 16])
    across = across / np.sqrt((across ** 2).sum(-1))[:, None]
    fwd = np.cross(np.array([[0, 1, 0]]), across)
    fwd = gaussian_filter1d(fwd, 20, axis=0, mode="nearest")
    fwd = fwd / np.sqrt((fwd ** 2).sum(-1))[:, None]
    r = qbetween(fwd, np.tile([0, 0, 1], (len(fwd), 1)))
    r[0] = [1, 0, 0, 0]
    # local rotations (docs/motion-representation.md#local-rotations)
    loc = np.zeros(g.shape[:-1] + (4,), dtype=F32)
    for chain in CHAINS:
        rr = r
        for a, b in zip(chain[:-1], chain[1:]):
            d = g[:, b] - g[:, a]
            d = d / np.sqrt((d ** 2).sum(-1))[:, None]
            qb = qbetween(np.broadcast_to(RAW[b], d.shape), d)
            loc[:, b] = qmul(qinv(rr), qb)
            rr = qmul(rr, loc[:, b])
    # root channels, ric, velocities (docs/motion-representation.md#root-channels,
    # #ric-positions-and-velocities)
    t = len(g)
    yaw = np.arcsin(qmul(r[1:], qinv(r[:-1]))[:, 2:3])
    lin = qrot(r[1:], g[1:, 0] - g[:-1, 0])[:, [0, 2]]
    ric = g.copy()
    ric[..., 0] -= g[:, 0:1, 0]
    ric[..., 2] -= g[:, 0:1, 2]
    ric = qrot(np.repeat(r[:, None], 22, axis=1), ric)
    vel = qrot(np.repeat(r[:-1, None], 22, axis=1), g[1:] - g[:-1])
    return np.concatenate([yaw, lin, g[:-1, 0, 1:2], ric[:-1, 1:].reshape(t - 1, -1),
                           six_d(loc[:-1, 1:]).reshape(t - 1, -1), vel.reshape(t - 1, -1),
                           contacts], axis=-1).astype(F32)


def main():
    joints = np.load(sys.argv[1])
    lengths = np.load(sys.argv[2])
    starts = np.concatenate([[0], np.cumsum(lengths)])
    clips = [joints[starts[i]:starts[i + 1]] for i in range(len(lengths))]
    t0, c0 = time.perf_counter(), time.process_time()
    out = [extract(c) for c in clips]
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    np.save(sys.argv[3], np.concatenate(out, axis=0))
    print("frames_per_s %.1f %.1f" % (lengths.sum() / wall, lengths.sum() / cpu))


if __name__ == "__main__":
    main()
