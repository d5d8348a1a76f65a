"""safetensors read and written by hand, for the Python oracles and benchmarks (Debian
packages no safetensors module, and the GPU machine's Python may lack it): an 8-byte
little-endian header length, the JSON header, then the raw little-endian tensors
(docs/formats.md#safetensors). One implementation for tests/trainer_llama,
tests/trainer_vqvae, bench/dryrun and bench/gpu. torch is imported when first used, so
a script can import this module where torch is absent."""
import json
import struct

_NAMES = ("F32", "BF16", "F16", "F64", "I64", "I32")


def _dtypes():
    import torch
    return dict(zip(_NAMES, (torch.float32, torch.bfloat16, torch.float16, torch.float64, torch.int64,
                             torch.int32)))


def read_safetensors(path):
    """name -> CPU tensor, in the file's dtype and shape."""
    import torch
    types = _dtypes()
    with open(path, "rb") as f:
        data = f.read()
    (n,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8:8 + n])
    out = {}
    for name, e in header.items():
        if name == "__metadata__":
            continue
        if e["dtype"] not in types:
            raise SystemExit("%s: %s: unsupported dtype %s" % (path, name, e["dtype"]))
        b, en = e["data_offsets"]
        raw = bytearray(data[8 + n + b:8 + n + en])
        dtype = types[e["dtype"]]
        t = torch.frombuffer(raw, dtype=dtype) if raw else torch.empty(0, dtype=dtype)
        out[name] = t.reshape(e["shape"])
    return out


def write_safetensors(path, tensors, dtype="F32", metadata=None):
    """Writes name -> tensor in the given order, every tensor converted to `dtype` (a
    safetensors dtype name), with `metadata` (str -> str) as __metadata__ when given."""
    import torch
    types = _dtypes()
    header, blobs, offset = {}, [], 0
    for name, t in tensors.items():
        t = t.detach().cpu()
        if dtype in ("BF16", "F16"):
            t = t.to(torch.float32)  # rounded once to float32 first, as the C++ writer's inputs are
        raw = t.to(types[dtype]).contiguous().view(-1).view(torch.uint8).numpy().tobytes()
        header[name] = {"dtype": dtype, "shape": list(t.shape), "data_offsets": [offset, offset + len(raw)]}
        blobs.append(raw)
        offset += len(raw)
    if metadata is not None:
        header["__metadata__"] = metadata
    text = json.dumps(header).encode()
    text += b" " * ((8 - len(text) % 8) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(text)) + text + b"".join(blobs))
