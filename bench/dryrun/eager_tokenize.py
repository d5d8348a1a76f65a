# The PyTorch eager baseline of `tokenize` (bench/dryrun/tokenize_vs_eager.sh): every clip
# of motions.h5 encoded alone (batch 1, as T2M-GPT's tokenizer does) by the independent
# VQ-VAE of tests/trainer_vqvae/vqvae_oracle.py loaded with the same weights, rows floored
# to a multiple of 4 and normalized with /mean, /std. Prints its clips/s and how many
# clips get exactly the codes of codes.h5 (written by `motiongpt tokenize`).
# Usage: python3 eager_tokenize.py MOTIONS_H5 VQVAE_SAFETENSORS CODES_H5 THREADS
import os
import sys
import time

import h5py
import numpy as np
import torch

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', '..', 'tests', 'trainer_vqvae'))
sys.path.insert(0, os.path.join(here, '..', '..', 'tests', 'common'))
from vqvae_oracle import VQVAE  # noqa: E402
from safetensors_io import read_safetensors  # noqa: E402


def main():
    motions, weights, codes_path, threads = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
    torch.set_num_threads(threads)
    model = VQVAE()
    state = {k[len('vqvae.'):]: v for k, v in read_safetensors(weights).items() if k.startswith('vqvae.')}
    model.load_state_dict(state, strict=False)
    model.eval()
    with h5py.File(motions, 'r') as m, h5py.File(codes_path, 'r') as c:
        features, offsets = m['features'], m['offsets'][:]
        mean, std = m['mean'][:], m['std'][:]
        ours, our_offsets, our_motion = c['codes'][:], c['offsets'][:], c['motion'][:]
        first_seq = {}
        for s, clip in enumerate(our_motion):
            first_seq.setdefault(int(clip), s)
        clips = len(offsets) - 1
        same = 0
        t0 = time.perf_counter()
        with torch.no_grad():
            for i in range(clips):
                rows = (offsets[i + 1] - offsets[i]) // 4 * 4
                x = (features[offsets[i]:offsets[i] + rows] - mean) / std
                got = model.encode(torch.from_numpy(x.astype(np.float32))[None])[0].numpy()
                s = first_seq[i]
                same += int(np.array_equal(got, ours[our_offsets[s]:our_offsets[s + 1]]))
        seconds = time.perf_counter() - t0
    print('eager_clips_per_s %.1f' % (clips / seconds))
    print('eager_clips %d same_codes %d' % (clips, same))


if __name__ == '__main__':
    main()
