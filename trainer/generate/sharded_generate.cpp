#include "trainer/generate/sharded_generate.h"

#include <spdlog/spdlog.h>

#include "core/error.h"
#include "trainer/distributed/communicator.h"
#include "trainer/distributed/run_agreed.h"
#include "trainer/generate/sample_writer.h"

namespace mg {

std::vector<Json> generate_sharded(const GenerateJob& job, const std::vector<PromptSpec>& prompts,
                                   Communicator& comm) {
  const size_t world = size_t(comm.size()), rank = size_t(comm.rank());
  std::vector<PromptSpec> mine;
  for (size_t i = rank; i < prompts.size(); i += world) mine.push_back(prompts[i]);
  Json entries = Json::array();
  run_agreed(comm, [&] {
    if (mine.empty()) return;  // fewer prompts than ranks
    for (const SampleResult& r : run_generate(job, mine, true)) {
      spdlog::info("{}: {} codes{} -> {}", r.prompt.name, r.codes.size(),
                   r.strict_ok ? "" : " (answer did not parse: " + r.error + ")", r.dir);
      entries.push_back(sample_index_entry(r));
    }
  });
  // Rank 0 collects each rank's entries (a few hundred bytes per sample) and puts
  // prompt i, the (i / W)-th entry of rank i % W, at place i.
  std::vector<Json::Array> by_rank(world);
  for (int root = 0; root < int(world); ++root) {
    std::string text = size_t(root) == rank ? entries.dump() : std::string();
    broadcast_string(comm, text, root);
    if (comm.is_root()) by_rank[size_t(root)] = Json::parse(text, "rank " + std::to_string(root) + " index").as_array();
  }
  std::vector<Json> out;
  if (!comm.is_root()) return out;
  for (size_t i = 0; i < prompts.size(); ++i) {
    const Json::Array& from = by_rank[i % world];
    if (i / world >= from.size()) throw internal_error("generate_sharded: rank " + std::to_string(i % world) + " lost samples");
    out.push_back(from[i / world]);
  }
  return out;
}

}  // namespace mg
