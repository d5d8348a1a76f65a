"""The reference half of bench/gpu/run_gpu_checks.sh: transformers + peft (and PyTorch
eager for the VQ-VAE) on the same GPU as the C++ gpu_check, and the run's summary.

  probe                                   versions; exit 3 when transformers/peft/CUDA
                                          are missing (the reference cannot run here)
  llama MODEL CPP OUT [--device cuda] [--iters 10] [--warmup 2] [--gen 128] [--attn eager,sdpa]
      loads MODEL (the HF folder gpu_check wrote) with LlamaForCausalLM in bf16 and
      CPP/adapter with peft, computes logits, the mean next-token loss and the LoRA
      gradients on CPP/inputs.json's tokens (eval mode: no dropout), compares them with
      CPP/logits.safetensors and CPP/grads.safetensors, times LoRA fwd+bwd (train mode,
      dropout 0.05, use_cache off) and HF generate (greedy, batch 1), writes OUT (JSON)
  vqvae OUT [--device cuda] [--steps 10] [--batch 32] [--window 64] [--clips 20] [--clip-len 196]
      bench/vqvae/torch_baseline.py's training step and encoder, unchanged, on --device
      (its tensors made there by torch.set_default_device; its clock synchronised)
  selftest CPP                            runs the comparison code on the C++ files against
                                          a perturbed copy of themselves (no reference:
                                          checks this script's parsing and metrics only)
  summary OUTDIR WORK                     WORK/{meta.json,phases.tsv,cpp/cpp.json,hf.json,
                                          vqvae_cpp.txt,vqvae_py.json} -> OUTDIR/summary.md
                                          and OUTDIR/summary.json (standard library only)

The bf16 tolerances (TOL) are stated against the reference, and each figure is shown
beside the same figure between HF's own eager and sdpa attention (two bf16
implementations of the same math: the noise floor)."""
import argparse
import json
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tests", "common"))
from safetensors_io import read_safetensors  # noqa: E402  (imports torch when first used)

# bf16 tolerances, C++ against HF eager on the same GPU.
TOL = {
    "logits_max_abs_rel": 0.05,   # max |dlogit| <= 5% of max |logit| (a few bf16 ulps at the top)
    "logits_top1_min": 0.90,      # positions whose argmax agrees (near-ties flip in bf16)
    "loss_rel": 5e-3,             # |dloss| / loss
    "grad_rel_l2_all": 0.03,      # ||g - g_ref|| / ||g_ref|| over all LoRA tensors together
    "grad_rel_l2_worst": 0.08,    # the same for the worst single tensor
    "grad_cos_worst_min": 0.995,  # cosine of the worst single tensor
    "kv_max_abs_rel": 0.05,       # C++ KV-cache step logits vs its own full forward
}


# ---- comparisons (used by `llama` and `selftest`) ---------------------------------------

def compare_logits(a, ref):
    """a, ref: (T, V) float32 on one device."""
    d = (a - ref).abs()
    scale = ref.abs().max().item()
    return {"max_abs": d.max().item(), "mean_abs": d.mean().item(), "ref_max_abs": scale,
            "max_abs_rel": d.max().item() / max(scale, 1e-30),
            "top1_agree": (a.argmax(-1) == ref.argmax(-1)).float().mean().item()}


def compare_grads(a, ref):
    """name -> tensor dicts with the same names (float32, one device)."""
    missing = sorted(set(ref) ^ set(a))
    if missing:
        raise SystemExit("gradient names differ, e.g. " + ", ".join(missing[:3]))
    worst_rel, worst_cos, worst_name = 0.0, 1.0, ""
    num = den = 0.0
    for name in sorted(ref):
        x, y = a[name].double(), ref[name].double()
        dn, rn = (x - y).norm().item(), y.norm().item()
        num += dn * dn
        den += rn * rn
        rel = dn / max(rn, 1e-30)
        cos = (x * y).sum().item() / max(x.norm().item() * rn, 1e-30)
        if rel > worst_rel:
            worst_rel, worst_name = rel, name
        worst_cos = min(worst_cos, cos)
    return {"tensors": len(ref), "rel_l2_all": math.sqrt(num / max(den, 1e-30)), "rel_l2_worst": worst_rel,
            "worst_tensor": worst_name, "cos_worst": worst_cos, "ref_norm": math.sqrt(den)}


