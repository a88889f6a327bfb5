sweep assets/scenarios/example1.json --vary alpha=5..1 --out {out}
