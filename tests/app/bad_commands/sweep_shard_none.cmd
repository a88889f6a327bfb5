sweep assets/scenarios/example1.json --vary alpha=2,4 --shard 0/0 --out {out}/s
