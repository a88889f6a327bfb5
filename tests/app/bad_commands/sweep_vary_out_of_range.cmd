sweep assets/scenarios/example1.json --vary gyroscopic=1,1e300 --out {out}
