sweep assets/scenarios/example1.json --vary alpha=2,4 --shard 3/3 --out {out}/s