def verdicts(cmp):
    """Pass/fail of C++ vs HF eager against TOL."""
    lg, gr = cmp["logits"], cmp["grads"]
    return {
        "logits": lg["max_abs_rel"] <= TOL["logits_max_abs_rel"] and lg["top1_agree"] >= TOL["logits_top1_min"],
        "loss": cmp["loss"]["rel"] <= TOL["loss_rel"],
        "grads": gr["rel_l2_all"] <= TOL["grad_rel_l2_all"] and gr["rel_l2_worst"] <= TOL["grad_rel_l2_worst"]
        and gr["cos_worst"] >= TOL["grad_cos_worst_min"],
    }


def compare_all(cpp_logits, cpp_loss, cpp_grads, ref_logits, ref_loss, ref_grads):
    return {"logits": compare_logits(cpp_logits, ref_logits),
            "loss": {"value": cpp_loss, "ref": ref_loss, "abs": abs(cpp_loss - ref_loss),
                     "rel": abs(cpp_loss - ref_loss) / max(abs(ref_loss), 1e-30)},
            "grads": compare_grads(cpp_grads, ref_grads)}


# ---- probe ------------------------------------------------------------------------------

def cmd_probe(_args):
    info, ok = {"python": sys.version.split()[0]}, True
    for mod in ("torch", "transformers", "peft", "safetensors", "accelerate"):
        try:
            info[mod] = __import__(mod).__version__
        except Exception as e:  # noqa: BLE001 - any import failure means "missing"
            info[mod] = "missing (%s)" % type(e).__name__
            ok = ok and mod in ("safetensors", "accelerate")
    try:
        import torch
        info["cuda"] = torch.cuda.is_available()
        if info["cuda"]:
            info["gpu"] = torch.cuda.get_device_name(0)
        info["cxx11_abi"] = bool(torch._C._GLIBCXX_USE_CXX11_ABI)
    except Exception:  # noqa: BLE001
        info["cuda"] = False
    print(json.dumps(info))
    return 0 if ok and info.get("cuda") else 3


# ---- llama ------------------------------------------------------------------------------

