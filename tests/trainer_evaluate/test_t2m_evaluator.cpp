// The evaluator networks against an independent PyTorch model written from docs/method.md#the-evaluator
// (python3-torch): random weights saved as safetensors by the oracle, loaded here by
// their released names; embeddings of the same inputs must agree.
#include <gtest/gtest.h>

#include "core/error.h"
#include "dataprep/npy/npy.h"
#include "tests/common/test_env.h"
#include "trainer/evaluator/t2m_evaluator.h"

namespace mg {
namespace {

const char* kOracle = R"PY(
import json, struct, sys
import numpy as np, torch, torch.nn as nn
from torch.nn.utils.rnn import pack_padded_sequence
out = sys.argv[1] if len(sys.argv) > 1 else OUT
torch.manual_seed(0)
D = 263
def head(i, m, o): return nn.Sequential(nn.Linear(i, m), nn.LayerNorm(m), nn.LeakyReLU(0.2, inplace=True), nn.Linear(m, o))
class Movement(nn.Module):
    def __init__(s):
        super().__init__()
        s.main = nn.Sequential(nn.Conv1d(D - 4, 512, 4, 2, 1), nn.Dropout(0.2), nn.LeakyReLU(0.2, inplace=True),
                               nn.Conv1d(512, 512, 4, 2, 1), nn.Dropout(0.2), nn.LeakyReLU(0.2, inplace=True))
        s.out_net = nn.Linear(512, 512)
    def forward(s, x): return s.out_net(s.main(x.permute(0, 2, 1)).permute(0, 2, 1))
class Co(nn.Module):
    def __init__(s, i, h, o, text):
        super().__init__()
        if text: s.pos_emb = nn.Linear(15, 300)
        s.input_emb = nn.Linear(i, h)
        s.gru = nn.GRU(h, h, batch_first=True, bidirectional=True)
        s.output_net = head(2 * h, h, o)
        s.hidden = nn.Parameter(torch.randn((2, 1, h)))
    def run(s, x, lens):
        emb = pack_padded_sequence(s.input_emb(x), lens, batch_first=True, enforce_sorted=False)
        _, last = s.gru(emb, s.hidden.repeat(1, x.shape[0], 1))
        return s.output_net(torch.cat([last[0], last[1]], dim=-1))
mov, mot, txt = Movement().eval(), Co(512, 1024, 512, False).eval(), Co(300, 512, 512, True).eval()
tensors = {}
for prefix, m in (("movement_encoder.", mov), ("motion_encoder.", mot), ("text_encoder.", txt)):
    for k, v in m.state_dict().items(): tensors[prefix + k] = v.float().contiguous().numpy()
header, blobs, off = {}, [], 0
for k, v in tensors.items():
    b = v.tobytes(); header[k] = {"dtype": "F32", "shape": list(v.shape), "data_offsets": [off, off + len(b)]}
    blobs.append(b); off += len(b)
h = json.dumps(header).encode(); h += b" " * ((8 - len(h) % 8) % 8)
open(out + "/eval.safetensors", "wb").write(struct.pack("<Q", len(h)) + h + b"".join(blobs))
g = torch.Generator().manual_seed(1)
motions = torch.randn((3, 40, D), generator=g); m_lens = torch.tensor([40, 24, 32])
words = torch.randn((3, 7, 300), generator=g); pos = torch.zeros((3, 7, 15)); pos[:, :, 2] = 1
c_lens = torch.tensor([7, 5, 3])
with torch.no_grad():
    em = mot.run(mov(motions[..., :-4]), (m_lens // 4).tolist())
    et = txt.run(words + txt.pos_emb(pos), c_lens.tolist())
for name, a in (("motions", motions), ("words", words), ("em", em), ("et", et)):
    np.save(out + "/" + name + ".npy", a.numpy().astype(np.float32))
print("ok")
)PY";

torch::Tensor load(const std::string& path) {
  std::vector<int64_t> shape;
  auto v = read_npy_f32(path, &shape);
  return torch::from_blob(v.data(), shape, torch::kFloat32).clone();
}

TEST(T2mEvaluator, MatchesPytorchReference) {
  MG_REQUIRE_PYTHON("torch,numpy");
  test::TempDir dir;
  auto r = test::run_python(std::string("OUT = '") + dir.path() + "'\n" + kOracle);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  T2mEvaluator ev(263);
  ev.load(dir / "eval.safetensors");
  auto em = ev.embed_motions(load(dir / "motions.npy"), torch::tensor({40, 24, 32}));
  auto pos = torch::zeros({3, 7, 15});
  pos.select(2, 2).fill_(1);
  auto et = ev.embed_texts(load(dir / "words.npy"), pos, torch::tensor({7, 5, 3}));
  EXPECT_LT((em - load(dir / "em.npy")).abs().max().item<double>(), 1e-4);
  EXPECT_LT((et - load(dir / "et.npy")).abs().max().item<double>(), 1e-4);
  // movement 6, motion 2 + 8 (GRU) + 6 + hidden, text 2 more (pos_emb).
  EXPECT_EQ(ev.named_tensors().size(), 6u + 17u + 19u);
}

TEST(T2mEvaluator, WrongWeightsAreReported) {
  MG_REQUIRE_PYTHON("torch,numpy");
  test::TempDir dir;
  // A file with one wrong tensor and one unknown one.
  auto r = test::run_python(
      "import json, struct, numpy as np\n"
      "a = np.zeros((3, 3), np.float32).tobytes()\n"
      "h = json.dumps({'text_encoder.hidden': {'dtype': 'F32', 'shape': [3, 3], 'data_offsets': [0, 36]},"
      " 'extra.weight': {'dtype': 'F32', 'shape': [3, 3], 'data_offsets': [36, 72]}}).encode()\n"
      "open('" + dir / "bad.safetensors" + "', 'wb').write(struct.pack('<Q', len(h)) + h + a + a)\n");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  T2mEvaluator ev(263);
  try {
    ev.load(dir / "bad.safetensors");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("missing"), std::string::npos) << m;
    EXPECT_NE(m.find("text_encoder.hidden"), std::string::npos) << m;
    EXPECT_NE(m.find("extra.weight"), std::string::npos) << m;
    EXPECT_EQ(e.exit_code(), 2);
  }
}

}  // namespace
}  // namespace mg
