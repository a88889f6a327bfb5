tune assets/scenarios/example1.json --vary alpha=1:2 --budget 99999999999 --out {out}
