tune assets/scenarios/example1.json --vary gyroscopic=0:1e300 --budget 3 --out {out}
