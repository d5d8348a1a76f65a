#pragma once
// report.html of a `generate` run: every sample it wrote, played from the sample's
// joints.npy (contacts from its features.npy, condition frames from sample.json), with
// its caption, task, codes (condition codes marked) and parse status, beside its ground
// truth where it has one, and the run's training curves (dataprep/render/html_report.h).
#include <map>
#include <string>
#include <vector>

#include "core/json.h"
#include "dataprep/motion/skeleton.h"
#include "dataprep/render/html_report.h"

namespace mg {

// `entries`: the samples' index entries (sample_writer.h), whose "dir" holds the files;
// `truths`: by sample name, the ground truth to play beside it (split prompts). Writes
// the page to `path` atomically; mg::Error (BadInput) naming a sample file that can not
// be read back.
void write_generate_report(const std::string& path, const std::vector<Json>& entries, const Skeleton& sk,
                           double fps, const std::vector<ChartGroup>& curves,
                           const std::map<std::string, ReportFigure>& truths = {});

}  // namespace mg
