"""Independent oracle for the C++ LLaMA: Hugging Face LlamaForCausalLM math written
from docs/formats.md#hugging-face-model-folder and docs/method.md#llama in plain PyTorch,
float64, one sequence at a time (no padding, so the C++ batched right-padding mask is checked
against it).

  make DIR CONFIG_JSON DTYPE SEED   write a random HF model folder (safetensors written
                                     by tests/common/safetensors_io.py: F32 or BF16)
  logits DIR IDS_JSON OUT_PREFIX [ADAPTER_DIR]
                                     per sequence i, write OUT_PREFIX<i>.npy (T_i, V)
  cases JOBS_JSON                    [{dir, config, dtype, seed, ids, out}, ...]: make then
                                     logits for each (one interpreter start for all)
  grads DIR IDS_JSON OUT              the gradient of the summed next-token cross-entropy
                                     of the sequences w.r.t. every weight, as OUT
                                     (safetensors, F32, HF names)
"""
import json
import math
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import safetensors_io  # noqa: E402

torch.set_default_dtype(torch.float64)


def write_safetensors(path, tensors, dtype):
    safetensors_io.write_safetensors(path, tensors, dtype, {"format": "pt"})


def read_safetensors(path):
    return {k: t.to(torch.float64) for k, t in safetensors_io.read_safetensors(path).items()}