def cmd_llama(args):
    import torch
    import transformers
    from peft import PeftModel
    from transformers import LlamaForCausalLM

    dev = torch.device(args.device)
    cpp = args.cpp
    inputs = json.load(open(os.path.join(cpp, "inputs.json")))
    cres = json.load(open(os.path.join(cpp, "cpp.json")))
    ids = torch.tensor([inputs["tokens"]], dtype=torch.long, device=dev)
    T, P = ids.shape[1], inputs["prompt"]
    cpp_logits = read_safetensors(os.path.join(cpp, "logits.safetensors"))["logits"][0].to(dev)
    cpp_grads = {k: v.to(dev) for k, v in read_safetensors(os.path.join(cpp, "grads.safetensors")).items()}
    tv = tuple(int(x) for x in transformers.__version__.split(".")[:2])
    dtype_kw = "dtype" if tv >= (4, 56) else "torch_dtype"
    res = {"transformers": transformers.__version__, "peft": __import__("peft").__version__,
           "torch": torch.__version__, "device": str(dev), "T": T, "impl": {}}
    if dev.type == "cuda":
        res["gpu"] = torch.cuda.get_device_name(dev)
    t0 = time.perf_counter()
    kw = {dtype_kw: torch.bfloat16, "attn_implementation": args.attn[0]}
    try:
        import accelerate  # noqa: F401
        kw["device_map"] = {"": dev.index or 0} if dev.type == "cuda" else None
    except ImportError:
        pass
    base = LlamaForCausalLM.from_pretrained(args.model, **kw)
    if base.device != dev:
        base = base.to(dev)
    model = PeftModel.from_pretrained(base, os.path.join(cpp, "adapter"), is_trainable=True)
    if dev.type == "cuda":
        torch.cuda.synchronize(dev)
    res["load_s"] = time.perf_counter() - t0
    lora = {n.replace(".default", ""): p for n, p in model.named_parameters() if p.requires_grad}
    res["lora_dtype"] = str(next(iter(lora.values())).dtype)
    res["lora_parameters"] = sum(p.numel() for p in lora.values())
    # the adapter read by peft is the one the C++ wrote
    adapter = read_safetensors(os.path.join(cpp, "adapter", "adapter_model.safetensors"))
    res["adapter_max_abs_diff"] = max((lora[k].detach().float().cpu() - v.float()).abs().max().item()
                                      for k, v in adapter.items())

    def set_attn(impl):
        if hasattr(base, "set_attn_implementation"):
            base.set_attn_implementation(impl)
        else:
            base.config._attn_implementation = impl
        return base.config._attn_implementation

    def sync():
        if dev.type == "cuda":
            torch.cuda.synchronize(dev)

    def eval_pass():
        model.eval()
        model.zero_grad(set_to_none=True)
        out = model(input_ids=ids, labels=ids, use_cache=False)
        out.loss.backward()
        grads = {n: p.grad.detach().float() for n, p in lora.items()}
        logits = out.logits[0].detach().float()
        model.zero_grad(set_to_none=True)
        return logits, out.loss.item(), grads

    def train_speed():
        model.train()

        def step():
            out = model(input_ids=ids, labels=ids, use_cache=False)
            out.loss.backward()
            model.zero_grad(set_to_none=True)
        for _ in range(args.warmup):
            step()
        sync()
        if dev.type == "cuda":
            torch.cuda.reset_peak_memory_stats(dev)
        t0 = time.perf_counter()
        for _ in range(args.iters):
            step()
        sync()
        secs = time.perf_counter() - t0
        peak = torch.cuda.max_memory_allocated(dev) if dev.type == "cuda" else -1
        return {"tokens_per_s": T * args.iters / secs, "s_per_step": secs / args.iters, "peak_bytes": peak,
                "iters": args.iters}

    def generate(n):
        model.eval()
        gc = base.generation_config.__class__.from_dict(base.generation_config.to_dict())
        gc.eos_token_id, gc.pad_token_id, gc.do_sample = None, 0, False
        gc.max_new_tokens, gc.min_new_tokens = n, None
        gc.temperature = gc.top_p = gc.top_k = None
        prompt = ids[:, :P]
        with torch.no_grad():
            model.generate(input_ids=prompt, attention_mask=torch.ones_like(prompt), generation_config=gc,
                           max_new_tokens=min(n, 8))
            sync()
            t0 = time.perf_counter()
            out = model.generate(input_ids=prompt, attention_mask=torch.ones_like(prompt), generation_config=gc)
            sync()
            secs = time.perf_counter() - t0
        new = out[0, P:].tolist()
        return {"new_tokens": len(new), "seconds": secs, "tokens_per_s": len(new) / secs, "decoded": new}

    ref = {}
    for impl in args.attn:
        got = set_attn(impl)
        r = {"attn_implementation": got}
        logits, loss, grads = eval_pass()
        ref[impl] = (logits, loss, grads)
        r["loss"] = loss
        if args.iters > 0:
            r["train"] = train_speed()
        if args.gen > 0:
            r["generate"] = generate(args.gen)
            cg = cres.get("generate", {}).get("decoded", [])
            same = 0
            for x, y in zip(cg, r["generate"]["decoded"]):
                if x != y:
                    break
                same += 1
            r["generate"]["prefix_equal_to_cpp"] = same
        res["impl"][impl] = r
        print("hf_reference: %s done (%s)" % (impl, got), flush=True)
    eager = args.attn[0]
    lg, ls, gr = ref[eager]
    res["cpp_vs_" + eager] = compare_all(cpp_logits, cres["loss"], cpp_grads, lg, ls, gr)
    res["verdict"] = verdicts(res["cpp_vs_" + eager])
    for impl in args.attn[1:]:
        l2, s2, g2 = ref[impl]
        res[impl + "_vs_" + eager] = compare_all(l2, s2, g2, lg, ls, gr)
    res["tolerances"] = TOL
    json.dump(res, open(args.out, "w"), indent=2)
    c = res["cpp_vs_" + eager]
    print("hf_reference: C++ vs HF %s: logits max|d| %.3g (%.2f%% of %.3g), top-1 %.4f; loss %.6f vs %.6f; "
          "LoRA grads rel L2 %.3g (worst %.3g, cos >= %.5f)" %
          (eager, c["logits"]["max_abs"], 100 * c["logits"]["max_abs_rel"], c["logits"]["ref_max_abs"],
           c["logits"]["top1_agree"], c["loss"]["value"], c["loss"]["ref"], c["grads"]["rel_l2_all"],
           c["grads"]["rel_l2_worst"], c["grads"]["cos_worst"]))
    print("hf_reference: within the bf16 tolerances: %s" % res["verdict"])
    return 0  # a figure outside its tolerance is a finding in the summary, not a failed run


# ---- vqvae ------------------------------------------------------------------------------

