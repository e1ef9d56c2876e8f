# The sweep of docs/examples/sweep/Snakefile: `hairgen sweep`'s options, then how to split it.
# Paths are relative to Snakemake's working directory (--directory; default where it is started).
hairgen: build/release/hairgen/hairgen   # or just hairgen, when it is on the PATH
style: data/styles/smooth_medium.json
# head: my_head.obj                      # optional, as hairgen's --head, --units, --scale, --scalp
# units: mm
vary:
  - 100.density=80:160:40
  - 100.max_offset=0.1:0.3:0.1
seeds: "1:2"
bins: 20
# hair: obj                              # optional: also keep each run's strands (hairgen --hair)
out: out/smooth_sweep                    # the sweep folder; the merged table is out/smooth_sweep/sweep.csv
shards: 3                                # one Snakemake job per shard (hairgen --shard K/3)
jobs: 1                                  # threads of each shard job (hairgen --jobs; Snakemake's threads)
