sweep assets/scenarios/example1.json --vary alpha=2,4 --jobs 100000 --out {out}
