#!/usr/bin/env python3
"""NumPy reference for the AMASS source (docs/motion-representation.md#from-amass-to-joints), written
from the formulas, not from the C++ code; the tests and bench/amass compare against it.

  model OUT.npz [--vertices-per-joint K] [--seed S]
      a synthetic body model in the SMPL-H layout (52 joints, SMPL-H kinematic tree, rest
      joints near the HumanML3D target frame), with the members a real model.npz has
  sequence MODEL_FRAME OUT.npz --frames T --fps F --gender G [--seed S] [--compressed]
      an AMASS-style sequence (poses (T, 156), trans, betas (16,), gender, mocap_framerate)
  joints MODEL.npz SEQ.npz OUT.npy [--step S]
      (T', 52, 3) joints in upstream pose_data axes: every int(fps/20)-th frame (or S-th),
      FK of the shaped rest joints, + trans, (x, y, z) -> (x, z, y)
  humanml3d INDEX.csv AMASS_DIR HUMANACT12_DIR MALE.npz FEMALE.npz OUT_DIR
      upstream's crop step per row (lead-ins by path, [start:end), x negated, mirror with
      swap_left_right), writing OUT_DIR/<id>.npy and OUT_DIR/M<id>.npy (first 22 joints)
  bench MODEL.npz SEQ.npz... --repeat N [--joints 52|22]
      seconds for the (first N) joints of all sequences (npz read included, the model read once
      before), best of N
"""
import argparse
import os
import sys
import time

import numpy as np

SMPLH_PARENTS = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19,
                 20, 22, 23, 20, 25, 26, 20, 28, 29, 20, 31, 32, 20, 34, 35,
                 21, 37, 38, 21, 40, 41, 21, 43, 44, 21, 46, 47, 21, 49, 50]


def make_model(out, frame_path, k, seed):
    rng = np.random.default_rng(seed)
    rest = np.load(frame_path).astype(np.float64)           # (52, 3), Y-up as a body model's rest
    J = 52
    V = J * k
    v_template = np.repeat(rest, k, axis=0) + rng.normal(0, 0.01, (V, 3))
    reg = np.zeros((J, V))
    for j in range(J):
        w = rng.uniform(0.2, 1.0, k)
        reg[j, j * k:(j + 1) * k] = w / w.sum()
    shapedirs = rng.normal(0, 0.004, (V, 3, 16))
    kintree = np.array([[4294967295] + SMPLH_PARENTS[1:], list(range(J))], dtype=np.int64)
    np.savez(out, v_template=v_template, shapedirs=shapedirs, J_regressor=reg,
             kintree_table=kintree, posedirs=rng.normal(0, 1e-3, (V, 3, 459)),
             weights=np.full((V, J), 1.0 / J), f=np.zeros((4, 3), dtype=np.int32),
             bs_style=np.array('lbs'), bs_type=np.array('lrotmin'))


def make_sequence(out, T, fps, gender, seed, compressed):
    rng = np.random.default_rng(seed)
    t = np.arange(T) / fps
    poses = np.zeros((T, 156))
    phase = rng.uniform(0, 2 * np.pi, 156)
    amp = rng.uniform(0.05, 0.5, 156)
    freq = rng.uniform(0.3, 1.5, 156)
    poses[:] = amp * np.sin(2 * np.pi * freq * t[:, None] + phase)
    poses[:, :3] += np.array([np.pi / 2, 0, 0])            # Z-up to standing, as AMASS roots are
    poses[:, 2] += 0.4 * t                                  # a slow turn
    poses[0, 66:69] = 0.0                                   # an exact zero rotation on frame 0
    trans = np.stack([0.8 * t, 0.1 * np.sin(t), 0.9 + 0.02 * np.sin(3 * t)], axis=1)
    seq = dict(poses=poses, trans=trans, betas=rng.normal(0, 1, 16), gender=np.array(gender),
               mocap_framerate=np.array(float(fps)), dmpls=np.zeros((T, 8)))
    (np.savez_compressed if compressed else np.savez)(out, **seq)


def rodrigues(v):
    """(N, 3) axis-angle -> (N, 3, 3)."""
    theta = np.linalg.norm(v, axis=1)
    safe = np.where(theta < 1e-12, 1.0, theta)
    k = v / safe[:, None]
    K = np.zeros((len(v), 3, 3))
    K[:, 0, 1], K[:, 0, 2] = -k[:, 2], k[:, 1]
    K[:, 1, 0], K[:, 1, 2] = k[:, 2], -k[:, 0]
    K[:, 2, 0], K[:, 2, 1] = -k[:, 1], k[:, 0]
    s = np.sin(theta)[:, None, None]
    c = np.cos(theta)[:, None, None]
    R = np.eye(3)[None] + s * K + (1 - c) * (K @ K)
    R[theta < 1e-12] = np.eye(3)
    return R


def load_model(model):
    m = np.load(model)
    return {k: m[k] for k in ('v_template', 'shapedirs', 'J_regressor', 'kintree_table')}


