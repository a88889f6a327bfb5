sweep assets/scenarios/example1.json --vary beta=1,x --out {out}
