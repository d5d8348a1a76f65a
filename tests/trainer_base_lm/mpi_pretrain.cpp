// Run under `mpirun -np W` (W >= 2): the base's pretraining shared among the ranks
// (pretrain_base with the launcher's world) trains the model one process trains, to float
// rounding (the micro-batches' gradients are summed in another order), and leaves every
// rank with the same weights, bit for bit.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "tests/common/mpi_test_main.h"
#include "tests/common/test_env.h"
#include "tests/trainer_base_lm/tiny_corpus.h"
#include "trainer/base_lm/pretrain.h"
#include "trainer/distributed/single_process_communicator.h"

namespace mg {
namespace {

std::vector<float> flat_weights(LlamaModel& m) {
  std::vector<float> out;
  for (const auto& [name, p] : m.base_parameters()) {
    const torch::Tensor t = p.detach().contiguous();
    out.insert(out.end(), t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
  }
  return out;
}

TEST(PretrainBaseRanks, TrainTheModelOneProcessTrainsAndAgreeBitForBit) {
  MG_REQUIRE_FIXTURES();
  const test::TinyPretrain t;
  BaseLmOptions o;
  o.pretrain_steps = 6;
  o.pretrain_batch = 8;
  o.pretrain_micro_batch = 2;  // 4 micro-batches a step
  o.pretrain_warmup = 2;
  o.pretrain_lr = 3e-3;
  const std::unique_ptr<LlamaModel> shared = t.model(), alone = t.model();
  const PretrainReport rs = pretrain_base(*shared, t.corpus, t.tokenizer, o, test::world());
  SingleProcessCommunicator one;
  const PretrainReport ra = pretrain_base(*alone, t.corpus, t.tokenizer, o, one);
  EXPECT_NEAR(rs.first_loss, ra.first_loss, 1e-5 * ra.first_loss);
  EXPECT_NEAR(rs.last_loss, ra.last_loss, 1e-3 * ra.last_loss);
  EXPECT_LT(rs.last_loss, rs.first_loss);
  // The ranks shared the work, dealt in snake order: 0 1 1 0 on 2 ranks, 0 1 2 2 on 3.
  const int W = test::world().size(), r = test::world().rank();
  const int dealt = W == 2 ? 2 : W == 3 ? (r == 2 ? 2 : 1) : -1;
  EXPECT_EQ(rs.micro_batches, o.pretrain_steps * dealt);
  EXPECT_EQ(ra.micro_batches, o.pretrain_steps * 4);

  const std::vector<float> w = flat_weights(*shared), w1 = flat_weights(*alone);
  ASSERT_EQ(w.size(), w1.size());
  double worst = 0;
  for (size_t i = 0; i < w.size(); ++i) worst = std::max(worst, std::fabs(double(w[i]) - w1[i]) / (1e-3 + std::fabs(w1[i])));
  EXPECT_LT(worst, 1e-2);
  std::vector<float> root = w;
  test::world().broadcast(root.data(), root.size() * sizeof(float), 0);
  EXPECT_EQ(std::memcmp(root.data(), w.data(), w.size() * sizeof(float)), 0) << "rank " << test::world().rank();
}

}  // namespace
}  // namespace mg
