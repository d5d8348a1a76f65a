#pragma once
// Steps that can fail on one rank alone (setup on user input, a rank's share of the
// work) run on every rank before the next collective; run_agreed makes all ranks agree
// on the outcome, so that no rank proceeds into a collective the others will never join.
#include <functional>

#include "trainer/distributed/communicator.h"

namespace mg {

// Runs `fn` on every rank (collective). When any rank threw, every rank throws: its own
// error, or one saying which kind of failure another rank reported.
void run_agreed(Communicator& comm, const std::function<void()>& fn);

}  // namespace mg
