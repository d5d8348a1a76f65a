"""PyTorch eager baseline for bench/llama: the same LLaMA + LoRA training step as the
C++ benchmark (HF math, frozen fp32 base, LoRA r on q/v in fp32, shifted cross-entropy),
written the way a Python user would (nn.Module, F.linear, autograd).
Usage: eager_lora_bench.py H I L nH V T B r iters threads   -> prints tokens_per_s"""
import math
import sys
import time

import torch
import torch.nn.functional as F

H, I, L, nH, V, T, B, r, iters, threads = map(int, sys.argv[1:11])
torch.set_num_threads(threads)
torch.manual_seed(0)
hd = H // nH


def frozen(o, i):
    return torch.randn(o, i) / math.sqrt(i)


class Lora(torch.nn.Module):
    def __init__(self, w):
        super().__init__()
        self.w = w
        self.a = torch.nn.Parameter(torch.empty(r, w.shape[1]).uniform_(-1 / math.sqrt(w.shape[1]), 1 / math.sqrt(w.shape[1])))
        self.b = torch.nn.Parameter(torch.randn(w.shape[0], r) * 0.01)

    def forward(self, x):
        return F.linear(x, self.w) + F.linear(F.linear(x, self.a), self.b) * (16.0 / r)


def rms(x, w):
    return w * (x * torch.rsqrt(x.pow(2).mean(-1, keepdim=True) + 1e-5))


class Layer(torch.nn.Module):
    def __init__(self):
        super().__init__()
        self.q, self.v = Lora(frozen(H, H)), Lora(frozen(H, H))
        self.k, self.o = frozen(H, H), frozen(H, H)
        self.g, self.u, self.d = frozen(I, H), frozen(I, H), frozen(H, I)
        self.n1, self.n2 = torch.ones(H), torch.ones(H)

    def forward(self, x, cos, sin, mask):
        h = rms(x, self.n1)
        q = self.q(h).view(B, T, nH, hd).transpose(1, 2)
        k = F.linear(h, self.k).view(B, T, nH, hd).transpose(1, 2)
        v = self.v(h).view(B, T, nH, hd).transpose(1, 2)
        rot = lambda t: torch.cat([-t[..., hd // 2:], t[..., :hd // 2]], -1)
        q, k = q * cos + rot(q) * sin, k * cos + rot(k) * sin
        p = torch.softmax(q @ k.transpose(-1, -2) / math.sqrt(hd) + mask, -1)
        x = x + F.linear((p @ v).transpose(1, 2).reshape(B, T, H), self.o)
        h = rms(x, self.n2)
        return x + F.linear(F.silu(F.linear(h, self.g)) * F.linear(h, self.u), self.d)


layers = torch.nn.ModuleList([Layer() for _ in range(L)])
emb, head, nf = torch.randn(V, H), frozen(V, H), torch.ones(H)
inv = 1.0 / (10000.0 ** (torch.arange(0, hd, 2).float() / hd))
f = torch.arange(T).float()[:, None] * inv[None]
e = torch.cat([f, f], -1)
cos, sin = e.cos(), e.sin()
mask = torch.triu(torch.full((T, T), float("-inf")), 1)
tokens = torch.randint(0, V, (B, T))


def step():
    x = emb[tokens]
    for l in layers:
        x = l(x, cos, sin, mask)
    logits = F.linear(rms(x, nf), head)
    loss = F.cross_entropy(logits[:, :-1].reshape(-1, V), tokens[:, 1:].reshape(-1))
    loss.backward()
    for p in layers.parameters():
        p.grad = None


step()
t0 = time.perf_counter()
for _ in range(iters):
    step()
dt = time.perf_counter() - t0
print("tokens_per_s %.3f" % (B * T * iters / dt))
