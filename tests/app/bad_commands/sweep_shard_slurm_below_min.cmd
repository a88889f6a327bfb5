SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_MAX=6 SLURM_ARRAY_TASK_COUNT=2 sweep assets/scenarios/example1.json --vary alpha=2,4 --shard slurm --out {out}
