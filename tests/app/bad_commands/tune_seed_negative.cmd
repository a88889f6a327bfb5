tune assets/scenarios/example1.json --vary alpha=1:2 --seed -1 --out {out}