def joints_of(model, seq, joints=52, step=0):
    m = load_model(model) if isinstance(model, str) else model
    s = np.load(seq)
    betas = s['betas'][:10]
    v_shaped = m['v_template'] + m['shapedirs'][:, :, :10] @ betas
    rest = m['J_regressor'] @ v_shaped                       # (52, 3)
    parents = m['kintree_table'][0].astype(np.int64)
    fps = float(s['mocap_framerate'])
    step = step or int(fps / 20)
    poses = s['poses'][::step]
    trans = s['trans'][::step]
    T = len(poses)
    R = rodrigues(poses[:, :3 * joints].reshape(-1, 3)).reshape(T, joints, 3, 3)
    G = np.zeros((T, joints, 3, 3))
    P = np.zeros((T, joints, 3))
    G[:, 0], P[:, 0] = R[:, 0], rest[0]
    for j in range(1, joints):
        p = parents[j]
        G[:, j] = G[:, p] @ R[:, j]
        P[:, j] = P[:, p] + G[:, p] @ (rest[j] - rest[p])
    P += trans[:, None, :]
    return P[..., [0, 2, 1]]                                 # np.dot(P, [[1,0,0],[0,0,1],[0,1,0]])


def swap_left_right(data):
    """Upstream's mirror, hand chains as upstream pairs them."""
    data = data.copy()
    data[..., 0] *= -1
    right_chain = [2, 5, 8, 11, 14, 17, 19, 21]
    left_chain = [1, 4, 7, 10, 13, 16, 18, 20]
    left_hand_chain = [22, 23, 24, 34, 35, 36, 25, 26, 27, 31, 32, 33, 28, 29, 30]
    right_hand_chain = [43, 44, 45, 46, 47, 48, 40, 41, 42, 37, 38, 39, 49, 50, 51]
    tmp = data[:, right_chain]
    data[:, right_chain] = data[:, left_chain]
    data[:, left_chain] = tmp
    if data.shape[1] > 24:
        tmp = data[:, right_hand_chain]
        data[:, right_hand_chain] = data[:, left_hand_chain]
        data[:, left_hand_chain] = tmp
    return data


def humanml3d(index, amass_dir, act_dir, male, female, out_dir):
    fps = 20
    rows = [l.rstrip('\n').split(',') for l in open(index)][1:]
    for source_path, start_frame, end_frame, new_name in rows:
        start_frame, end_frame = int(start_frame), int(end_frame)
        rel = source_path[len('./pose_data/'):]
        if 'humanact12' in source_path:
            path = os.path.join(act_dir, os.path.basename(rel))
        else:
            path = os.path.join(amass_dir, rel[:-len('.npy')] + '.npz')
        if not os.path.exists(path):
            continue
        if 'humanact12' in source_path:
            data = np.load(path)
        else:
            gender = str(np.load(path)['gender'])
            data = joints_of(male if gender == 'male' else female, path)
        if 'humanact12' not in source_path:
            if 'Eyes_Japan_Dataset' in source_path:
                data = data[3 * fps:]
            if 'MPI_HDM05' in source_path:
                data = data[3 * fps:]
            if 'TotalCapture' in source_path:
                data = data[1 * fps:]
            if 'MPI_Limits' in source_path:
                data = data[1 * fps:]
            if 'Transitions_mocap' in source_path:
                data = data[int(0.5 * fps):]
            data = data[start_frame:end_frame]
            data[..., 0] *= -1
        data_m = swap_left_right(data)
        np.save(os.path.join(out_dir, new_name), data[:, :22])
        np.save(os.path.join(out_dir, 'M' + new_name), data_m[:, :22])


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest='cmd', required=True)
    a = sub.add_parser('model'); a.add_argument('frame'); a.add_argument('out')
    a.add_argument('--vertices-per-joint', type=int, default=6); a.add_argument('--seed', type=int, default=1)
    a = sub.add_parser('sequence'); a.add_argument('out')
    a.add_argument('--frames', type=int, required=True); a.add_argument('--fps', type=float, required=True)
    a.add_argument('--gender', default='male'); a.add_argument('--seed', type=int, default=1)
    a.add_argument('--compressed', action='store_true')
    a = sub.add_parser('joints'); a.add_argument('model'); a.add_argument('seq'); a.add_argument('out')
    a.add_argument('--step', type=int, default=0)
    a = sub.add_parser('humanml3d')
    for n in ('index', 'amass_dir', 'act_dir', 'male', 'female', 'out_dir'):
        a.add_argument(n)
    a = sub.add_parser('bench'); a.add_argument('model'); a.add_argument('seqs', nargs='+')
    a.add_argument('--repeat', type=int, default=3); a.add_argument('--joints', type=int, default=52)
    o = ap.parse_args()
    if o.cmd == 'model':
        make_model(o.out, o.frame, o.vertices_per_joint, o.seed)
    elif o.cmd == 'sequence':
        make_sequence(o.out, o.frames, o.fps, o.gender, o.seed, o.compressed)
    elif o.cmd == 'joints':
        np.save(o.out, joints_of(o.model, o.seq, step=o.step))
    elif o.cmd == 'humanml3d':
        humanml3d(o.index, o.amass_dir, o.act_dir, o.male, o.female, o.out_dir)
    else:
        model = load_model(o.model)      # once, as a prepare run holds it
        best = float('inf')
        for _ in range(o.repeat):
            t0 = time.perf_counter()
            for s in o.seqs:
                joints_of(model, s, o.joints)
            best = min(best, time.perf_counter() - t0)
        print(f'{best:.6f}')


if __name__ == '__main__':
    sys.exit(main())