def cmd_vqvae(args):
    import io
    import torch
    sys.path.insert(0, os.path.join(REPO, "bench", "vqvae"))
    import torch_baseline  # bench/vqvae's PyTorch eager reference, used as it is

    dev = torch.device(args.device)
    if dev.type == "cuda":
        torch.set_default_device(dev)  # torch >= 2.0: its tensors and modules are made there

        class SyncedClock:  # its timings must wait for the GPU
            @staticmethod
            def perf_counter():
                torch.cuda.synchronize(dev)
                return time.perf_counter()
        torch_baseline.time = SyncedClock
    sys.argv = ["torch_baseline.py", str(args.threads), str(args.batch), str(args.window), str(args.steps),
                str(args.clips), str(args.clip_len)]
    buf, stdout = io.StringIO(), sys.stdout
    sys.stdout = buf
    try:
        torch_baseline.main()
    finally:
        sys.stdout = stdout
    res = {"device": str(dev), "torch": torch.__version__, "batch": args.batch, "window": args.window,
           "steps": args.steps}
    for line in buf.getvalue().splitlines():
        k, v = line.split()
        res[k] = float(v)
    json.dump(res, open(args.out, "w"), indent=2)
    print("vqvae reference (%s): %s" % (dev, buf.getvalue().strip().replace("\n", ", ")))
    return 0


# ---- selftest ---------------------------------------------------------------------------

def cmd_selftest(args):
    import torch
    g = torch.Generator().manual_seed(0)
    logits = read_safetensors(os.path.join(args.cpp, "logits.safetensors"))["logits"][0]
    grads = read_safetensors(os.path.join(args.cpp, "grads.safetensors"))
    cres = json.load(open(os.path.join(args.cpp, "cpp.json")))
    noisy = {k: v * (1 + 0.01 * torch.randn(v.shape, generator=g)) for k, v in grads.items()}
    c = compare_all(logits + 1e-3 * torch.randn(logits.shape, generator=g), cres["loss"], noisy,
                    logits, cres["loss"] * (1 + 1e-4), grads)
    v = verdicts(c)
    ok = (c["logits"]["max_abs"] > 0 and c["grads"]["tensors"] == len(grads) and
          0.005 < c["grads"]["rel_l2_all"] < 0.02 and all(v.values()))
    print("hf_reference selftest (comparison code only, C++ files against a perturbed copy; no reference): "
          "%d logits rows, %d gradient tensors, rel L2 %.4f, verdicts %s: %s" %
          (logits.shape[0], c["grads"]["tensors"], c["grads"]["rel_l2_all"], v, "ok" if ok else "FAILED"))
    return 0 if ok else 1


# ---- summary ----------------------------------------------------------------------------

def _load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _vqvae_cpp(path):
    """bench_vqvae's table -> {row name: windows or clips per second}."""
    rows = {}
    try:
        lines = open(path).read().splitlines()
    except OSError:
        return rows
    for line in lines:
        for key, name in (("train windows/s (Winograd k3)", "train_winograd"),
                          ("train windows/s (torch::conv1d)", "train_conv1d"),
                          ("tokenize clips/s", "tokenize")):
            if line.startswith(key):  # "label (...)   C++   eager   ratio"
                try:
                    rows[name] = float(line[line.index(")") + 1:].split()[0])
                except (ValueError, IndexError):
                    pass
    return rows


def _gb(b):
    return "%.2f GB" % (b / 1e9) if isinstance(b, (int, float)) and b >= 0 else "n/a"


def _ratio(a, b):
    ok = isinstance(a, (int, float)) and isinstance(b, (int, float)) and a > 0 and b > 0
    return "%.2fx" % (a / b) if ok else "n/a"


