# The embedded default: the whole pipeline on bundled synthetic data with a tiny model,
# sized for a 2-core machine. `motiongpt pipeline run` without a file runs this.
run:
  name: demo
  work_dir: runs/demo
  seed: 1234
data:
  source: synthetic
  stats: dataset
