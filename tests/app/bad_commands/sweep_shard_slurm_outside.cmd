sweep assets/scenarios/example1.json --vary alpha=2,4 --shard slurm --out {out}/s
