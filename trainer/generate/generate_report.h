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
#include "trainer/generate/split_prompts.h"

namespace mg {

// `entries`: the samples' index entries (sample_writer.h), whose "dir" holds the files;
// `truths`: by sample name, the ground truth to play beside it (split prompts). Writes
// the page to `path` atomically; mg::Error (BadInput) naming a sample file that can not
// be read back.
// The ground truth of each split prompt (split_prompts.h: prompts and their sources, in
// the same order), by sample name: the motions.h5 rows its codes encode, recovered to
// joints, with the frames its condition was drawn from marked.
std::map<std::string, ReportFigure> split_ground_truths(const std::string& motions_path,
                                                        const std::vector<PromptSpec>& prompts,
                                                        const std::vector<PromptSource>& sources);

void write_generate_report(const std::string& path, const std::vector<Json>& entries, const Skeleton& sk,
                           double fps, const std::vector<ChartGroup>& curves,
                           const std::map<std::string, ReportFigure>& truths = {});

}  // namespace mg