def cmd_summary(args):
    w = args.work
    meta = _load(os.path.join(w, "meta.json")) or {}
    cpp = _load(os.path.join(w, "cpp", "cpp.json"))
    hf = _load(os.path.join(w, "hf.json"))
    vpy = _load(os.path.join(w, "vqvae_py.json"))
    vcpp = _vqvae_cpp(os.path.join(w, "vqvae_cpp.txt"))
    phases = []
    try:
        for line in open(os.path.join(w, "phases.tsv")):
            name, secs, status = line.rstrip("\n").split("\t")
            phases.append((name, float(secs), status))
    except OSError:
        pass
    md = ["# bench/gpu: the CUDA path", ""]
    md.append("- machine: %s" % meta.get("machine", "?"))
    md.append("- mode: %s" % meta.get("mode", "?"))
    md.append("- libtorch: %s; model: %s" % (meta.get("torch", "?"), meta.get("model", "?")))
    if meta.get("notes"):
        for n in meta["notes"]:
            md.append("- note: %s" % n)
    md.append("")
    md.append("## Correctness (C++ against transformers + peft, eager attention, same device)")
    md.append("")
    if cpp is None:
        md.append("C++ check did not produce cpp.json.")
    else:
        kv = cpp["kv_cache"]
        kv_rel = kv["max_abs_diff_steps"] / max(kv["logit_scale"], 1e-30)
        md.append("| figure | C++ | reference | difference | HF sdpa vs HF eager (noise floor) | tolerance | pass |")
        md.append("|---|---|---|---|---|---|---|")
        if hf is None:
            md.append("| logits, loss, LoRA gradients | loss %.6f, grad norm %.4e | not run: %s | | | | not checked |"
                      % (cpp["loss"], cpp["grad_norm"], meta.get("reference", "no reference result")))
        else:
            c, v = hf["cpp_vs_eager"], hf["verdict"]
            f = hf.get("sdpa_vs_eager")
            md.append("| logits max abs diff (share of max abs logit) | | max abs %.3g | %.3g (%.2f%%) | %s | <= %.0f%% | %s |" % (
                c["logits"]["ref_max_abs"], c["logits"]["max_abs"], 100 * c["logits"]["max_abs_rel"],
                "%.3g (%.2f%%)" % (f["logits"]["max_abs"], 100 * f["logits"]["max_abs_rel"]) if f else "",
                100 * TOL["logits_max_abs_rel"], "yes" if v["logits"] else "NO"))
            md.append("| logits top-1 agreement | | | %.4f | %s | >= %.2f | %s |" % (
                c["logits"]["top1_agree"], "%.4f" % f["logits"]["top1_agree"] if f else "",
                TOL["logits_top1_min"], "yes" if v["logits"] else "NO"))
            md.append("| mean next-token loss | %.6f | %.6f | %.2e rel | %s | <= %.0e rel | %s |" % (
                c["loss"]["value"], c["loss"]["ref"], c["loss"]["rel"], "%.2e" % f["loss"]["rel"] if f else "",
                TOL["loss_rel"], "yes" if v["loss"] else "NO"))
            md.append("| LoRA gradients, rel L2 all / worst tensor / worst cosine | | norm %.4e | %.3g / %.3g / %.5f | %s | <= %g / %g / >= %g | %s |" % (
                c["grads"]["ref_norm"], c["grads"]["rel_l2_all"], c["grads"]["rel_l2_worst"],
                c["grads"]["cos_worst"],
                "%.3g / %.3g / %.5f" % (f["grads"]["rel_l2_all"], f["grads"]["rel_l2_worst"], f["grads"]["cos_worst"])
                if f else "", TOL["grad_rel_l2_all"], TOL["grad_rel_l2_worst"], TOL["grad_cos_worst_min"],
                "yes" if v["grads"] else "NO"))
        md.append("| KV-cache decoding vs the full forward (C++ alone) | %d/%d tokens = full argmax | | max abs %.3g (%.2f%% of %.3g) | | <= %.0f%% | %s |" % (
            kv["argmax_agree"], kv["tokens"], kv["max_abs_diff_steps"], 100 * kv_rel, kv["logit_scale"],
            100 * TOL["kv_max_abs_rel"], "yes" if kv_rel <= TOL["kv_max_abs_rel"] else "NO"))
    md.append("")
    md.append("## Speed and memory (same device, same run)")
    md.append("")
    md.append("| measure | C++ | HF eager | HF sdpa | C++ / eager | C++ / sdpa | target |")
    md.append("|---|---|---|---|---|---|---|")
    if cpp is not None:
        tr = cpp.get("train", {})
        he = (hf or {}).get("impl", {}).get("eager", {})
        hs = (hf or {}).get("impl", {}).get("sdpa", {})
        na = "not run" if hf is None else "n/a"

        def val(d, *keys, fmt="%.1f"):
            for k in keys:
                d = d.get(k, {}) if isinstance(d, dict) else {}
            return fmt % d if isinstance(d, (int, float)) else na

        def num(d, *keys):
            for k in keys:
                d = d.get(k) if isinstance(d, dict) else None
            return d if isinstance(d, (int, float)) else None
        ct, et, st = num(tr, "tokens_per_s"), num(he, "train", "tokens_per_s"), num(hs, "train", "tokens_per_s")
        md.append("| LoRA fwd+bwd tokens/s (seq %s, micro-batch 1) | %s | %s | %s | %s | %s | >= 1.0x |" % (
            tr.get("seq", "?"), val(tr, "tokens_per_s"), val(he, "train", "tokens_per_s"),
            val(hs, "train", "tokens_per_s"), _ratio(ct, et), _ratio(ct, st)))
        cm, em, sm = num(tr, "peak_bytes"), num(he, "train", "peak_bytes"), num(hs, "train", "peak_bytes")
        md.append("| peak memory of the steps (%s) | %s | %s | %s | %s | %s | <= 1.0x |" % (
            cpp.get("memory_kind"), _gb(cm), _gb(em) if em else na, _gb(sm) if sm else na,
            _ratio(cm, em), _ratio(cm, sm)))
        cg = num(cpp, "generate", "tokens_per_s")
        eg, sg = num(he, "generate", "tokens_per_s"), num(hs, "generate", "tokens_per_s")
        md.append("| greedy generation tokens/s (batch 1, %s new tokens, KV cache) | %s | %s | %s | %s | %s | |" % (
            num(cpp, "generate", "new_tokens"), val(cpp, "generate", "tokens_per_s"),
            val(he, "generate", "tokens_per_s"), val(hs, "generate", "tokens_per_s"), _ratio(cg, eg), _ratio(cg, sg)))
        if hf is not None:
            md.append("| greedy tokens equal to the C++ decode (leading run, of %s) | | %s | %s | | | |" % (
                num(cpp, "generate", "new_tokens"), val(he, "generate", "prefix_equal_to_cpp", fmt="%d"),
                val(hs, "generate", "prefix_equal_to_cpp", fmt="%d")))
    md.append("")
    md.append("| VQ-VAE (paper size, batch x window as bench/vqvae) | C++ | PyTorch eager | C++ / eager |")
    md.append("|---|---|---|---|")
    if vcpp or vpy:
        pt, pk = (vpy or {}).get("train_windows_per_s"), (vpy or {}).get("tokenize_clips_per_s")
        for name, label, ref in (("train_winograd", "training windows/s (Winograd k3)", pt),
                                 ("train_conv1d", "training windows/s (torch::conv1d)", pt),
                                 ("tokenize", "tokenize clips/s (196 frames)", pk)):
            ours = vcpp.get(name)
            md.append("| %s | %s | %s | %s |" % (label, "%.1f" % ours if ours else "n/a",
                                                 "%.1f" % ref if ref else "n/a", _ratio(ours, ref)))
    else:
        md.append("| not run | | | |")
    md.append("")
    md.append("## Phases (wall time)")
    md.append("")
    md.append("| phase | seconds | status |")
    md.append("|---|---|---|")
    for name, secs, status in phases:
        md.append("| %s | %.1f | %s |" % (name, secs, status))
    text = "\n".join(md) + "\n"
    os.makedirs(args.outdir, exist_ok=True)
    with open(os.path.join(args.outdir, "summary.md"), "w") as f:
        f.write(text)
    with open(os.path.join(args.outdir, "summary.json"), "w") as f:
        json.dump({"meta": meta, "cpp": cpp, "hf": hf, "vqvae_cpp": vcpp, "vqvae_py": vpy,
                   "phases": [{"name": n, "seconds": s, "status": st} for n, s, st in phases],
                   "tolerances": TOL}, f, indent=2)
    print(text)
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("probe")
    p = sub.add_parser("llama")
    p.add_argument("model")
    p.add_argument("cpp")
    p.add_argument("out")
    p.add_argument("--device", default="cuda")
    p.add_argument("--iters", type=int, default=10)
    p.add_argument("--warmup", type=int, default=2)
    p.add_argument("--gen", type=int, default=128)
    p.add_argument("--attn", type=lambda s: s.split(","), default=["eager", "sdpa"])
    p = sub.add_parser("vqvae")
    p.add_argument("out")
    p.add_argument("--device", default="cuda")
    p.add_argument("--threads", type=int, default=16)
    p.add_argument("--steps", type=int, default=10)
    p.add_argument("--batch", type=int, default=32)
    p.add_argument("--window", type=int, default=64)
    p.add_argument("--clips", type=int, default=20)
    p.add_argument("--clip-len", type=int, default=196)
    p = sub.add_parser("selftest")
    p.add_argument("cpp")
    p = sub.add_parser("summary")
    p.add_argument("outdir")
    p.add_argument("work")
    args = ap.parse_args()
    return {"probe": cmd_probe, "llama": cmd_llama, "vqvae": cmd_vqvae, "selftest": cmd_selftest,
            "summary": cmd_summary}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
