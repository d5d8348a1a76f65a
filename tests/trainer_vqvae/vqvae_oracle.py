# Independent PyTorch model of the motion VQ-VAE, written from
# docs/method.md#vq-vae (T2M-GPT design), used as the oracle of
# the import test and as the baseline of bench/vqvae. Module names follow the reference
# state dict (docs/formats.md#vq-vae-weights) so `state_dict()` keys are the checkpoint names.
import os
import sys

import numpy as np
import torch
import torch.nn as nn

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import safetensors_io  # noqa: E402


class ResConv1DBlock(nn.Module):
    # y = x + conv2(relu(conv1(relu(x)))), conv1 k3 dilated, conv2 k1 (docs/method.md#architecture)
    def __init__(self, width, dilation):
        super().__init__()
        self.conv1 = nn.Conv1d(width, width, 3, 1, dilation, dilation)
        self.conv2 = nn.Conv1d(width, width, 1, 1, 0)

    def forward(self, x):
        return x + self.conv2(torch.relu(self.conv1(torch.relu(x))))


class Resnet1D(nn.Module):
    def __init__(self, width, depth, growth):
        super().__init__()
        dil = [growth ** i for i in range(depth)][::-1]  # reversed: index 0 has 9
        self.model = nn.Sequential(*[ResConv1DBlock(width, d) for d in dil])

    def forward(self, x):
        return self.model(x)


class Encoder(nn.Module):
    def __init__(self, dim, code_dim, width, depth, down_t, growth):
        super().__init__()
        layers = [nn.Conv1d(dim, width, 3, 1, 1), nn.ReLU()]
        for _ in range(down_t):
            layers.append(nn.Sequential(nn.Conv1d(width, width, 4, 2, 1),
                                        Resnet1D(width, depth, growth)))
        layers.append(nn.Conv1d(width, code_dim, 3, 1, 1))
        self.model = nn.Sequential(*layers)

    def forward(self, x):
        return self.model(x)


class Decoder(nn.Module):
    def __init__(self, dim, code_dim, width, depth, down_t, growth):
        super().__init__()
        layers = [nn.Conv1d(code_dim, width, 3, 1, 1), nn.ReLU()]
        for _ in range(down_t):
            layers.append(nn.Sequential(Resnet1D(width, depth, growth),
                                        nn.Upsample(scale_factor=2, mode='nearest'),
                                        nn.Conv1d(width, width, 3, 1, 1)))
        layers += [nn.Conv1d(width, width, 3, 1, 1), nn.ReLU(), nn.Conv1d(width, dim, 3, 1, 1)]
        self.model = nn.Sequential(*layers)

    def forward(self, x):
        return self.model(x)


class Quantizer(nn.Module):
    def __init__(self, nb_code, code_dim):
        super().__init__()
        self.register_buffer('codebook', torch.zeros(nb_code, code_dim))

    def codes(self, x):  # x (M, D) -> (M,) nearest code, lowest index on ties
        d = (x * x).sum(1, keepdim=True) - 2 * x @ self.codebook.t() + \
            (self.codebook * self.codebook).sum(1)[None]
        return d.argmin(1)


class VQVAE(nn.Module):
    def __init__(self, dim=263, nb_code=512, code_dim=512, width=512, depth=3, down_t=2,
                 growth=3):
        super().__init__()
        self.encoder = Encoder(dim, code_dim, width, depth, down_t, growth)
        self.decoder = Decoder(dim, code_dim, width, depth, down_t, growth)
        self.quantizer = Quantizer(nb_code, code_dim)

    def encode(self, x):  # x (N, T, dim) normalized -> (N, T/4) codes
        z = self.encoder(x.permute(0, 2, 1))              # (N, D, T/4)
        n, d, t = z.shape
        flat = z.permute(0, 2, 1).reshape(-1, d)          # sample-major, time-minor
        return self.quantizer.codes(flat).view(n, t)

    def decode(self, codes):  # (N, L) -> (N, 4L, dim)
        z = self.quantizer.codebook[codes]                # (N, L, D)
        return self.decoder(z.permute(0, 2, 1)).permute(0, 2, 1)


def save_safetensors(path, tensors):
    """Writes `tensors` as float32 safetensors (tests/common/safetensors_io.py)."""
    safetensors_io.write_safetensors(path, tensors, "F32")


def reference_state(model):
    return {'vqvae.' + k: v for k, v in model.state_dict().items()}


def normalized_clip(clip_path, mean_path, std_path):
    """z = (x - mean) / std computed in double, stored as float32
    (docs/motion-representation.md#statistics)."""
    x = np.load(clip_path).astype(np.float64)
    return ((x - np.load(mean_path)) / np.load(std_path)).astype(np.float32)