def make(dirname, cfg, dtype, seed):
    g = torch.Generator().manual_seed(seed)
    H, I, L = cfg["hidden_size"], cfg["intermediate_size"], cfg["num_hidden_layers"]
    nH = cfg["num_attention_heads"]
    nKV = cfg.get("num_key_value_heads", nH)
    hd = cfg.get("head_dim", H // nH)
    V = cfg["vocab_size"]

    def lin(o, i):
        return torch.randn(o, i, generator=g) / math.sqrt(i)

    def norm():
        return 1.0 + 0.1 * torch.randn(H, generator=g)

    t = {"model.embed_tokens.weight": torch.randn(V, H, generator=g)}
    for l in range(L):
        p = "model.layers.%d." % l
        t[p + "input_layernorm.weight"] = norm()
        t[p + "self_attn.q_proj.weight"] = lin(nH * hd, H)
        t[p + "self_attn.k_proj.weight"] = lin(nKV * hd, H)
        t[p + "self_attn.v_proj.weight"] = lin(nKV * hd, H)
        t[p + "self_attn.o_proj.weight"] = lin(H, nH * hd)
        t[p + "post_attention_layernorm.weight"] = norm()
        t[p + "mlp.gate_proj.weight"] = lin(I, H)
        t[p + "mlp.up_proj.weight"] = lin(I, H)
        t[p + "mlp.down_proj.weight"] = lin(H, I)
    t["model.norm.weight"] = norm()
    if not cfg.get("tie_word_embeddings", False):
        t["lm_head.weight"] = lin(V, H)
    os.makedirs(dirname, exist_ok=True)
    write_safetensors(os.path.join(dirname, "model.safetensors"), t, dtype)
    cfg = dict(cfg, architectures=["LlamaForCausalLM"], model_type="llama",
               torch_dtype="bfloat16" if dtype == "BF16" else "float32")
    json.dump(cfg, open(os.path.join(dirname, "config.json"), "w"), indent=2)


def apply_adapter(w, adapter_dir):
    """PEFT: W_eff = W + (lora_alpha / r) * B @ A for every adapted module."""
    acfg = json.load(open(os.path.join(adapter_dir, "adapter_config.json")))
    assert acfg["peft_type"] == "LORA" and acfg["bias"] == "none"
    scale = acfg["lora_alpha"] / acfg["r"]
    ad = read_safetensors(os.path.join(adapter_dir, "adapter_model.safetensors"))
    prefix = "base_model.model."
    for name, a in ad.items():
        if ".lora_A.weight" not in name:
            continue
        assert name.startswith(prefix), name
        module = name[len(prefix):-len(".lora_A.weight")]
        assert module.split(".")[-1] in acfg["target_modules"], name
        b = ad[name.replace(".lora_A.", ".lora_B.")]
        assert a.shape[0] == acfg["r"] and b.shape[1] == acfg["r"]
        w[module + ".weight"] = w[module + ".weight"] + scale * (b @ a)


def rms_norm(x, w, eps):
    return w * (x * torch.rsqrt(x.pow(2).mean(-1, keepdim=True) + eps))


def rotate(x, theta):
    """HF rotate_half RoPE on (heads, T, hd), positions 0..T-1."""
    T, hd = x.shape[1], x.shape[2]
    inv = 1.0 / (theta ** (torch.arange(0, hd, 2, dtype=torch.float64) / hd))
    f = torch.arange(T, dtype=torch.float64)[:, None] * inv[None, :]
    emb = torch.cat([f, f], -1)
    x1, x2 = x[..., : hd // 2], x[..., hd // 2:]
    return x * emb.cos() + torch.cat([-x2, x1], -1) * emb.sin()


def logits_of(w, cfg, ids):
    H, nH = cfg["hidden_size"], cfg["num_attention_heads"]
    nKV = cfg.get("num_key_value_heads", nH)
    hd = cfg.get("head_dim", H // nH)
    eps = cfg.get("rms_norm_eps", 1e-6)
    theta = cfg.get("rope_theta", cfg.get("rope_parameters", {}).get("rope_theta", 10000.0))
    T = len(ids)
    x = w["model.embed_tokens.weight"][torch.tensor(ids)]
    causal = torch.triu(torch.full((T, T), float("-inf")), 1)
    for l in range(cfg["num_hidden_layers"]):
        p = "model.layers.%d." % l
        h = rms_norm(x, w[p + "input_layernorm.weight"], eps)
        q = (h @ w[p + "self_attn.q_proj.weight"].T).view(T, nH, hd).transpose(0, 1)
        k = (h @ w[p + "self_attn.k_proj.weight"].T).view(T, nKV, hd).transpose(0, 1)
        v = (h @ w[p + "self_attn.v_proj.weight"].T).view(T, nKV, hd).transpose(0, 1)
        q, k = rotate(q, theta), rotate(k, theta)
        k = k.repeat_interleave(nH // nKV, dim=0)   # HF repeat_kv: query head h uses kv h // g
        v = v.repeat_interleave(nH // nKV, dim=0)
        att = torch.softmax(q @ k.transpose(1, 2) / math.sqrt(hd) + causal, -1) @ v
        x = x + att.transpose(0, 1).reshape(T, nH * hd) @ w[p + "self_attn.o_proj.weight"].T
        h = rms_norm(x, w[p + "post_attention_layernorm.weight"], eps)
        gate = torch.nn.functional.silu(h @ w[p + "mlp.gate_proj.weight"].T)
        x = x + (gate * (h @ w[p + "mlp.up_proj.weight"].T)) @ w[p + "mlp.down_proj.weight"].T
    x = rms_norm(x, w["model.norm.weight"], eps)
    head = w["model.embed_tokens.weight"] if cfg.get("tie_word_embeddings", False) else w["lm_head.weight"]
    return x @ head.T


def write_logits(d, ids_rows, prefix, adapter=None):
    cfg = json.load(open(os.path.join(d, "config.json")))
    w = read_safetensors(os.path.join(d, "model.safetensors"))
    if adapter:
        apply_adapter(w, adapter)
    for i, ids in enumerate(ids_rows):
        np.save(prefix + str(i) + ".npy", logits_of(w, cfg, ids).numpy())


def write_grads(d, ids_rows, out):
    cfg = json.load(open(os.path.join(d, "config.json")))
    w = read_safetensors(os.path.join(d, "model.safetensors"))
    for t in w.values():
        t.requires_grad_(True)
    loss = 0.0
    for ids in ids_rows:
        logits = logits_of(w, cfg, ids)
        loss = loss + torch.nn.functional.cross_entropy(logits[:-1], torch.tensor(ids[1:]), reduction="sum")
    loss.backward()
    write_safetensors(out, {k: t.grad for k, t in w.items()}, "F32")


def main():
    if sys.argv[1] == "cases":
        for job in json.loads(open(sys.argv[2]).read()):
            make(job["dir"], job["config"], job["dtype"], job["seed"])
            write_logits(job["dir"], job["ids"], job["out"])
    elif sys.argv[1] == "make":
        make(sys.argv[2], json.loads(sys.argv[3]), sys.argv[4], int(sys.argv[5]))
    elif sys.argv[1] == "grads":
        write_grads(sys.argv[2], json.loads(sys.argv[3]), sys.argv[4])
    elif sys.argv[1] == "logits":
        write_logits(sys.argv[2], json.loads(sys.argv[3]), sys.argv[4], sys.argv[5] if len(sys.argv) > 5 else None)
    print("oracle ok")


if __name__ == "__main__":
    main()
