#pragma once
// Steps that can fail on one rank alone (setup on user input, a rank's share of the
// work) run on every rank before the next collective; run_agreed makes all ranks agree
// on the outcome, so that no rank proceeds into a collective the others will never join.
#include <exception>
#include <functional>

#include "trainer/distributed/communicator.h"

namespace mg {

// Runs `fn` on every rank (collective). When any rank threw, every rank throws: its own
// error, or one saying which kind of failure another rank reported.
void run_agreed(Communicator& comm, const std::function<void()>& fn);

// For an error past the agreed steps, which may have happened on this rank alone: with
// several ranks, logs it and ends the whole job with its exit code (the other ranks would
// wait in a collective forever); with one rank, returns and the caller rethrows.
void end_job_on_error(Communicator& comm, const std::exception& e);

}  // namespace mg
