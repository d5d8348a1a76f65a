# PyTorch eager baseline of bench/vqvae: the same VQ-VAE (tests/trainer_vqvae/
# vqvae_oracle.py, written from docs/method.md#vq-vae) trained the way T2M-GPT's train_vq.py does
# one step: EMA-reset quantizer forward, SmoothL1 recon + 0.02 commit + 0.5 velocity,
# backward, torch.optim.AdamW. Prints "train_windows_per_s X" and "tokenize_clips_per_s Y".
import os
import sys
import time

import torch
import torch.nn.functional as F

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', '..', 'tests', 'trainer_vqvae'))
from vqvae_oracle import VQVAE  # noqa: E402


def ema_forward(q, x, mu=0.99):
    """QuantizeEMAReset training forward (docs/method.md#quantizer) on x (M, D)."""
    k, d = q.codebook.shape
    codes = q.codes(x)
    xq = q.codebook[codes].clone()
    with torch.no_grad():
        onehot = torch.zeros(k, x.shape[0])
        onehot.scatter_(0, codes.view(1, -1), 1)
        q.code_sum.mul_(mu).add_(onehot @ x, alpha=1 - mu)
        q.code_count.mul_(mu).add_(onehot.sum(1), alpha=1 - mu)
        rand = x.repeat((k + x.shape[0] - 1) // x.shape[0], 1)[:k]
        alive = (q.code_count >= 1).float().unsqueeze(1)
        q.codebook.copy_(alive * q.code_sum / q.code_count.unsqueeze(1) + (1 - alive) * rand)
    commit = F.mse_loss(x, xq.detach())
    return x + (xq - x).detach(), commit


def main():
    threads, batch, window, steps, clips, clip_len = map(int, sys.argv[1:7])
    torch.set_num_threads(threads)
    torch.manual_seed(0)
    m = VQVAE()
    q = m.quantizer
    q.codebook.normal_()
    q.code_sum = q.codebook.clone()
    q.code_count = torch.ones(q.codebook.shape[0])
    opt = torch.optim.AdamW(m.parameters(), lr=2e-4, betas=(0.9, 0.99), weight_decay=0.0)
    x = torch.randn(batch, window, 263)

    def step():
        z = m.encoder(x.permute(0, 2, 1))
        n, d, t = z.shape
        zq, commit = ema_forward(q, z.permute(0, 2, 1).reshape(-1, d))
        y = m.decoder(zq.view(n, t, d).permute(0, 2, 1)).permute(0, 2, 1)
        vel = F.smooth_l1_loss(y[:, 1:] - y[:, :-1], x[:, 1:] - x[:, :-1])
        loss = F.smooth_l1_loss(y, x) + 0.02 * commit + 0.5 * vel
        opt.zero_grad()
        loss.backward()
        opt.step()

    step()  # warm-up
    t0 = time.perf_counter()
    for _ in range(steps):
        step()
    print('train_windows_per_s', batch * steps / (time.perf_counter() - t0))
    m.eval()
    clip = torch.randn(1, clip_len, 263)
    with torch.no_grad():
        m.encode(clip)
        t0 = time.perf_counter()
        for _ in range(clips):
            m.encode(clip)
    print('tokenize_clips_per_s', clips / (time.perf_counter() - t0))


if __name__ == '__main__':
    main()
