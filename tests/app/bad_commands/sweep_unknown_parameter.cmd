sweep assets/scenarios/example1.json --vary gamma=1,2 --out {out}
