#include "pipeline/stages/work_dir_session.h"

#include "core/file_digest_cache.h"
#include "trainer/distributed/communicator.h"

namespace mg {

WorkDirSession::WorkDirSession(const Config& config, const std::string& command) {
  if (launcher_rank() != 0) return;
  lock_ = std::make_unique<WorkDirLock>(config.run.work_dir, command);
  if (lock_->took()) FileDigestCache::process().persist_in(config.in_work_dir(".stamps/hash-cache.json"));
}

WorkDirSession::~WorkDirSession() {
  if (!lock_ || !lock_->took()) return;
  save_hash_cache();
  FileDigestCache::process().persist_in("");
}

void WorkDirSession::save_hash_cache() {
  if (lock_ && lock_->took()) FileDigestCache::process().save();
}

}  // namespace mg
